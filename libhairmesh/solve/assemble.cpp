// SPDX-License-Identifier: Apache-2.0
// Assembly of the section 3.3 system over the free vertices.
//
// Each side quad between layers k and k+1 of a bundle has lower corners a = V_i^k, b = V_{i+1}^k
// and upper corners a' = V_i^{k+1}, b' = V_{i+1}^{k+1}; its term is ||c . V||^2 with
// c = (+1 at a', -1 at a, -1 at b', +1 at b), so it adds c c^T to A (half the Hessian). The
// quad is named by its upper edge (a', b'), a face edge of layer k+1, and a' - a, b' - b are the
// vertices' own "hair direction" edges (a = parent(a')). So a free vertex v meets the quads
// whose upper edge touches v (v is a') and those whose upper edge touches a child of v (v is a).
// Every occurrence of a face edge in a bundle is one term: a quad shared by two bundles counts
// twice, as the paper's sum over bundles has it.
#include "solve/system.hpp"
#include "util/union_find.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace hairmesh {
namespace internal {

std::size_t SolveSystem::bytes() const
{
    return freeVertices.size() * 4 + rowPtr.size() * 8 + cols.size() * 4 + vals8.size() +
           valsF.size() * 4 + invDiag.size() * 8 + fixPtr.size() * 8 + fixCols.size() * 4 +
           fixVals.size() * 4 + coupledFixed.size() * 4;
}

namespace {

struct Csr {
    std::vector<int64_t> ptr;
    std::vector<int32_t> idx;
    Span<const int32_t> row(int32_t v) const
    {
        return {idx.data() + ptr[v], std::size_t(ptr[v + 1] - ptr[v])};
    }
};

// Face-edge occurrences per vertex on layers >= 1: w appears in adj(u) once per bundle face
// that has the edge (u, w).
Csr edgeOccurrences(const MeshData& m)
{
    const std::size_t V = m.vertexCount(), B = m.bundleCount();
    Csr c;
    c.ptr.assign(V + 1, 0);
    for (std::size_t b = 0; b < B; ++b)
        for (int32_t k = 1; k <= m.tip[b]; ++k) {
            const int32_t* f = m.face(int32_t(b), k);
            for (int32_t i = 0, a = m.arity[b]; i < a; ++i) {
                ++c.ptr[f[i] + 1];
                ++c.ptr[f[(i + 1) % a] + 1];
            }
        }
    std::partial_sum(c.ptr.begin(), c.ptr.end(), c.ptr.begin());
    c.idx.resize(std::size_t(c.ptr[V]));
    std::vector<int64_t> fill(c.ptr.begin(), c.ptr.end() - 1);
    for (std::size_t b = 0; b < B; ++b)
        for (int32_t k = 1; k <= m.tip[b]; ++k) {
            const int32_t* f = m.face(int32_t(b), k);
            for (int32_t i = 0, a = m.arity[b]; i < a; ++i) {
                int32_t u = f[i], w = f[(i + 1) % a];
                c.idx[fill[u]++] = w;
                c.idx[fill[w]++] = u;
            }
        }
    return c;
}

Csr childLists(const MeshData& m)
{
    const std::size_t V = m.vertexCount();
    Csr c;
    c.ptr.assign(V + 1, 0);
    for (std::size_t v = 0; v < V; ++v)
        if (m.parent[v] >= 0) ++c.ptr[m.parent[v] + 1];
    std::partial_sum(c.ptr.begin(), c.ptr.end(), c.ptr.begin());
    c.idx.resize(std::size_t(c.ptr[V]));
    std::vector<int64_t> fill(c.ptr.begin(), c.ptr.end() - 1);
    for (std::size_t v = 0; v < V; ++v)
        if (m.parent[v] >= 0) c.idx[fill[m.parent[v]]++] = int32_t(v);
    return c;
}

// Layer components (vertices of one layer joined by face edges) without a fixed vertex: the
// energy is invariant to translating one, so its position is undetermined. Returns each such
// component's vertices, ascending, components ordered by their lowest vertex.
std::vector<std::vector<int32_t>> unanchoredComponents(const MeshData& m, const Csr& adj,
                                                       const std::vector<uint8_t>& fixed)
{
    const int32_t V = int32_t(m.vertexCount());
    UnionFind sets{std::size_t(V)};  // a component's lowest vertex represents it
    for (int32_t u = 0; u < V; ++u)
        for (int32_t w : adj.row(u)) sets.unite(u, w);
    std::vector<uint8_t> anchored(V, 0);
    for (int32_t v = 0; v < V; ++v)
        if (fixed[v]) anchored[sets.find(v)] = 1;
    std::vector<int32_t> slot(V, -1);
    std::vector<std::vector<int32_t>> out;
    for (int32_t v = 0; v < V; ++v) {
        if (m.parent[v] < 0) continue;
        int32_t r = sets.find(v);
        if (anchored[r]) continue;
        if (slot[r] < 0) {
            slot[r] = int32_t(out.size());
            out.emplace_back();
        }
        out[slot[r]].push_back(v);
    }
    return out;
}

struct ChunkRows {
    std::vector<int32_t> len, fixLen;  // per row
    std::vector<int32_t> cols, vals;   // free columns (row indices)
    std::vector<int32_t> fcols, fvals; // fixed columns (vertex ids)
    int32_t maxAbs = 0;
};

// Under Rule::Fail, the error that names the loose components (at most 4, 8 vertices each).
[[noreturn]] void failUnderConstrained(const MeshData& m,
                                       const std::vector<std::vector<int32_t>>& loose)
{
    std::size_t total = 0;
    for (auto& c : loose) total += c.size();
    std::ostringstream msg;
    msg << total << " free vertices in " << loose.size()
        << " layer component(s) are not connected to any fixed vertex, so the energy "
           "does not determine where they go:";
    for (std::size_t i = 0; i < loose.size() && i < 4; ++i) {
        msg << " [layer " << m.layer[loose[i][0]] << ": vertices";
        for (std::size_t j = 0; j < loose[i].size() && j < 8; ++j) msg << " " << loose[i][j];
        if (loose[i].size() > 8) msg << " ... (" << loose[i].size() << " in all)";
        msg << "]";
    }
    if (loose.size() > 4) msg << " ...";
    msg << "; pin one vertex of each or use UnderConstrainedRule::AnchorLowest";
    throw Error(ErrorCode::InvalidOperation, msg.str());
}

// The fixed vertices: the root layer, the external ones and the pins; then, for each layer
// component left without one, its lowest vertex (Rule::AnchorLowest, recorded in s.anchored)
// or the error (Rule::Fail).
std::vector<uint8_t> fixedVertices(const MeshData& m, const std::vector<uint8_t>& externalMask,
                                   const std::vector<int32_t>& pins, UnderConstrainedRule rule,
                                   const Csr& adj, SolveSystem& s)
{
    const std::size_t V = m.vertexCount();
    std::vector<uint8_t> fixed(V, 0);
    for (std::size_t v = 0; v < V; ++v) fixed[v] = externalMask[v] || m.parent[v] < 0;
    for (int32_t p : pins) fixed[p] = 1;
    const auto loose = unanchoredComponents(m, adj, fixed);
    if (!loose.empty() && rule == UnderConstrainedRule::Fail) failUnderConstrained(m, loose);
    for (auto& c : loose) {
        fixed[c[0]] = 1;
        s.anchored.push_back(c[0]);
    }
    return fixed;
}

// The rows: free vertices in ascending order (s.freeVertices); localOf maps a vertex to its row
// (-1 when fixed).
std::vector<int32_t> numberRows(const std::vector<uint8_t>& fixed, SolveSystem& s)
{
    const std::size_t V = fixed.size();
    std::vector<int32_t> localOf(V, -1);
    for (std::size_t v = 0; v < V; ++v)
        if (!fixed[v]) {
            localOf[v] = int32_t(s.freeVertices.size());
            s.freeVertices.push_back(int32_t(v));
        }
    s.fixedCount = V - s.freeVertices.size();
    return localOf;
}

// Each row's terms (the file comment), summed per column and split into free and fixed
// columns, chunk by chunk in parallel (kSolveChunk rows each).
std::vector<ChunkRows> gatherRows(const MeshData& m, const SolveSystem& s, const Csr& adj,
                                  const Csr& children, const std::vector<int32_t>& localOf)
{
    const std::size_t n = s.rows();
    const std::size_t nChunks = (n + kSolveChunk - 1) / kSolveChunk;
    std::vector<ChunkRows> chunks(nChunks);
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, nChunks, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
            std::vector<std::pair<int32_t, int32_t>> buf;
            for (std::size_t c = r.begin(); c != r.end(); ++c) {
                ChunkRows& out = chunks[c];
                const std::size_t i0 = c * kSolveChunk, i1 = std::min(n, i0 + kSolveChunk);
                for (std::size_t i = i0; i < i1; ++i) {
                    const int32_t v = s.freeVertices[i];
                    const int32_t pv = m.parent[v];
                    buf.clear();
                    // Quads whose upper edge is (v, w): v is a', parent(v) is a.
                    for (int32_t w : adj.row(v)) {
                        const int32_t pw = m.parent[w];
                        buf.insert(buf.end(), {{v, 1}, {pv, -1}, {w, -1}, {pw, 1}});
                    }
                    // Quads whose upper edge is (ch, w) for a child ch: v is a.
                    for (int32_t ch : children.row(v))
                        for (int32_t w : adj.row(ch)) {
                            const int32_t pw = m.parent[w];
                            buf.insert(buf.end(), {{v, 1}, {ch, -1}, {w, 1}, {pw, -1}});
                        }
                    std::sort(buf.begin(), buf.end());
                    int32_t len = 0, fixLen = 0;
                    for (std::size_t a = 0; a < buf.size();) {
                        int32_t col = buf[a].first, val = 0;
                        for (; a < buf.size() && buf[a].first == col; ++a)
                            val += buf[a].second;
                        if (val == 0) continue;
                        out.maxAbs = std::max(out.maxAbs, std::abs(val));
                        if (localOf[col] >= 0) {
                            out.cols.push_back(localOf[col]);
                            out.vals.push_back(val);
                            ++len;
                        } else {
                            out.fcols.push_back(col);
                            out.fvals.push_back(val);
                            ++fixLen;
                        }
                    }
                    out.len.push_back(len);
                    out.fixLen.push_back(fixLen);
                }
            }
        });
    return chunks;
}

// The gathered rows into A (CSR, int8 values when they fit), the coupling to the fixed
// vertices, D^-1 and the row bounds of the rounding bound (pcg.cpp), copied in parallel.
void packRows(const std::vector<ChunkRows>& chunks, SolveSystem& s)
{
    const std::size_t n = s.rows(), nChunks = chunks.size();
    int32_t maxAbs = 0;
    for (auto& c : chunks) maxAbs = std::max(maxAbs, c.maxAbs);
    s.small = maxAbs <= 127;
    if (maxAbs > (1 << 24))
        throw Error(ErrorCode::InvalidOperation,
                    "a vertex meets too many side quads to assemble its row exactly");

    s.rowPtr.assign(n + 1, 0);
    s.fixPtr.assign(n + 1, 0);
    std::vector<int64_t> chunkStart(nChunks + 1, 0), chunkFixStart(nChunks + 1, 0);
    for (std::size_t c = 0; c < nChunks; ++c) {
        chunkStart[c + 1] = chunkStart[c] + int64_t(chunks[c].cols.size());
        chunkFixStart[c + 1] = chunkFixStart[c] + int64_t(chunks[c].fcols.size());
    }
    s.cols.resize(std::size_t(chunkStart[nChunks]));
    // + 4 zero values: the AVX2 one-column product loads four values at a time, also for the
    // last row's remainder (its masked lanes are ignored).
    (s.small ? s.vals8.resize(s.cols.size() + 4) : s.valsF.resize(s.cols.size() + 4));
    s.fixCols.resize(std::size_t(chunkFixStart[nChunks]));
    s.fixVals.resize(s.fixCols.size());
    s.invDiag.resize(n);

    std::vector<double> chunkRowAbs(nChunks, 0.0);  // largest sum of |A_ij| over a row
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nChunks, 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t c = r.begin(); c != r.end(); ++c) {
                              const ChunkRows& in = chunks[c];
                              const std::size_t i0 = c * kSolveChunk;
                              int64_t at = chunkStart[c], fat = chunkFixStart[c];
                              std::size_t k = 0, fk = 0;
                              for (std::size_t j = 0; j < in.len.size(); ++j) {
                                  const std::size_t i = i0 + j;
                                  s.rowPtr[i] = at;
                                  s.fixPtr[i] = fat;
                                  double rowAbs = 0.0;
                                  for (int32_t e = 0; e < in.len[j]; ++e, ++k, ++at) {
                                      rowAbs += std::abs(double(in.vals[k]));
                                      s.cols[at] = in.cols[k];
                                      if (s.small)
                                          s.vals8[at] = int8_t(in.vals[k]);
                                      else
                                          s.valsF[at] = float(in.vals[k]);
                                      if (std::size_t(in.cols[k]) == i)
                                          s.invDiag[i] = 1.0 / double(in.vals[k]);
                                  }
                                  chunkRowAbs[c] = std::max(chunkRowAbs[c], rowAbs);
                                  for (int32_t e = 0; e < in.fixLen[j]; ++e, ++fk, ++fat) {
                                      s.fixCols[fat] = in.fcols[fk];
                                      s.fixVals[fat] = float(in.fvals[fk]);
                                  }
                              }
                          }
                      });
    s.rowPtr[n] = chunkStart[nChunks];
    s.fixPtr[n] = chunkFixStart[nChunks];
    for (std::size_t c = 0; c < nChunks; ++c) {
        s.maxRowAbs = std::max(s.maxRowAbs, chunkRowAbs[c]);
        for (int32_t len : chunks[c].len) s.maxRowLength = std::max(s.maxRowLength, int64_t(len));
    }
}

// Strand preconditioner. In the edge variables y = D x the energy is a sum of layer
// Laplacians, plus the pull of fixed vertices above a free strand; W is the diagonal of that:
// a row's face-edge count plus those of the first fixed vertices above it. Also the rows by
// layer and each row's free parent and children, which the sweeps of M^-1 walk.
void strandPreconditioner(const MeshData& m, const Csr& adj, const Csr& children,
                          const std::vector<int32_t>& localOf, SolveSystem& s)
{
    const std::size_t n = s.rows();
    s.freeParent.resize(n);
    s.invWeight.resize(n);
    std::vector<double> above(n, 0.0);
    std::vector<int32_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
        return m.layer[s.freeVertices[a]] < m.layer[s.freeVertices[b]];
    });
    s.byLayer = order;
    s.layerPtr.push_back(0);
    for (std::size_t j = 1; j <= n; ++j)
        if (j == n || m.layer[s.freeVertices[order[j]]] != m.layer[s.freeVertices[order[j - 1]]])
            s.layerPtr.push_back(int64_t(j));
    for (std::size_t j = n; j-- > 0;) {  // top layers first: children before parents
        const int32_t i = order[j], v = s.freeVertices[i];
        double acc = 0.0;
        for (int32_t ch : children.row(v))
            acc += localOf[ch] >= 0 ? above[localOf[ch]] : double(adj.row(ch).size());
        above[i] = acc;
        s.invWeight[i] = 1.0 / (double(adj.row(v).size()) + acc);
        s.freeParent[i] = localOf[m.parent[v]];
    }
    s.childPtr.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        int64_t c = 0;
        for (int32_t ch : children.row(s.freeVertices[i])) c += localOf[ch] >= 0;
        s.childPtr[i + 1] = s.childPtr[i] + c;
    }
    s.childRows.reserve(std::size_t(s.childPtr[n]));
    for (std::size_t i = 0; i < n; ++i)
        for (int32_t ch : children.row(s.freeVertices[i]))
            if (localOf[ch] >= 0) s.childRows.push_back(localOf[ch]);
}

} // namespace

SolveSystem assemble(const MeshData& m, const std::vector<uint8_t>& externalMask,
                     const std::vector<int32_t>& pins, UnderConstrainedRule rule)
{
    SolveSystem s;
    s.vertexCount = m.vertexCount();
    s.pins = pins;
    s.rule = rule;
    s.revision = m.topologyRevision;

    const Csr adj = edgeOccurrences(m);
    const Csr children = childLists(m);
    const std::vector<uint8_t> fixed = fixedVertices(m, externalMask, pins, rule, adj, s);
    const std::vector<int32_t> localOf = numberRows(fixed, s);
    packRows(gatherRows(m, s, adj, children, localOf), s);
    strandPreconditioner(m, adj, children, localOf, s);

    std::vector<uint8_t> coupled(s.vertexCount, 0);
    for (int32_t j : s.fixCols) coupled[j] = 1;
    for (std::size_t v = 0; v < s.vertexCount; ++v)
        if (coupled[v]) s.coupledFixed.push_back(int32_t(v));
    return s;
}

} // namespace internal
} // namespace hairmesh

// SPDX-License-Identifier: Apache-2.0
// The layer preconditioner (layers.hpp): per-layer hair-direction Laplacians, grouped when
// identical, ordered by nested dissection and factorised by an up-looking sparse Cholesky
// (T. Davis, Direct Methods for Sparse Linear Systems, ch. 4: elimination tree, row patterns
// as etree reaches).
#include "solve/layers.hpp"

#include "solve/system.hpp"
#include "util/simd.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>


namespace hairmesh {
namespace internal {

namespace {

// Pieces this small are ordered as they come: their fill is bounded by a small dense block.
constexpr std::size_t kLeaf = 48;

struct Dissector {
    const std::vector<int64_t>& ptr;
    const std::vector<int32_t>& adj;
    std::vector<int32_t> part;   // piece id of each node not yet ordered; -1 once ordered
    std::vector<int32_t> level;  // BFS level in the current piece
    std::vector<int32_t> seen;   // BFS stamp
    int32_t stamp = 0, nextId = 1;
    std::vector<int32_t> order;

    Dissector(int32_t n, const std::vector<int64_t>& p, const std::vector<int32_t>& a)
        : ptr(p), adj(a), part(std::size_t(n), 0), level(std::size_t(n), 0), seen(std::size_t(n), 0)
    {
        order.reserve(std::size_t(n));
    }

    // Breadth-first search inside piece id from start; out gets the nodes in visiting order.
    void bfs(int32_t start, int32_t id, std::vector<int32_t>& out)
    {
        ++stamp;
        out.clear();
        out.push_back(start);
        seen[start] = stamp;
        level[start] = 0;
        for (std::size_t h = 0; h < out.size(); ++h) {
            const int32_t v = out[h];
            for (int64_t e = ptr[v]; e < ptr[v + 1]; ++e) {
                const int32_t w = adj[e];
                if (part[w] != id || seen[w] == stamp) continue;
                seen[w] = stamp;
                level[w] = level[v] + 1;
                out.push_back(w);
            }
        }
    }

    void emit(const std::vector<int32_t>& nodes)
    {
        for (int32_t v : nodes) {
            part[v] = -1;
            order.push_back(v);
        }
    }

    // Any piece: split it into connected components first.
    void dissect(const std::vector<int32_t>& nodes, int32_t id)
    {
        if (nodes.size() <= kLeaf) return emit(nodes);
        std::vector<int32_t> comp;
        std::size_t covered = 0;
        for (int32_t v : nodes) {
            if (part[v] != id) continue;  // already in an earlier component
            bfs(v, id, comp);
            covered += comp.size();
            const int32_t cid = nextId++;
            for (int32_t w : comp) part[w] = cid;
            connected(comp, cid);
            if (covered == nodes.size()) break;
        }
    }

    // A connected piece: the middle level of a BFS from a pseudo-peripheral node separates it.
    void connected(std::vector<int32_t> nodes, int32_t id)
    {
        if (nodes.size() <= kLeaf) return emit(nodes);
        std::vector<int32_t> visit;
        bfs(nodes.back(), id, visit);
        for (int pass = 0; pass < 2; ++pass) bfs(visit.back(), id, visit);
        const int32_t levels = level[visit.back()] + 1;
        if (levels < 3) return emit(visit);
        std::vector<int32_t> count(std::size_t(levels), 0);
        for (int32_t v : visit) ++count[level[v]];
        int32_t mid = 0;
        for (std::size_t acc = 0; mid < levels; ++mid) {
            acc += count[mid];
            if (2 * acc >= visit.size()) break;
        }
        mid = std::max(1, std::min(mid, levels - 2));
        std::vector<int32_t> a, b, sep;
        for (int32_t v : visit) {
            const int32_t l = level[v];
            if (l < mid) a.push_back(v);
            else if (l > mid) b.push_back(v);
            else {
                // A separator node with no neighbour beyond the separator can stay below it.
                bool touchesB = false;
                for (int64_t e = ptr[v]; e < ptr[v + 1] && !touchesB; ++e)
                    touchesB = part[adj[e]] == id && level[adj[e]] == mid + 1;
                (touchesB ? sep : a).push_back(v);
            }
        }
        const int32_t ia = nextId++, ib = nextId++, is = nextId++;
        for (int32_t v : a) part[v] = ia;
        for (int32_t v : b) part[v] = ib;
        for (int32_t v : sep) part[v] = is;
        dissect(a, ia);
        dissect(b, ib);
        emit(sep);
    }
};

} // namespace

std::vector<int32_t> nestedDissection(int32_t n, const std::vector<int64_t>& ptr,
                                      const std::vector<int32_t>& adj)
{
    Dissector d(n, ptr, adj);
    std::vector<int32_t> all(static_cast<std::size_t>(n));
    for (int32_t v = 0; v < n; ++v) all[v] = v;
    d.dissect(all, 0);
    return std::move(d.order);
}

bool SparseCholesky::factor(int32_t size, const std::vector<int64_t>& ptr,
                            const std::vector<int32_t>& cols, const std::vector<double>& values)
{
    n = size;
    const std::size_t N = std::size_t(n);
    // Elimination tree (Liu's algorithm with path compression through anc).
    std::vector<int32_t> parent(N, -1), anc(N, -1), flag(N, -1);
    for (int32_t k = 0; k < n; ++k)
        for (int64_t p = ptr[k]; p < ptr[k + 1]; ++p)
            for (int32_t i = cols[p], next; i != -1 && i < k; i = next) {
                next = anc[i];
                anc[i] = k;
                if (next == -1) parent[i] = k;
            }
    // Column counts: row k of L is the set of etree nodes reached from A(k, j < k).
    std::vector<int64_t> count(N, 1);
    for (int32_t k = 0; k < n; ++k) {
        flag[k] = k;
        for (int64_t p = ptr[k]; p < ptr[k + 1]; ++p)
            for (int32_t i = cols[p]; i < k && flag[i] != k; i = parent[i]) {
                flag[i] = k;
                ++count[i];
            }
    }
    colPtr.assign(N + 1, 0);
    for (std::size_t j = 0; j < N; ++j) colPtr[j + 1] = colPtr[j] + count[j];
    if (colPtr[N] > kMaxNonZeros) return false;
    rowIdx.assign(std::size_t(colPtr[N]), 0);
    std::vector<double> lx(std::size_t(colPtr[N]), 0.0);
    std::vector<int64_t> next(colPtr.begin(), colPtr.end() - 1);
    std::vector<double> x(N, 0.0);
    std::vector<int32_t> pattern;
    std::fill(flag.begin(), flag.end(), -1);
    for (int32_t k = 0; k < n; ++k) {
        pattern.clear();
        flag[k] = k;
        double d = 0.0;
        for (int64_t p = ptr[k]; p < ptr[k + 1]; ++p) {
            const int32_t j = cols[p];
            if (j > k) continue;
            if (j == k) {
                d += values[p];
                continue;
            }
            x[j] += values[p];
            for (int32_t i = j; flag[i] != k; i = parent[i]) {
                flag[i] = k;
                pattern.push_back(i);
            }
        }
        // Ascending order is a topological order of the triangular solve L(0:k,0:k) y = a.
        std::sort(pattern.begin(), pattern.end());
        for (int32_t j : pattern) {
            const double y = x[j] / lx[colPtr[j]];
            x[j] = 0.0;
            for (int64_t q = colPtr[j] + 1; q < next[j]; ++q) x[rowIdx[q]] -= lx[q] * y;
            d -= y * y;
            rowIdx[next[j]] = k;
            lx[next[j]++] = y;
        }
        if (!(d > 0.0) || !std::isfinite(d)) return false;
        rowIdx[colPtr[k]] = k;
        lx[colPtr[k]] = std::sqrt(d);
        next[k] = colPtr[k] + 1;
    }
    // Kept with the diagonal replaced by its reciprocal (the solves multiply).
    for (int32_t j = 0; j < n; ++j) lx[colPtr[j]] = 1.0 / lx[colPtr[j]];
    vals = std::move(lx);
    return true;
}

namespace {

// Lanes of 2 doubles (SSE2, always there) or 4 (AVX2), as GCC vector types: the kernel is
// written once and compiled for each. No fused multiply-add anywhere (module.cmake builds this
// file with -ffp-contract=off), so both give the same bits.
typedef LayerReal V4 __attribute__((vector_size(16)));
typedef LayerReal V8 __attribute__((vector_size(32)));

template <typename V>
__attribute__((always_inline)) inline V loadV(const LayerReal* p)
{
    V v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}
template <typename V>
__attribute__((always_inline)) inline void storeV(LayerReal* p, V v)
{
    __builtin_memcpy(p, &v, sizeof v);
}

// Forward and backward substitution on COLS columns starting at c0, both as gathers: row i of
// L (forward, from the row copy) or column j (backward) is summed into registers, never stored
// to memory entry by entry (a scatter costs a store per non-zero, the limit here). Up to 16
// columns, two sums per lane break the add latency chain (the even entries of a row go to one,
// the odd ones to the other, combined at the end); wider blocks have enough chains already.
// The scheme depends on COLS only, so SSE2 and AVX2 give the same bits.
template <typename V, int COLS>
__attribute__((always_inline)) inline void
gatherRow(LayerReal* Y, std::size_t W, std::size_t c0, LayerReal* yj, const int32_t* idx,
          const LayerReal* val, int64_t q0, int64_t q1, LayerReal inv)
{
    constexpr int L = int(sizeof(V) / sizeof(LayerReal)), NB = COLS / L;
    V a[NB];
    for (int b = 0; b < NB; ++b) a[b] = loadV<V>(yj + b * L);
    int64_t q = q0;
    if (COLS <= 16) {
        V c[NB];
        for (int b = 0; b < NB; ++b) c[b] = V{} * LayerReal(0);
        for (; q + 1 < q1; q += 2) {
            const LayerReal* y0 = Y + std::size_t(idx[q]) * W + c0;
            const LayerReal* y1 = Y + std::size_t(idx[q + 1]) * W + c0;
            const LayerReal l0 = val[q], l1 = val[q + 1];
            for (int b = 0; b < NB; ++b) {
                a[b] = a[b] - l0 * loadV<V>(y0 + b * L);
                c[b] = c[b] + l1 * loadV<V>(y1 + b * L);
            }
        }
        if (q < q1) {
            const LayerReal* y0 = Y + std::size_t(idx[q]) * W + c0;
            const LayerReal l0 = val[q];
            for (int b = 0; b < NB; ++b) a[b] = a[b] - l0 * loadV<V>(y0 + b * L);
        }
        for (int b = 0; b < NB; ++b) storeV(yj + b * L, (a[b] - c[b]) * inv);
    } else {
        for (; q < q1; ++q) {
            const LayerReal* y0 = Y + std::size_t(idx[q]) * W + c0;
            const LayerReal l0 = val[q];
            for (int b = 0; b < NB; ++b) a[b] = a[b] - l0 * loadV<V>(y0 + b * L);
        }
        for (int b = 0; b < NB; ++b) storeV(yj + b * L, a[b] * inv);
    }
}

// One sweep over the factor rows seq[0 .. count) (ascending: forward; descending: backward).
template <typename V, int COLS>
__attribute__((always_inline)) inline void sweep(const SparseCholesky& f, LayerReal* Y,
                                                 std::size_t W, std::size_t c0, const int32_t* seq,
                                                 std::size_t count, bool forward)
{
    const int64_t* cp = f.colPtr.data();
    const LayerReal* lv = f.vals.data();
    if (forward) {
        const int64_t* rp = f.rowPtrR.data();
        const int32_t* rc = f.colIdxR.data();
        const LayerReal* rv = f.valsR.data();
        for (std::size_t t = 0; t < count; ++t) {
            const int32_t i = seq[t];
            gatherRow<V, COLS>(Y, W, c0, Y + std::size_t(i) * W + c0, rc, rv, rp[i], rp[i + 1],
                               lv[cp[i]]);
        }
    } else {
        const int32_t* ri = f.rowIdx.data();
        for (std::size_t t = count; t-- > 0;) {
            const int32_t j = seq[t];
            gatherRow<V, COLS>(Y, W, c0, Y + std::size_t(j) * W + c0, ri, lv, cp[j] + 1, cp[j + 1],
                               lv[cp[j]]);
        }
    }
}

// The AVX2 variant (util/simd.hpp): the always-inline sweep compiled inside a marked wrapper.
template <int COLS>
HAIRMESH_TARGET_AVX2 void sweepAvx(const SparseCholesky& f, LayerReal* Y, std::size_t W,
                                   std::size_t c0, const int32_t* seq, std::size_t count,
                                   bool forward)
{
    sweep<V8, COLS>(f, Y, W, c0, seq, count, forward);
}

void sweepAny(const SparseCholesky& f, LayerReal* Y, std::size_t W, std::size_t c0, int cols,
              const int32_t* seq, std::size_t count, bool forward)
{
    const bool avx = simdLevel() >= SimdLevel::Avx2;
    switch (cols) {
    case 32:
        avx ? sweepAvx<32>(f, Y, W, c0, seq, count, forward)
            : sweep<V4, 32>(f, Y, W, c0, seq, count, forward);
        break;
    case 16:
        avx ? sweepAvx<16>(f, Y, W, c0, seq, count, forward)
            : sweep<V4, 16>(f, Y, W, c0, seq, count, forward);
        break;
    default:
        avx ? sweepAvx<8>(f, Y, W, c0, seq, count, forward)
            : sweep<V4, 8>(f, Y, W, c0, seq, count, forward);
        break;
    }
}

} // namespace

void SparseCholesky::planTasks()
{
    // Until a plan is found: no tasks, every row above.
    const std::size_t N = std::size_t(n);
    taskPtr.assign(1, 0);
    taskRows.clear();
    upper.resize(N);
    for (int32_t j = 0; j < n; ++j) upper[j] = j;
    // Elimination tree: the parent of column j is its first off-diagonal row (rows ascending).
    std::vector<int32_t> parent(N, -1), size(N, 1);
    for (int32_t j = 0; j < n; ++j)
        if (colPtr[j] + 1 < colPtr[j + 1]) parent[j] = rowIdx[colPtr[j] + 1];
    for (int32_t j = 0; j < n; ++j)
        if (parent[j] > j) size[parent[j]] += size[j];
        else if (parent[j] >= 0) return;  // not a factor in elimination order: no tasks
    std::vector<int64_t> cptr(N + 1, 0);
    for (int32_t j = 0; j < n; ++j)
        if (parent[j] >= 0) ++cptr[std::size_t(parent[j]) + 1];
    for (std::size_t j = 0; j < N; ++j) cptr[j + 1] += cptr[j];
    std::vector<int32_t> child(static_cast<std::size_t>(cptr[N]));
    {
        std::vector<int64_t> at(cptr.begin(), cptr.end() - 1);
        for (int32_t j = 0; j < n; ++j)
            if (parent[j] >= 0) child[std::size_t(at[parent[j]]++)] = j;
    }
    // Split the largest subtree into its children until there are kTasks or the largest is
    // small. Fixed numbers (not the thread count): the split never changes a result anyway.
    constexpr std::size_t kTasks = 8;
    constexpr int32_t kMinTask = 2048;
    std::vector<int32_t> cand;
    for (int32_t j = 0; j < n; ++j)
        if (parent[j] < 0) cand.push_back(j);
    for (;;) {
        std::size_t best = 0;
        for (std::size_t c = 1; c < cand.size(); ++c)
            if (size[cand[c]] > size[cand[best]]) best = c;
        if (cand.empty() || cand.size() >= kTasks || size[cand[best]] < kMinTask) break;
        const int32_t r = cand[best];
        cand.erase(cand.begin() + std::ptrdiff_t(best));
        for (int64_t q = cptr[r]; q < cptr[r + 1]; ++q) cand.push_back(child[q]);
    }
    // Each task: its subtree's rows in ascending order (descendants come before ancestors, so
    // that is an order of the forward substitution, and its reverse of the backward one).
    std::vector<int64_t> ptr(1, 0);
    std::vector<int32_t> rows, stack;
    std::vector<char> inTask(N, 0);
    std::sort(cand.begin(), cand.end());
    for (int32_t r : cand) {
        if (size[r] < 64) continue;  // small: with the rows above
        const std::size_t from = rows.size();
        stack.assign(1, r);
        while (!stack.empty()) {
            const int32_t v = stack.back();
            stack.pop_back();
            rows.push_back(v);
            inTask[v] = 1;
            for (int64_t q = cptr[v]; q < cptr[v + 1]; ++q) stack.push_back(child[q]);
        }
        std::sort(rows.begin() + std::ptrdiff_t(from), rows.end());
        ptr.push_back(int64_t(rows.size()));
    }
    if (ptr.size() < 3) return;  // fewer than two tasks: nothing to run side by side
    taskPtr = std::move(ptr);
    taskRows = std::move(rows);
    upper.clear();
    for (int32_t j = 0; j < n; ++j)
        if (!inTask[j]) upper.push_back(j);
}

void SparseCholesky::solve(LayerReal* Y, std::size_t W) const
{
    // Subtrees: each task all columns (32 at a time), then the rows above them split by
    // columns; the backward substitution in the opposite order.
    auto widths = [W](std::size_t c0, int max) {
        const std::size_t left = W - c0;
        return int(left >= std::size_t(max) ? max : left >= 16 ? 16 : 8);
    };
    auto taskPass = [&](bool forward) {
        tbb::parallel_for(std::size_t(0), taskPtr.size() - 1, [&](std::size_t t) {
            for (std::size_t c0 = 0; c0 < W;) {
                const int w = widths(c0, 32);
                sweepAny(*this, Y, W, c0, w, taskRows.data() + taskPtr[t],
                         std::size_t(taskPtr[t + 1] - taskPtr[t]), forward);
                c0 += std::size_t(w);
            }
        });
    };
    auto upperPass = [&](bool forward) {
        tbb::parallel_for(std::size_t(0), (W + 15) / 16, [&](std::size_t b) {
            const std::size_t c0 = b * 16;
            sweepAny(*this, Y, W, c0, widths(c0, 16), upper.data(), upper.size(), forward);
        });
    };
    taskPass(true);
    upperPass(true);
    upperPass(false);
    taskPass(false);
}

void SparseCholesky::buildRows()
{
    rowPtrR.assign(std::size_t(n) + 1, 0);
    for (int32_t j = 0; j < n; ++j)
        for (int64_t q = colPtr[j] + 1; q < colPtr[j + 1]; ++q)
            ++rowPtrR[std::size_t(rowIdx[q]) + 1];
    for (int32_t i = 0; i < n; ++i) rowPtrR[i + 1] += rowPtrR[i];
    colIdxR.resize(std::size_t(rowPtrR[n]));
    valsR.resize(std::size_t(rowPtrR[n]));
    std::vector<int64_t> at(rowPtrR.begin(), rowPtrR.end() - 1);
    for (int32_t j = 0; j < n; ++j)  // ascending j: each row's entries in column order
        for (int64_t q = colPtr[j] + 1; q < colPtr[j + 1]; ++q) {
            const int64_t t = at[rowIdx[q]]++;
            colIdxR[t] = j;
            valsR[t] = vals[q];
        }
}

namespace {
std::size_t paddedWidth(std::size_t w) { return (w + 7) / 8 * 8; }
} // namespace

void LayerPreconditioner::strandTerm(LayerReal* Y, int C) const
{
    const int64_t* sl = slot[C].data();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chainScale.size(), 512),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t s = r.begin(); s != r.end(); ++s) {
                              const LayerReal c = chainScale[s];
                              for (int k = 0; k < C; ++k) {
                                  LayerReal u = 0;
                                  for (int64_t q = chainPtr[s]; q < chainPtr[s + 1]; ++q)
                                      u += Y[sl[chainRows[q]] + k];
                                  u *= c;
                                  for (int64_t q = chainPtr[s]; q < chainPtr[s + 1]; ++q)
                                      Y[sl[chainRows[q]] + k] -= u;
                              }
                          }
                      });
}

void LayerPreconditioner::solve(LayerReal* Y, int C) const
{
    // The tip term: P after the layer solves on a uniform stack (exact, P commutes with L^-1
    // there), P^1/2 on both sides otherwise (layers.hpp).
    if (!exactStack && !chainScale.empty()) strandTerm(Y, C);
    for (std::size_t g = 0; g < groups.size(); ++g) {
        const SparseCholesky& chol = groups[g].chol;
        const std::size_t nn = std::size_t(chol.n), w = groups[g].rows.size() * std::size_t(C),
                          W = width[C][g];
        LayerReal* Yg = Y + base[C][g];
        if (w < W)
            for (std::size_t p = 0; p < nn; ++p)
                for (std::size_t c = w; c < W; ++c) Yg[p * W + c] = 0;
        chol.solve(Yg, W);
    }
    if (!chainScale.empty()) strandTerm(Y, C);
}

namespace {

// A layer Laplacian over a layer's positions.
struct Local {
    std::vector<int64_t> ptr;
    std::vector<int32_t> cols;  // local positions, ascending, diagonal included
    std::vector<double> vals;
};

// Whether the free rows form a uniform stack (layers.hpp): one group of chained layers whose
// tip quads give the group's own Laplacian L0 on the top layer. Exact integer comparisons.
bool uniformStack(const MeshData& m, const SolveSystem& s, const std::vector<int32_t>& rowOf,
                  const std::vector<int32_t>& pos, const Local* L0, const LayerPreconditioner& pc)
{
    if (pc.groups.size() != 1 || !L0) return false;
    const auto& rows = pc.groups.front().rows;
    const std::size_t K = rows.size(), nl = rows.front().size();
    // Chains: position q of member k is the only free child of position q of member k - 1.
    for (std::size_t k = 0; k < K; ++k)
        for (std::size_t q = 0; q < nl; ++q) {
            const int32_t r = rows[k][q];
            if (s.freeParent[r] != (k == 0 ? -1 : rows[k - 1][q])) return false;
            if (s.childPtr[r + 1] - s.childPtr[r] != (k + 1 < K ? 1 : 0)) return false;
        }
    // The tip quads: a hair direction is free (its upper vertex free), a tip's (upper vertex
    // fixed, lower free: it moves with the lower vertex's row) or constant.
    const std::vector<int32_t>& top = rows.back();
    std::vector<char> isTop(s.rows(), 0);
    for (int32_t r : top) isTop[r] = 1;
    std::vector<double> diag(nl, 0.0);
    std::vector<std::vector<int32_t>> nbr(nl);
    for (std::size_t b = 0; b < m.bundleCount(); ++b)
        for (int32_t k = 1; k <= m.tip[b]; ++k) {
            const int32_t* c = m.face(int32_t(b), k);
            const int32_t* p = m.face(int32_t(b), k - 1);
            for (int32_t i = 0, a = m.arity[b]; i < a; ++i) {
                const int32_t j = (i + 1) % a;
                const bool free1 = rowOf[c[i]] >= 0, free2 = rowOf[c[j]] >= 0;
                const int32_t t1 = free1 ? -1 : rowOf[p[i]], t2 = free2 ? -1 : rowOf[p[j]];
                if ((free1 && t2 >= 0) || (free2 && t1 >= 0)) return false;  // a free-tip quad
                for (int32_t t : {t1, t2})
                    if (t >= 0) {
                        if (!isTop[t]) return false;
                        diag[pos[t]] += 1.0;
                    }
                if (t1 >= 0 && t2 >= 0)
                    nbr[pos[t1]].push_back(pos[t2]), nbr[pos[t2]].push_back(pos[t1]);
            }
        }
    // The same Laplacian as L0, entry for entry (positions are the top layer's own).
    std::vector<std::pair<int32_t, double>> row;
    for (std::size_t q = 0; q < nl; ++q) {
        row.clear();
        row.emplace_back(int32_t(q), diag[q]);
        for (int32_t w : nbr[q]) row.emplace_back(w, -1.0);
        std::sort(row.begin(), row.end(),
                  [](const auto& x, const auto& y) { return x.first < y.first; });
        int64_t at = L0->ptr[q];
        for (std::size_t e = 0; e < row.size();) {
            const int32_t col = row[e].first;
            double v = 0.0;
            for (; e < row.size() && row[e].first == col; ++e) v += row[e].second;
            if (at >= L0->ptr[q + 1] || L0->cols[at] != col || L0->vals[at] != v) return false;
            ++at;
        }
        if (at != L0->ptr[q + 1]) return false;
    }
    return true;
}

// The hair-direction Laplacian's entries per row, as CSR (ptr, nb: the free neighbours, one
// entry per face-edge occurrence, so repeated) and the diagonal, which counts every face-edge
// occurrence at the row's vertex.
struct RowAdjacency {
    std::vector<double> diag;
    std::vector<int64_t> ptr;
    std::vector<int32_t> nb;
};

RowAdjacency rowAdjacency(const MeshData& m, std::size_t n, const std::vector<int32_t>& rowOf)
{
    RowAdjacency a;
    a.diag.assign(n, 0.0);
    a.ptr.assign(n + 1, 0);
    auto edges = [&](auto&& f) {
        for (std::size_t b = 0; b < m.bundleCount(); ++b)
            for (int32_t k = 1; k <= m.tip[b]; ++k) {
                const int32_t* c = m.face(int32_t(b), k);
                for (int32_t i = 0, ar = m.arity[b]; i < ar; ++i)
                    f(rowOf[c[i]], rowOf[c[(i + 1) % ar]]);
            }
    };
    edges([&](int32_t ru, int32_t rw) {
        if (ru >= 0) a.diag[ru] += 1.0;
        if (rw >= 0) a.diag[rw] += 1.0;
        if (ru >= 0 && rw >= 0) ++a.ptr[ru + 1], ++a.ptr[rw + 1];
    });
    for (std::size_t i = 0; i < n; ++i) a.ptr[i + 1] += a.ptr[i];
    a.nb.resize(static_cast<std::size_t>(a.ptr[n]));
    std::vector<int64_t> fill(a.ptr.begin(), a.ptr.end() - 1);
    edges([&](int32_t ru, int32_t rw) {
        if (ru >= 0 && rw >= 0) a.nb[fill[ru]++] = rw, a.nb[fill[rw]++] = ru;
    });
    return a;
}

// The Laplacian of layer l (rows s.byLayer[layerPtr[l] .. layerPtr[l + 1])) over its local
// positions pos, duplicate entries summed. row is scratch.
Local layerLaplacian(const SolveSystem& s, std::size_t l, const std::vector<int32_t>& pos,
                     const RowAdjacency& a, std::vector<std::pair<int32_t, double>>& row)
{
    Local L;
    L.ptr.push_back(0);
    for (int64_t j = s.layerPtr[l]; j < s.layerPtr[l + 1]; ++j) {
        const int32_t i = s.byLayer[j];
        row.clear();
        row.emplace_back(pos[i], a.diag[i]);
        for (int64_t q = a.ptr[i]; q < a.ptr[i + 1]; ++q) row.emplace_back(pos[a.nb[q]], -1.0);
        std::sort(row.begin(), row.end(),
                  [](const auto& x, const auto& y) { return x.first < y.first; });
        for (std::size_t q = 0; q < row.size(); ++q) {
            if (!L.cols.empty() && q > 0 && row[q].first == row[q - 1].first) {
                L.vals.back() += row[q].second;
                continue;
            }
            L.cols.push_back(row[q].first);
            L.vals.push_back(row[q].second);
        }
        L.ptr.push_back(int64_t(L.cols.size()));
    }
    return L;
}

// A new group from its first member layer (system rows `rows`, Laplacian L): a nested-
// dissection order, the factor of L permuted to it, and the member's rows in factor order.
// False when L is not positive definite.
bool newGroup(const Local& L, const std::vector<int32_t>& rows, LayerPreconditioner::Group& grp)
{
    const int32_t nl = int32_t(rows.size());
    std::vector<int64_t> aptr(1, 0);
    std::vector<int32_t> adj;
    for (int32_t r = 0; r < nl; ++r) {
        for (int64_t q = L.ptr[r]; q < L.ptr[r + 1]; ++q)
            if (L.cols[q] != r) adj.push_back(L.cols[q]);
        aptr.push_back(int64_t(adj.size()));
    }
    const std::vector<int32_t> order = nestedDissection(nl, aptr, adj);
    std::vector<int32_t> newOf(static_cast<std::size_t>(nl));
    for (int32_t q = 0; q < nl; ++q) newOf[order[q]] = q;
    Local P;
    P.ptr.push_back(0);
    for (int32_t q = 0; q < nl; ++q) {
        const int32_t o = order[q];
        for (int64_t t = L.ptr[o]; t < L.ptr[o + 1]; ++t) {
            P.cols.push_back(newOf[L.cols[t]]);
            P.vals.push_back(L.vals[t]);
        }
        P.ptr.push_back(int64_t(P.cols.size()));
    }
    if (!grp.chol.factor(nl, P.ptr, P.cols, P.vals)) return false;
    grp.chol.buildRows();
    grp.chol.planTasks();
    // The order is remembered through the first member's row list.
    std::vector<int32_t> first(static_cast<std::size_t>(nl));
    for (int32_t q = 0; q < nl; ++q) first[q] = rows[order[q]];
    grp.rows.push_back(std::move(first));
    return true;
}

// Where each system row's C values sit in the layer solves' right-hand sides, for C = 1 and 3.
void assignSlots(std::size_t n, LayerPreconditioner& pc)
{
    for (int C : {1, 3}) {
        pc.slot[C].assign(n, 0);
        std::size_t at = 0;
        for (const LayerPreconditioner::Group& g : pc.groups) {
            const std::size_t W = paddedWidth(g.rows.size() * std::size_t(C));
            pc.base[C].push_back(at);
            pc.width[C].push_back(W);
            // Factor order: the substitutions, which visit each row some 50 times, then walk
            // through nearby memory (the strand sweeps, once each, scatter instead).
            for (std::size_t m = 0; m < g.rows.size(); ++m)
                for (std::size_t q = 0; q < g.rows[m].size(); ++q)
                    pc.slot[C][g.rows[m][q]] = int64_t(at + q * W + m * std::size_t(C));
            at += std::size_t(g.chol.n) * W;
        }
        pc.total[C] = at;
    }
}

// The strands that are plain chains from a fixed parent up to a fixed vertex, and their
// tip-term coefficient: 1 / (K + 1) (P) on a uniform stack, (1 - 1/sqrt(K + 1)) / K (P^1/2)
// otherwise. Bottom rows in the order of their slots, so that the passes over the chains walk
// through the layer solves' right-hand sides in order (on a uniform stack: row after row).
void strandChains(const SolveSystem& s, LayerPreconditioner& pc)
{
    std::vector<int32_t> bottoms;
    for (std::size_t r = 0; r < s.rows(); ++r)
        if (s.freeParent[r] < 0) bottoms.push_back(int32_t(r));
    std::sort(bottoms.begin(), bottoms.end(),
              [&](int32_t a, int32_t b) { return pc.slot[1][a] < pc.slot[1][b]; });
    for (int32_t r : bottoms) {
        const std::size_t from = pc.chainRows.size();
        int32_t cur = r;
        pc.chainRows.push_back(cur);
        while (s.childPtr[cur + 1] - s.childPtr[cur] == 1) {
            cur = s.childRows[s.childPtr[cur]];
            pc.chainRows.push_back(cur);
        }
        if (s.childPtr[cur + 1] != s.childPtr[cur]) {  // branches: left out
            pc.chainRows.resize(from);
            continue;
        }
        const double K = double(pc.chainRows.size() - from);
        pc.chainPtr.push_back(int64_t(pc.chainRows.size()));
        pc.chainScale.push_back(
            LayerReal(pc.exactStack ? 1.0 / (K + 1.0) : (1.0 - 1.0 / std::sqrt(K + 1.0)) / K));
    }
}

} // namespace

bool buildLayerPreconditioner(const MeshData& m, const SolveSystem& s, LayerPreconditioner& out)
{
    const std::size_t V = m.vertexCount(), n = s.rows();
    std::vector<int32_t> rowOf(V, -1);
    for (std::size_t i = 0; i < n; ++i) rowOf[s.freeVertices[i]] = int32_t(i);
    const RowAdjacency adjacency = rowAdjacency(m, n, rowOf);

    // Position of each row inside its layer (rows of a layer are ascending in s.byLayer).
    std::vector<int32_t> pos(n, 0);
    const std::size_t layers = s.layerPtr.size() - 1;
    for (std::size_t l = 0; l < layers; ++l)
        for (int64_t j = s.layerPtr[l]; j < s.layerPtr[l + 1]; ++j)
            pos[s.byLayer[j]] = int32_t(j - s.layerPtr[l]);

    // Each layer joins the group of an identical Laplacian, or starts one.
    std::vector<Local> reps;  // one per group, for the identity test
    LayerPreconditioner pc;
    std::vector<std::pair<int32_t, double>> row;
    for (std::size_t l = 0; l < layers; ++l) {
        Local L = layerLaplacian(s, l, pos, adjacency, row);
        std::vector<int32_t> rows(s.byLayer.begin() + s.layerPtr[l],
                                  s.byLayer.begin() + s.layerPtr[l + 1]);
        std::size_t g = 0;
        while (g < reps.size() &&
               !(reps[g].ptr == L.ptr && reps[g].cols == L.cols && reps[g].vals == L.vals))
            ++g;
        if (g == reps.size()) {
            LayerPreconditioner::Group grp;
            if (!newGroup(L, rows, grp)) return false;
            pc.groups.push_back(std::move(grp));
            reps.push_back(std::move(L));
            continue;
        }
        // A further member: same local matrix, so the same order, through the first member.
        LayerPreconditioner::Group& grp = pc.groups[g];
        const std::vector<int32_t>& first = grp.rows.front();
        std::vector<int32_t> mine(first.size());
        for (std::size_t q = 0; q < first.size(); ++q) mine[q] = rows[pos[first[q]]];
        grp.rows.push_back(std::move(mine));
    }
    assignSlots(n, pc);
    pc.exactStack = uniformStack(m, s, rowOf, pos, reps.empty() ? nullptr : &reps.front(), pc);
    strandChains(s, pc);
    out = std::move(pc);
    return true;
}

} // namespace internal
} // namespace hairmesh

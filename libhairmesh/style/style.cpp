// SPDX-License-Identifier: Apache-2.0
// The style stack: operations applied strand by strand in the mesh frame (paper 3.4), and
// hair groups (paper 4).
#include "style/style_internal.hpp"
#include "style/operations.hpp"
#include "strands/strands_internal.hpp"
#include "util/random.hpp"
#include "util/simd.hpp"
#include "util/error.hpp"

#include <hairmesh/mesh.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <string>

namespace hairmesh {

double Ramp::evaluate(double x) const
{
    if (t.empty()) return 1.0;
    if (x <= t.front()) return v.front();
    if (x >= t.back()) return v.back();
    std::size_t k = std::size_t(std::upper_bound(t.begin(), t.end(), x) - t.begin());
    const double t0 = t[k - 1], t1 = t[k];
    const double u = t1 > t0 ? (x - t0) / (t1 - t0) : 1.0;
    return v[k - 1] + u * (v[k] - v[k - 1]);
}

namespace {

using internal::Centres;
using internal::Work;
using internal::load3;
using internal::store3;

struct Prepared {
    const StyleOp* op = nullptr;
    const internal::OpRow* row = nullptr;
    uint64_t seed = 0;
    Ramp ramp;
    std::vector<double> bundleWeight;  // per bundle
    std::vector<int32_t> groups;       // sorted
    bool invert = false;
    std::shared_ptr<Centres> centres;
};

double maskWeight(const Prepared& p, const Strands& st, std::size_t i)
{
    double w = p.bundleWeight[std::size_t(st.bundleIds[i])];
    if (!p.groups.empty()) {
        const int32_t g = st.groupIds.empty() ? 0 : st.groupIds[i];
        if (!std::binary_search(p.groups.begin(), p.groups.end(), g)) w = 0.0;
    }
    return p.invert ? 1.0 - w : w;
}

inline bool inGroup(const Strands& st, std::size_t i, int32_t onlyGroup)
{
    return onlyGroup < 0 || (st.groupIds.empty() ? 0 : st.groupIds[i]) == onlyGroup;
}

// The strand's root from its embedding (not its first point, which a style may have moved).
Vec3 embeddedRoot(const Strands& st, const internal::MeshData& m, std::size_t i)
{
    const int32_t b = st.bundleIds[i];
    const int32_t* f = m.face(b, 0);
    const double* w = st.weights.data() + st.weightOffsets[i];
    Vec3 p(0.0);
    for (int32_t c = 0; c < m.arity[b]; ++c) p += w[c] * m.positions[f[c]];
    return p;
}

// Centre curves for the strands of onlyGroup (all when < 0); leaders come from that group too.
std::shared_ptr<Centres> makeCentres(const Strands& st, const internal::MeshData& m, int32_t clumps,
                                     uint64_t seed, int32_t onlyGroup)
{
    using namespace internal;
    auto c = std::make_shared<Centres>();
    const std::size_t N = st.strandCount();
    c->ofStrand.assign(N, -1);
    if (clumps == 0) {
        c->curves = bundleCentres(m, st.synthesis);
        for (std::size_t i = 0; i < N; ++i) c->ofStrand[i] = st.bundleIds[i];
        return c;
    }
    // Leaders: per bundle the `clumps` strands with the smallest keys (counting sort by bundle).
    const std::size_t B = m.bundleCount();
    std::vector<int64_t> start(B + 1, 0);
    for (std::size_t i = 0; i < N; ++i)
        if (inGroup(st, i, onlyGroup)) ++start[std::size_t(st.bundleIds[i]) + 1];
    for (std::size_t b = 0; b < B; ++b) start[b + 1] += start[b];
    std::vector<int64_t> order(static_cast<std::size_t>(start[B])),
        fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < N; ++i)
        if (inGroup(st, i, onlyGroup))
            order[std::size_t(fill[std::size_t(st.bundleIds[i])]++)] = int64_t(i);
    std::vector<int64_t> leaders;
    std::vector<int64_t> leaderStart(B + 1, 0);
    for (std::size_t b = 0; b < B; ++b) {
        auto first = order.begin() + start[b], last = order.begin() + start[b + 1];
        const std::size_t k = std::min<std::size_t>(std::size_t(clumps), std::size_t(last - first));
        auto key = [&](int64_t i) { return hash3(seed, kLeader, uint64_t(i)); };
        std::partial_sort(first, first + std::ptrdiff_t(k), last, [&](int64_t a, int64_t bb) {
            const uint64_t ka = key(a), kb = key(bb);
            return ka < kb || (ka == kb && a < bb);
        });
        leaders.insert(leaders.end(), first, first + std::ptrdiff_t(k));
        leaderStart[b + 1] = int64_t(leaders.size());
    }
    Strands& L = c->curves;
    L.synthesis = st.synthesis;
    L.weightOffsets.assign(leaders.size() + 1, 0);
    for (std::size_t l = 0; l < leaders.size(); ++l) {
        const std::size_t i = std::size_t(leaders[l]);
        L.bundleIds.push_back(st.bundleIds[i]);
        L.weights.insert(L.weights.end(), st.weights.begin() + st.weightOffsets[i],
                         st.weights.begin() + st.weightOffsets[i + 1]);
        L.weightOffsets[l + 1] = int64_t(L.weights.size());
    }
    L.groupIds.assign(leaders.size(), 0);
    synthesize(L, m, {});
    std::vector<Vec3> leaderRoot(leaders.size());
    for (std::size_t l = 0; l < leaders.size(); ++l)
        leaderRoot[l] = embeddedRoot(st, m, std::size_t(leaders[l]));
    // Nearest leader of the same bundle, by root position.
    parallelChunks(N, 4096, {}, 0.0, 0.0, [&](std::size_t b0, std::size_t e0) {
        for (std::size_t i = b0; i < e0; ++i) {
            if (!inGroup(st, i, onlyGroup)) continue;
            const std::size_t b = std::size_t(st.bundleIds[i]);
            const Vec3 r = embeddedRoot(st, m, i);
            double best = std::numeric_limits<double>::infinity();
            for (int64_t l = leaderStart[b]; l < leaderStart[b + 1]; ++l) {
                const Vec3 d = r - leaderRoot[std::size_t(l)];
                const double d2 = d.x * d.x + d.y * d.y + d.z * d.z;
                if (d2 < best) {
                    best = d2;
                    c->ofStrand[i] = int32_t(l);
                }
            }
        }
    });
    return c;
}

// Everything a styling pass reads, shared by its chunks.
struct StyleRun {
    const Strands* st;
    const internal::MeshData* m;
    const internal::FaceFrames* ff;
    const internal::BundleRefs* refs;
    const std::vector<Prepared>* ops;
    int32_t onlyGroup;
    bool inPlace;
    float* outP;
    float* outW;
    int64_t* counts;
};

// The frame of strand i (n0 unstyled points; n after cuts, tip at tipIndex) into w.
inline void strandFrameInto(Work& w, const StyleRun& run, std::size_t i, std::size_t n0,
                            std::size_t n, double tipIndex, double length)
{
    using namespace internal;
    double* const* v = w.v;
    const int32_t b = run.st->bundleIds[i];
    const BundleRefs& refs = *run.refs;
    const std::size_t r0 = std::size_t(refs.offset[std::size_t(b)]);
    const double eps = 1e-12 * (1.0 + length);
    const bool ok =
        std::size_t(refs.offset[std::size_t(b) + 1]) - r0 == n0 &&
        kernels::frameSoA(v[Work::kBx], v[Work::kBy], v[Work::kBz], n0, refs.x.data() + r0,
                          refs.y.data() + r0, refs.z.data() + r0, eps * eps, v[Work::kTx],
                          v[Work::kTy], v[Work::kTz], v[Work::kNx], v[Work::kNy], v[Work::kNz],
                          v[Work::kQx], v[Work::kQy], v[Work::kQz], v[Work::kU]);
    if (!ok) {  // a degenerate tangent or normal somewhere: the frame with its fallbacks
        w.base.resize(n0);
        for (std::size_t j = 0; j < n0; ++j) w.base[j] = load3(v, Work::kBx, j);
        w.frame.length = length;
        strandFrameVectors(w.frame, *run.ff, *run.m, b, run.st->synthesis, w.base.data(), n0);
        for (std::size_t j = 0; j < n0; ++j) {
            store3(v, Work::kTx, j, w.frame.T[j]);
            store3(v, Work::kNx, j, w.frame.N[j]);
            store3(v, Work::kQx, j, w.frame.B[j]);
        }
    }
    if (n < n0) {  // cut before: the tip's frame at its base index
        const double u = tipIndex - double(n - 2);
        const std::size_t j = n - 1;
        const Vec3 T0 = load3(v, Work::kTx, j - 1), T1 = load3(v, Work::kTx, j);
        const Vec3 N0 = load3(v, Work::kNx, j - 1), N1 = load3(v, Work::kNx, j);
        const Vec3 T = glm::normalize(T0 + u * (T1 - T0));
        const Vec3 nn = N0 + u * (N1 - N0);
        const Vec3 N = glm::normalize(nn - glm::dot(nn, T) * T);
        store3(v, Work::kTx, j, T);
        store3(v, Work::kNx, j, N);
        store3(v, Work::kQx, j, glm::cross(T, N));
    }
}

// The points of a strand into the work arrays: unstyled (b) and styled (p), the same at first.
HAIRMESH_KERNEL void loadStrand(double* const* v, const float* src, std::size_t n)
{
    double* const bx = v[Work::kBx];
    double* const by = v[Work::kBy];
    double* const bz = v[Work::kBz];
    for (std::size_t j = 0; j < n; ++j) {
        bx[j] = src[3 * j];
        by[j] = src[3 * j + 1];
        bz[j] = src[3 * j + 2];
    }
    std::copy(bx, bx + n, v[Work::kPx]);
    std::copy(by, by + n, v[Work::kPy]);
    std::copy(bz, bz + n, v[Work::kPz]);
}

// Arc length s and t = s / length along the unstyled strand (strandArcLength); the length.
HAIRMESH_KERNEL double arcLengthInto(double* const* v, std::size_t n)
{
    double* const S = v[Work::kS];
    double* const t = v[Work::kT];
    double* const seg = v[Work::kSeg];
    internal::kernels::segmentLengths(v[Work::kBx], v[Work::kBy], v[Work::kBz], n, seg);
    S[0] = 0.0;
    for (std::size_t j = 1; j < n; ++j) S[j] = S[j - 1] + seg[j];
    const double length = S[n - 1];
    const double inv = length > 0.0 ? 1.0 / length : 0.0;
    for (std::size_t j = 0; j < n; ++j) t[j] = S[j] * inv;
    return length;
}

// The styled points back into the strand's floats.
HAIRMESH_KERNEL void storeStrand(float* dst, double* const* v, std::size_t n)
{
    const double* const px = v[Work::kPx];
    const double* const py = v[Work::kPy];
    const double* const pz = v[Work::kPz];
    for (std::size_t j = 0; j < n; ++j) {
        dst[3 * j] = float(px[j]);
        dst[3 * j + 1] = float(py[j]);
        dst[3 * j + 2] = float(pz[j]);
    }
}

// The style's operations in order on strand i (n0 points, loaded in w, unstyled length);
// dstW holds its widths. Returns the point count (a cut lowers it). The frame is built on the
// first operation that reads it.
template <internal::kernels::HashMode kHash>
HAIRMESH_KERNEL std::size_t runOperations(const StyleRun& run, Work& w, std::size_t i,
                                          std::size_t n0, double length, float* dstW)
{
    using namespace internal;
    const Strands& st = *run.st;
    StrandState s{w.v, i, st.bundleIds[i], n0, double(n0 - 1), false, dstW};
    for (const Prepared& p : *run.ops) {
        const StyleOp& op = *p.op;
        const double weight = op.amount * maskWeight(p, st, i);
        if (weight == 0.0) continue;
        if ((p.row->flags & kNeedsFrame) && !s.haveFrame) {
            strandFrameInto(w, run, i, n0, s.n, s.tipIndex, length);
            s.haveFrame = true;
        }
        kernels::rampArray(p.ramp, w.v[Work::kT], s.n, weight, w.v[Work::kA]);
        applyOperation<kHash>(ops::Operations{}, op.type, s,
                              OpInput{op, p.seed, weight, p.centres.get()});
    }
    return s.n;
}

// Style strands [b0, e0) (one chunk). In place, the chunk packs its (possibly cut) strands from
// its first offset on: a strand never writes past its own old end, so later strands of the
// chunk are intact. Inlined into one function per instruction set (see pickChunkFn).
template <internal::kernels::HashMode kHash>
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline void styleChunkBody(const StyleRun& run, std::size_t b0, std::size_t e0)
{
    const Strands& st = *run.st;
    Work w;
    int64_t pos = st.offsets[b0];
    for (std::size_t i = b0; i < e0; ++i) {
        const int64_t off = st.offsets[i];
        const std::size_t n0 = std::size_t(st.offsets[i + 1] - off);
        const float* src = st.points.data() + 3 * off;
        const float* srcW = st.widths.data() + off;
        const int64_t at = run.inPlace ? pos : off;
        float* dst = run.outP + 3 * at;
        float* dstW = run.outW + at;
        std::size_t n = n0;
        if (!inGroup(st, i, run.onlyGroup) || n0 < 2) {
            if (dst != src) {  // forward copies: dst is never after src
                std::copy(src, src + 3 * n0, dst);
                std::copy(srcW, srcW + n0, dstW);
            }
        } else {
            w.reserve(n0);
            loadStrand(w.v, src, n0);
            if (dstW != srcW) std::copy(srcW, srcW + n0, dstW);
            const double length = arcLengthInto(w.v, n0);
            n = runOperations<kHash>(run, w, i, n0, length, dstW);
            storeStrand(dst, w.v, n);
        }
        run.counts[i] = int64_t(n);
        pos += int64_t(n);
    }
}

using ChunkFn = void (*)(const StyleRun&, std::size_t, std::size_t);

void styleChunkBaseline(const StyleRun& run, std::size_t b0, std::size_t e0)
{
    styleChunkBody<internal::kernels::HashMode::Scalar>(run, b0, e0);
}

#if HAIRMESH_SIMD_DISPATCH && !defined(HAIRMESH_STYLE_NO_DISPATCH)
#define HAIRMESH_STYLE_DISPATCH 1
// The same code for wider vectors (util/simd.hpp); no FMA (the results stay the baseline's).
HAIRMESH_TARGET_AVX2 __attribute__((flatten)) void styleChunkAvx2(const StyleRun& run,
                                                                  std::size_t b0, std::size_t e0)
{
    styleChunkBody<internal::kernels::HashMode::Scalar>(run, b0, e0);
}
HAIRMESH_TARGET_AVX512 __attribute__((flatten)) void
styleChunkAvx512(const StyleRun& run, std::size_t b0, std::size_t e0)
{
    styleChunkBody<internal::kernels::HashMode::Lanes>(run, b0, e0);
}
#endif

// The widest instruction set this CPU has; HAIRMESH_SIMD=sse2 or avx2 caps it (for tests
// and comparisons: every choice gives the same bits).
ChunkFn pickChunkFn()
{
#ifdef HAIRMESH_STYLE_DISPATCH
    return internal::simdSelect<ChunkFn>(styleChunkBaseline, styleChunkAvx2, styleChunkAvx512);
#else
    return styleChunkBaseline;
#endif
}

// Every check of applyStyle, before anything changes: the style, the embedding, and the
// synthesis layout of the strands this pass styles (other groups may be cut).
void checkStyleInput(const Strands& st, const HairMesh& mesh, const Style& style,
                     int32_t onlyGroup)
{
    using namespace internal;
    const MeshData& m = meshData(mesh);
    validateStyle(style);
    checkEmbedding(st, m, mesh.topologyHash(), false, "applyStyle");
    for (std::size_t i = 0; i < st.strandCount(); ++i)
        if (inGroup(st, i, onlyGroup) &&
            st.offsets[i + 1] - st.offsets[i] != layoutCount(st.synthesis, m.tip[st.bundleIds[i]]))
            internal::throwError(
                ErrorCode::InvalidOperation, "applyStyle: strand ", i,
                " does not have the point count of its synthesis layout "
                "(cut by a length operation?): resynthesize the strands before styling "
                "them again");
}

// The weight per bundle of operation k's mask (bundles, root faces, values; groups and invert
// are applied per strand).
std::vector<double> maskBundleWeights(std::size_t k, const StyleOp& op, const HairMesh& mesh)
{
    const internal::MeshData& m = internal::meshData(mesh);
    const std::size_t B = m.bundleCount();
    std::vector<double> weight(B, 1.0);
    if (!op.mask.bundles.empty()) {
        std::vector<double> in(B, 0.0);
        for (int32_t b : op.mask.bundles) {
            if (b < 0 || std::size_t(b) >= B)
                internal::badStyleOp(k, op,
                                     "mask bundle " + std::to_string(b) +
                                         " is not a bundle of this mesh (" + std::to_string(B) +
                                         " bundles)");
            in[std::size_t(b)] = 1.0;
        }
        for (std::size_t b = 0; b < B; ++b) weight[b] *= in[b];
    }
    if (!op.mask.rootFaces.empty()) {
        std::vector<double> in(B, 0.0);
        for (int32_t f : op.mask.rootFaces) {
            FaceRef r{-1, -1};
            if (f >= 0 && f < m.faceOffset.back()) r = mesh.face(f);
            if (r.layer != 0)
                internal::badStyleOp(k, op,
                                     "mask root face " + std::to_string(f) +
                                         " is not a root face of this mesh");
            in[std::size_t(r.bundle)] = 1.0;
        }
        for (std::size_t b = 0; b < B; ++b) weight[b] *= in[b];
    }
    if (!op.mask.bundleValues.empty()) {
        if (op.mask.bundleValues.size() != B)
            internal::badStyleOp(k, op,
                                 "the mask has " + std::to_string(op.mask.bundleValues.size()) +
                                     " bundle values for " + std::to_string(B) + " bundles");
        for (std::size_t b = 0; b < B; ++b) weight[b] *= op.mask.bundleValues[b];
    }
    return weight;
}

// Every operation's row, seed, ramp, mask tables and centre curves (shared by operations with
// the same leaders).
std::vector<Prepared> prepareOperations(const Strands& st, const HairMesh& mesh,
                                        const Style& style, int32_t onlyGroup)
{
    using namespace internal;
    std::vector<Prepared> ops(style.operations.size());
    for (std::size_t k = 0; k < ops.size(); ++k) {
        const StyleOp& op = style.operations[k];
        Prepared& p = ops[k];
        p.op = &op;
        p.row = findOp(op.type);
        p.seed = hash3(style.seed, kOpSeed + k, op.seed);
        p.ramp = op.ramp.empty() ? makeRamp(p.row->ramp) : op.ramp;
        p.bundleWeight = maskBundleWeights(k, op, mesh);
        p.groups = op.mask.groups;
        std::sort(p.groups.begin(), p.groups.end());
        p.invert = op.mask.invert;
        if (p.row->flags & kUsesCentres) {
            // Operations with the same leader count share the curves.
            for (std::size_t q = 0; q < k && !p.centres; ++q)
                if (ops[q].centres && ops[q].op->clumps == op.clumps &&
                    (op.clumps == 0 || ops[q].op->seed == op.seed))
                    p.centres = ops[q].centres;
            if (!p.centres)
                p.centres = makeCentres(st, meshData(mesh), op.clumps,
                                        hash3(style.seed, kLeader, op.seed), onlyGroup);
        }
    }
    return ops;
}

bool anyFlag(const std::vector<Prepared>& ops, unsigned flag)
{
    for (const Prepared& p : ops)
        if (p.row->flags & flag) return true;
    return false;
}

// Strands whose point counts changed (a cut): points and widths packed to the new offsets.
// In place the chunks were packed each from its first offset; otherwise out holds every
// strand at its old offset.
void packCutStrands(Strands& st, const std::vector<int64_t>& counts,
                    std::vector<std::pair<std::size_t, std::size_t>> chunks, bool inPlace,
                    const float* outP, const float* outW)
{
    const std::size_t N = st.strandCount();
    Buffer<int64_t> offsets(N + 1, 0);
    for (std::size_t i = 0; i < N; ++i) offsets[i + 1] = offsets[i] + counts[i];
    if (inPlace) {
        // Slide the packed chunks down in order: each lands before the next one's data.
        std::sort(chunks.begin(), chunks.end());
        for (const auto& c : chunks) {
            const int64_t from = st.offsets[c.first], to = offsets[c.first],
                          len = offsets[c.second] - offsets[c.first];
            if (from != to) {
                std::memmove(st.points.data() + 3 * to, st.points.data() + 3 * from,
                             sizeof(float) * 3 * std::size_t(len));
                std::memmove(st.widths.data() + to, st.widths.data() + from,
                             sizeof(float) * std::size_t(len));
            }
        }
        st.points.resize(3 * std::size_t(offsets[N]));
        st.widths.resize(std::size_t(offsets[N]));
        st.offsets = std::move(offsets);
        return;
    }
    Buffer<float> points, widths;
    points.resize(3 * std::size_t(offsets[N]));
    widths.resize(static_cast<std::size_t>(offsets[N]));
    internal::parallelChunks(N, 4096, {}, 0.0, 0.0, [&](std::size_t b0, std::size_t e0) {
        for (std::size_t i = b0; i < e0; ++i) {
            const int64_t so = st.offsets[i], d = offsets[i];
            std::copy(outP + 3 * so, outP + 3 * (so + counts[i]), points.data() + 3 * d);
            std::copy(outW + so, outW + so + counts[i], widths.data() + d);
        }
    });
    st.offsets = std::move(offsets);  // copied in when the arrays wrap caller memory
    st.points = std::move(points);
    st.widths = std::move(widths);
}

}  // namespace

namespace internal {

// Apply one style to the strands whose group is onlyGroup (all when < 0), transactionally:
// check, prepare the operations, style every strand by chunks, pack cut strands.
void applyStyleImpl(Strands& st, const HairMesh& mesh, const Style& style, int32_t onlyGroup,
                    const ProgressFn& progress, Commit commit)
{
    checkStyleInput(st, mesh, style, onlyGroup);
    const std::size_t N = st.strandCount();
    if (N == 0 || style.operations.empty()) return;
    const MeshData& m = meshData(mesh);
    const std::vector<Prepared> ops = prepareOperations(st, mesh, style, onlyGroup);
    const bool anyCut = anyFlag(ops, kCuts);
    const FaceFrames ff = buildFaceFrames(m);
    const BundleRefs refs =
        anyFlag(ops, kNeedsFrame) ? buildBundleRefs(ff, m, st.synthesis) : BundleRefs{};

    // Without a progress callback nothing can interrupt the loop below (every check is done),
    // so it styles in place; with one, into new arrays swapped in at the end, so a cancel
    // leaves the strands as they were. Commit::InPlace styles in place with one too: a cancel
    // then leaves the strands marked invalid.
    const bool inPlace = !progress || commit == Commit::InPlace;
    if (progress && inPlace) StrandsState::setValid(st, false);
    Buffer<float> outPoints, outWidths;
    if (!inPlace) {
        outPoints.resize(st.points.size());
        outWidths.resize(st.widths.size());
    }
    float* const outP = inPlace ? st.points.data() : outPoints.data();
    float* const outW = inPlace ? st.widths.data() : outWidths.data();
    std::vector<int64_t> counts(N);
    const StyleRun run{&st, &m, &ff, &refs, &ops, onlyGroup, inPlace, outP, outW, counts.data()};
    const ChunkFn chunkFn = pickChunkFn();
    std::mutex chunkMutex;
    std::vector<std::pair<std::size_t, std::size_t>> chunks;
    parallelChunks(N, 256, progress, 0.0, anyCut ? 0.9 : 1.0, [&](std::size_t b0, std::size_t e0) {
        chunkFn(run, b0, e0);
        if (inPlace) {
            std::lock_guard<std::mutex> lock(chunkMutex);
            chunks.emplace_back(b0, e0);
        }
    });

    bool cut = false;
    for (std::size_t i = 0; i < N && !cut; ++i)
        cut = counts[i] != st.offsets[i + 1] - st.offsets[i];
    if (!cut) {
        if (!inPlace) {
            st.points = std::move(outPoints);  // copied in when the arrays wrap caller memory
            st.widths = std::move(outWidths);
        }
        StrandsState::setValid(st, true);
        return;
    }
    packCutStrands(st, counts, std::move(chunks), inPlace, outP, outW);
    StrandsState::setValid(st, true);
    if (progress) progress(1.0);  // done: a cancel this late changes nothing
}

}  // namespace internal

void applyStyle(Strands& strands, const HairMesh& mesh, const Style& style,
                const ProgressFn& progress)
{
    internal::applyStyleImpl(strands, mesh, style, -1, progress, Commit::Transactional);
    strands.tagChanged();
}

void applyStyle(Strands& strands, const HairMesh& mesh, const Style& style, Commit commit,
                const ProgressFn& progress)
{
    internal::applyStyleImpl(strands, mesh, style, -1, progress, commit);
    strands.tagChanged();
}

Strands growStyled(const HairMesh& mesh, const GrowOptions& options, const Style& style)
{
    validateStyle(style);
    ProgressFn growPart, stylePart;
    if (options.progress) {
        growPart = [&](double f) { return options.progress(0.5 * f); };
        stylePart = [&](double f) { return options.progress(0.5 + 0.5 * f); };
    }
    GrowOptions g = options;
    g.progress = growPart;
    Strands s = grow(mesh, g);
    applyStyle(s, mesh, style, stylePart);
    return s;
}

namespace {
void checkGroups(const std::vector<HairGroup>& groups)
{
    for (std::size_t k = 0; k < groups.size(); ++k) {
        const SynthesisOptions& a = groups[0].grow.synthesis;
        const SynthesisOptions& b = groups[k].grow.synthesis;
        if (a.spline != b.spline || a.samplesPerSegment != b.samplesPerSegment ||
            a.pointsPerStrand != b.pointsPerStrand || a.rootWidth != b.rootWidth ||
            a.tipWidth != b.tipWidth)
            internal::throwError(ErrorCode::InvalidArgument, "hair group ", groups[k].id,
                                 ": all groups must use the same synthesis options");
        for (std::size_t q = 0; q < k; ++q)
            if (groups[q].id == groups[k].id)
                internal::throwError(ErrorCode::InvalidArgument, "hair group id ", groups[k].id,
                                     " is used twice");
        try {
            validateStyle(groups[k].style);
        } catch (const Error& e) {
            internal::throwError(e.code(), "hair group ", groups[k].id, ": ", e.what());
        }
    }
}
}  // namespace

void applyGroupStyles(Strands& strands, const HairMesh& mesh, const std::vector<HairGroup>& groups,
                      const ProgressFn& progress)
{
    checkGroups(groups);
    internal::checkEmbedding(strands, internal::meshData(mesh), mesh.topologyHash(), true,
                             "applyGroupStyles");
    // Each pass is transactional on its own; run them on a copy so a failure in a later
    // group leaves the caller's strands untouched.
    Strands work = strands;
    for (std::size_t k = 0; k < groups.size(); ++k) {
        ProgressFn sub;
        if (progress) {
            const double a = double(k) / groups.size(), b = double(k + 1) / groups.size();
            sub = [&, a, b](double f) { return progress(a + (b - a) * f); };
        }
        internal::applyStyleImpl(work, mesh, groups[k].style, groups[k].id, sub,
                                     Commit::Transactional);
    }
    strands = std::move(work);
    strands.tagChanged();
}

Strands growGroups(const HairMesh& mesh, const std::vector<HairGroup>& groups,
                   const ProgressFn& progress)
{
    checkGroups(groups);
    Strands all;
    if (groups.empty()) return all;
    all.synthesis = groups[0].grow.synthesis;
    all.topologyHash = mesh.topologyHash();
    for (std::size_t k = 0; k < groups.size(); ++k) {
        GrowOptions g = groups[k].grow;
        if (progress) {
            const double a = 0.5 * k / groups.size(), b = 0.5 * (k + 1) / groups.size();
            g.progress = [&, a, b](double f) { return progress(a + (b - a) * f); };
        } else {
            g.progress = {};
        }
        Strands s = grow(mesh, g);
        const int64_t p0 = all.offsets.back(), w0 = all.weightOffsets.back();
        for (std::size_t i = 1; i < s.offsets.size(); ++i) all.offsets.push_back(s.offsets[i] + p0);
        for (std::size_t i = 1; i < s.weightOffsets.size(); ++i)
            all.weightOffsets.push_back(s.weightOffsets[i] + w0);
        all.points.insert(all.points.end(), s.points.begin(), s.points.end());
        all.widths.insert(all.widths.end(), s.widths.begin(), s.widths.end());
        all.bundleIds.insert(all.bundleIds.end(), s.bundleIds.begin(), s.bundleIds.end());
        all.groupIds.insert(all.groupIds.end(), s.bundleIds.size(), groups[k].id);
        all.weights.insert(all.weights.end(), s.weights.begin(), s.weights.end());
        all.rootPoints.insert(all.rootPoints.end(), s.rootPoints.begin(), s.rootPoints.end());
    }
    if (all.strandCount() == 0) return all;
    ProgressFn sub;
    if (progress) sub = [&](double f) { return progress(0.5 + 0.5 * f); };
    applyGroupStyles(all, mesh, groups, sub);
    return all;
}

Strands growWithDocument(const HairMesh& mesh, const StyleDocument& d, const GrowOptions& defaults)
{
    switch (d.kind) {
    case StyleDocument::Kind::Style:
        if (defaults.count <= 0 && !(defaults.density > 0.0))
            throw Error(ErrorCode::InvalidArgument,
                        "a style needs a strand count or density to grow");
        return growStyled(mesh, defaults, d.style);
    case StyleDocument::Kind::Groups: {
        std::vector<HairGroup> groups = d.groups;
        for (std::size_t k = 0; k < groups.size(); ++k) {
            groups[k].grow.synthesis = defaults.synthesis;
            if (k >= d.groupHasCount.size() || !d.groupHasCount[k]) {
                groups[k].grow.count = defaults.count;
                groups[k].grow.density = defaults.density;
            }
        }
        return growGroups(mesh, groups, defaults.progress);
    }
    case StyleDocument::Kind::Wisps: {
        WispOptions w = d.wisps;
        w.synthesis = defaults.synthesis;
        return generateWisps(mesh, w).strands;
    }
    case StyleDocument::Kind::Cylinders: {
        CylinderOptions c = d.cylinders;
        c.synthesis = defaults.synthesis;
        return generateCylinders(mesh, c).strands;
    }
    }
    throw Error(ErrorCode::InvalidArgument, "unknown style document kind");
}

}  // namespace hairmesh

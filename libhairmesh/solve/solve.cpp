// SPDX-License-Identifier: Apache-2.0
// The public internal-vertex solve: option checks, the system cache, the right-hand side, the
// PCG and the write-back (the mesh changes only after everything succeeded).
#include "solve/system.hpp"
#include "util/error.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <glm/common.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <mutex>
#include <sstream>

namespace hairmesh {

using internal::SolveSystem;
using SystemPtr = std::shared_ptr<const SolveSystem>;

namespace {

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b)
{
    return std::chrono::duration<double>(b - a).count();
}

std::vector<int32_t> checkOptions(const HairMesh& mesh, const SolveOptions& o)
{
    if (!(o.tolerance >= 0.0) || !std::isfinite(o.tolerance))
        throw Error(ErrorCode::InvalidArgument,
                    "relax: the tolerance must be a finite number >= 0");
    if (o.maxIterations < 0)
        throw Error(ErrorCode::InvalidArgument, "relax: maxIterations must be >= 0");
    if (o.axes == 0 || (o.axes & ~uint32_t(AxisAll)) != 0)
        throw Error(ErrorCode::InvalidArgument,
                    "relax: axes must be a non-empty combination of AxisX, AxisY, AxisZ");
    if (o.preconditioner != Preconditioner::None && o.preconditioner != Preconditioner::Jacobi &&
        o.preconditioner != Preconditioner::Strand && o.preconditioner != Preconditioner::Layers)
        throw Error(ErrorCode::InvalidArgument, "relax: unknown preconditioner");
    if (o.underConstrained != UnderConstrainedRule::Fail &&
        o.underConstrained != UnderConstrainedRule::AnchorLowest)
        throw Error(ErrorCode::InvalidArgument, "relax: unknown under-constrained rule");
    const int64_t V = int64_t(mesh.vertexCount());
    std::vector<int32_t> pins(o.pins);
    for (int32_t p : pins)
        if (p < 0 || p >= V)
            internal::throwError(ErrorCode::InvalidArgument, "relax: pinned vertex ", p,
                                 " is out of range (the mesh has ", V, " vertices)");
    std::sort(pins.begin(), pins.end());
    pins.erase(std::unique(pins.begin(), pins.end()), pins.end());
    return pins;
}

void checkFinite(const HairMesh& mesh)
{
    Span<const Vec3> pos = mesh.positions();
    const std::size_t V = pos.size();
    // The lowest bad vertex, whatever the threads (a parallel minimum).
    const std::size_t bad = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, V, 8192), V,
        [&](const tbb::blocked_range<std::size_t>& r, std::size_t found) {
            for (std::size_t v = r.begin(); v != r.end() && v < found; ++v)
                if (!std::isfinite(pos[v].x) || !std::isfinite(pos[v].y) ||
                    !std::isfinite(pos[v].z))
                    return v;
            return found;
        },
        [](std::size_t a, std::size_t b) { return std::min(a, b); });
    if (bad < V) {
        std::ostringstream s;
        s << "relax: vertex " << bad << " has a non-finite position (" << pos[bad].x << ", "
          << pos[bad].y << ", " << pos[bad].z << ")";
        throw Error(ErrorCode::InvalidArgument, s.str());
    }
}

bool matches(const SolveSystem& s, const HairMesh& mesh, const std::vector<int32_t>& pins,
             UnderConstrainedRule rule)
{
    return s.revision == mesh.topologyRevision() && s.vertexCount == mesh.vertexCount() &&
           s.rule == rule && s.pins == pins;
}

SystemPtr build(const HairMesh& mesh, const std::vector<int32_t>& pins, UnderConstrainedRule rule)
{
    auto ext = mesh.externalMask();
    return std::make_shared<const SolveSystem>(
        internal::assemble(internal::meshData(mesh), ext, pins, rule));
}

// The origin: centre of the bounding box of the fixed vertices coupled to free ones, so the
// relative tolerance measures the shape, not the distance from the world origin.
Vec3 originOf(const SolveSystem& s, Span<const Vec3> pos)
{
    if (s.coupledFixed.empty()) return Vec3(0.0);
    Vec3 lo(pos[s.coupledFixed[0]]), hi(lo);
    for (int32_t v : s.coupledFixed) {
        lo = glm::min(lo, pos[v]);
        hi = glm::max(hi, pos[v]);
    }
    return 0.5 * (lo + hi);
}

// b_i = -sum over fixed j of A_ij (x_j - origin), interleaved.
void rhsOf(const SolveSystem& s, Span<const Vec3> pos, const Vec3& origin, std::vector<double>& B)
{
    const std::size_t n = s.rows();
    B.resize(3 * n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) {
                              Vec3 b(0.0);
                              for (int64_t k = s.fixPtr[i]; k < s.fixPtr[i + 1]; ++k)
                                  b -= double(s.fixVals[k]) * (pos[s.fixCols[k]] - origin);
                              B[3 * i] = b.x;
                              B[3 * i + 1] = b.y;
                              B[3 * i + 2] = b.z;
                          }
                      });
}

SolveResult solveWith(const SystemPtr& sys, bool reused, double assembleSeconds, HairMesh& mesh,
                      const SolveOptions& o)
{
    auto t0 = std::chrono::steady_clock::now();
    const SolveSystem& s = *sys;
    const std::size_t n = s.rows();
    SolveResult res;
    res.freeVertices = n;
    res.fixedVertices = s.fixedCount;
    res.anchored = s.anchored;
    res.reusedSystem = reused;
    res.assembleSeconds = assembleSeconds;
    if (n == 0) {
        std::ostringstream msg;
        msg << "relax: nothing to solve: all " << mesh.vertexCount()
            << " vertices are fixed (root layer, external or pinned)";
        throw Error(ErrorCode::InvalidOperation, msg.str());
    }
    Span<const Vec3> pos = static_cast<const HairMesh&>(mesh).positions();
    const Vec3 origin = originOf(s, pos);
    std::unique_lock<std::mutex> lock(s.workspace->mutex, std::try_to_lock);
    internal::PcgWorkspace local;
    internal::PcgWorkspace& ws = lock.owns_lock() ? s.workspace->ws : local;
    std::vector<double>& B = ws.B;
    std::vector<double>& X = ws.X;
    X.resize(3 * n + 1);  // + 1: padding for the AVX2 product (ctl.paddedX)
    rhsOf(s, pos, origin, B);
    // Rows one after another cost a millisecond a pass at 100k rows: these passes are parallel.
    auto forRows = [n](auto&& f) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t i = r.begin(); i != r.end(); ++i)
                                  f(i);
                          });
    };
    forRows([&](std::size_t i) {
        const Vec3 p = pos[s.freeVertices[i]] - origin;
        const bool keep[3] = {o.warmStart || !(o.axes & AxisX), o.warmStart || !(o.axes & AxisY),
                              o.warmStart || !(o.axes & AxisZ)};
        for (int k = 0; k < 3; ++k) X[3 * i + k] = keep[k] ? p[k] : 0.0;
    });
    internal::PcgControl ctl;
    ctl.tolerance = o.tolerance;
    ctl.maxIterations = o.maxIterations;
    ctl.jacobi = o.preconditioner == Preconditioner::Jacobi;
    ctl.strand =
        o.preconditioner == Preconditioner::Strand || o.preconditioner == Preconditioner::Layers;
    if (o.preconditioner == Preconditioner::Layers) {
        internal::LazyLayers& lazy = *s.layers;
        std::call_once(lazy.once, [&] {
            lazy.ok = internal::buildLayerPreconditioner(internal::meshData(mesh), s, lazy.pc);
        });
        // A layer Laplacian that is not positive definite (ruled out by assemble's checks)
        // falls back to the diagonal layer scaling of the strand preconditioner.
        if (lazy.ok) ctl.layers = &lazy.pc;
    }
    ctl.progress = &o.progress;
    ctl.workspace = &ws;
    ctl.paddedX = true;
    res.state = internal::blockPcg(s, B.data(), X.data(), o.axes, ctl);
    std::atomic<bool> finite{true};
    forRows([&](std::size_t i) {
        if (!std::isfinite(X[3 * i]) || !std::isfinite(X[3 * i + 1]) ||
            !std::isfinite(X[3 * i + 2]))
            finite = false;
    });
    if (!finite)
        throw Error(ErrorCode::Unknown,
                    "relax: the solve produced non-finite values; the mesh is unchanged");
    Span<Vec3> out = mesh.positions();
    forRows([&](std::size_t i) {
        out[s.freeVertices[i]] = origin + Vec3(X[3 * i], X[3 * i + 1], X[3 * i + 2]);
    });
    res.solveSeconds = seconds(t0, std::chrono::steady_clock::now());
    return res;
}

// Apply a move and undo it if the relax throws.
template <typename Relax>
SolveResult moveThenRelax(HairMesh& mesh, Span<const int32_t> ids, Span<const Vec3> positions,
                          const SolveOptions& o, const SolveSystem* sys, Relax&& relax)
{
    if (ids.size() != positions.size())
        internal::throwError(ErrorCode::InvalidArgument, "moveExternalVertices: ", ids.size(),
                             " vertex ids but ", positions.size(), " positions");
    const int64_t V = int64_t(mesh.vertexCount());
    for (std::size_t i = 0; i < ids.size(); ++i) {
        if (ids[i] < 0 || ids[i] >= V)
            internal::throwError(ErrorCode::InvalidArgument, "moveExternalVertices: vertex ",
                                 ids[i], " is out of range (the mesh has ", V, " vertices)");
        const Vec3& p = positions[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            internal::throwError(ErrorCode::InvalidArgument,
                                 "moveExternalVertices: the position for vertex ", ids[i],
                                 " is not finite");
        // The bound validate() holds every mesh to (strands are float): a move past it would
        // leave a mesh that its own reader refuses.
        if (std::abs(p.x) > kMaxCoordinate || std::abs(p.y) > kMaxCoordinate ||
            std::abs(p.z) > kMaxCoordinate)
            internal::throwError(ErrorCode::InvalidArgument,
                                 "moveExternalVertices: the position for vertex ", ids[i],
                                 " has a coordinate beyond +-", kMaxCoordinate);
        // Free rows are ascending vertex ids: a binary search, no per-vertex mask to build.
        if (sys && std::binary_search(sys->freeVertices.begin(), sys->freeVertices.end(), ids[i]))
            internal::throwError(
                ErrorCode::InvalidArgument, "moveExternalVertices: vertex ", ids[i],
                " is internal, so the solver places it; pin it (SolveOptions::pins) to move it");
    }
    Span<Vec3> pos = mesh.positions();
    std::vector<Vec3> old(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) old[i] = pos[ids[i]];
    for (std::size_t i = 0; i < ids.size(); ++i) pos[ids[i]] = positions[i];
    try {
        return relax();
    } catch (...) {
        for (std::size_t i = ids.size(); i-- > 0;) pos[ids[i]] = old[i];
        throw;
    }
}

InternalSystem exportSystem(const SolveSystem& s, const HairMesh& mesh)
{
    InternalSystem e;
    const std::size_t n = s.rows();
    e.freeVertices = s.freeVertices;
    e.rowOffsets = s.rowPtr;
    e.columns = s.cols;
    e.values.resize(s.cols.size());
    for (std::size_t k = 0; k < s.cols.size(); ++k)
        e.values[k] = s.small ? double(s.vals8[k]) : double(s.valsF[k]);
    Span<const Vec3> pos = mesh.positions();
    e.origin = originOf(s, pos);
    std::vector<double> B;
    rhsOf(s, pos, e.origin, B);
    e.rhs.resize(n);
    e.start.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        e.rhs[i] = Vec3(B[3 * i], B[3 * i + 1], B[3 * i + 2]);
        e.start[i] = pos[s.freeVertices[i]] - e.origin;
    }
    return e;
}

// The process-wide cache behind the free functions.
struct GlobalCache {
    std::mutex mutex;
    std::deque<SystemPtr> entries;  // most recent first
    static constexpr std::size_t kCapacity = 2;

    SystemPtr get(const HairMesh& mesh, const std::vector<int32_t>& pins, UnderConstrainedRule rule,
                  bool& reused, double& assembleSeconds)
    {
        {
            std::lock_guard<std::mutex> lock(mutex);
            for (std::size_t i = 0; i < entries.size(); ++i)
                if (matches(*entries[i], mesh, pins, rule)) {
                    SystemPtr p = entries[i];
                    entries.erase(entries.begin() + std::ptrdiff_t(i));
                    entries.push_front(p);
                    reused = true;
                    return p;
                }
        }
        auto t0 = std::chrono::steady_clock::now();
        SystemPtr p = build(mesh, pins, rule);  // outside the lock: other meshes keep solving
        assembleSeconds = seconds(t0, std::chrono::steady_clock::now());
        reused = false;
        std::lock_guard<std::mutex> lock(mutex);
        entries.push_front(p);
        while (entries.size() > kCapacity) entries.pop_back();
        return p;
    }
};

GlobalCache& globalCache()
{
    static GlobalCache c;
    return c;
}

// The entry points, shared by the solver's members and the free functions; Cache is the
// solver's own (one system) or the process-wide GlobalCache.
struct Prepared {
    SystemPtr system;
    bool reused = false;
    double assembleSeconds = 0.0;
};

// Checks the options and the positions, then the system from the cache.
template <typename Cache>
Prepared prepare(Cache& cache, const HairMesh& mesh, const SolveOptions& o)
{
    const std::vector<int32_t> pins = checkOptions(mesh, o);
    checkFinite(mesh);
    Prepared p;
    p.system = cache.get(mesh, pins, o.underConstrained, p.reused, p.assembleSeconds);
    return p;
}

template <typename Cache>
SolveResult relaxWith(Cache& cache, HairMesh& mesh, const SolveOptions& o)
{
    const Prepared p = prepare(cache, mesh, o);
    return solveWith(p.system, p.reused, p.assembleSeconds, mesh, o);
}

template <typename Cache>
SolveResult moveWith(Cache& cache, HairMesh& mesh, Span<const int32_t> ids,
                     Span<const Vec3> positions, const SolveOptions& o)
{
    const Prepared p = prepare(cache, mesh, o);
    return moveThenRelax(mesh, ids, positions, o, p.system.get(), [&]() {
        if (p.system->rows() == 0) {  // a move with nothing to relax is not an error
            SolveResult r;
            r.state.success = true;
            r.fixedVertices = p.system->fixedCount;
            return r;
        }
        return solveWith(p.system, p.reused, p.assembleSeconds, mesh, o);
    });
}

template <typename Cache>
InternalSystem systemWith(Cache& cache, const HairMesh& mesh, const SolveOptions& o)
{
    return exportSystem(*prepare(cache, mesh, o).system, mesh);
}

} // namespace

struct InternalSolver::Impl {
    SystemPtr system;

    SystemPtr get(const HairMesh& mesh, const std::vector<int32_t>& pins, UnderConstrainedRule rule,
                  bool& reused, double& assembleSeconds)
    {
        if (system && matches(*system, mesh, pins, rule)) {
            reused = true;
            return system;
        }
        system.reset();
        auto t0 = std::chrono::steady_clock::now();
        system = build(mesh, pins, rule);
        assembleSeconds = seconds(t0, std::chrono::steady_clock::now());
        reused = false;
        return system;
    }
};

InternalSolver::InternalSolver() : mImpl(std::make_unique<Impl>()) {}
InternalSolver::~InternalSolver() = default;
InternalSolver::InternalSolver(InternalSolver&&) noexcept = default;
InternalSolver& InternalSolver::operator=(InternalSolver&&) noexcept = default;
void InternalSolver::clear() { mImpl->system.reset(); }

SolveResult InternalSolver::relax(HairMesh& mesh, const SolveOptions& options)
{
    return relaxWith(*mImpl, mesh, options);
}

SolveResult InternalSolver::moveExternal(HairMesh& mesh, Span<const int32_t> ids,
                                         Span<const Vec3> positions, const SolveOptions& options)
{
    return moveWith(*mImpl, mesh, ids, positions, options);
}

InternalSystem InternalSolver::system(const HairMesh& mesh, const SolveOptions& options)
{
    return systemWith(*mImpl, mesh, options);
}

SolveResult relaxInternal(HairMesh& mesh, const SolveOptions& options)
{
    return relaxWith(globalCache(), mesh, options);
}

SolveResult moveExternalVertices(HairMesh& mesh, Span<const int32_t> ids,
                                 Span<const Vec3> positions, const SolveOptions& options)
{
    return moveWith(globalCache(), mesh, ids, positions, options);
}

InternalSystem internalSystem(const HairMesh& mesh, const SolveOptions& options)
{
    return systemWith(globalCache(), mesh, options);
}

void releaseSolverCache()
{
    GlobalCache& c = globalCache();
    std::lock_guard<std::mutex> lock(c.mutex);
    c.entries.clear();
}

} // namespace hairmesh

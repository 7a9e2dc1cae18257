// SPDX-License-Identifier: Apache-2.0
// Internal vertex solve (paper 3.3): our block Jacobi PCG against Eigen's ConjugateGradient
// (RowMajor, Lower|Upper: its OpenMP-parallel form, x, y, z one after another) and Eigen's
// SimplicialLDLT, on the same system, tolerance and start; plus a memory-bandwidth floor and a
// warm re-solve after an edit. Prints Markdown for docs/benchmarks.md.
//
// Meshes: a q x q grid of unit quads extruded 11 layers, the external vertices bent and twisted
// (the internal ones left straight, far from optimal). Only internal vertices are free:
// q = 101 gives 100,000 free vertices, q = 317 gives 998,560.
// HAIRMESH_BENCH_SMALL=1 runs only the 100k mesh, HAIRMESH_BENCH_QUICK=1 only the per-iteration
// figures, HAIRMESH_BENCH_WARM_ONLY=1 only the warm re-solves after an edit
// (HAIRMESH_BENCH_LAYERS_ONLY=1: only their layers-preconditioner rows). The 1M mesh's runs to
// tolerance are capped at 300 iterations (a full run takes thousands) and its SimplicialLDLT runs
// only with HAIRMESH_BENCH_LDLT_1M=1 (its factorisation alone takes far longer than the whole
// benchmark should).
#include <fixtures/grid.hpp>
#include <hairmesh/hairmesh.hpp>
#include <hairmesh/solve.hpp>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace hairmesh;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of the calling thread: with one thread (all work runs on the caller) it is immune to
// the time slicing of a shared machine, though not to its cache and memory traffic.
double threadCpu()
{
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}
bool gThreadCpu = false;

// A stopwatch on the wall clock, or on the thread's CPU clock when gThreadCpu is set.
struct Stopwatch {
    Clock::time_point wall = Clock::now();
    double cpu = threadCpu();
    double seconds() const { return gThreadCpu ? threadCpu() - cpu : since(wall); }
};

// The fastest of several runs: on a shared machine the others measure the neighbours.
template <typename F>
double best(int reps, F&& f)
{
    double t = 1e300;
    for (int i = 0; i < reps; ++i) t = std::min(t, f());
    return t;
}

template <typename F>
double median(int reps, F&& f)
{
    std::vector<double> t;
    for (int i = 0; i < reps; ++i) t.push_back(f());
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

HairMesh benchMesh(int q, int layers)
{
    HairMesh m = fixtures::gridMesh(q, q, [](int x, int z) { return Vec3(x, 0.0, z); },
                                    fixtures::GridFaces::ReversedQuads);
    fixtures::extrudeTranslated(m, layers, Vec3(0, q / 10.0, 0));
    auto cls = m.classifyVertices();
    Span<Vec3> pos = m.positions();
    const double s = 1.0 / q;
    for (std::size_t v = 0; v < pos.size(); ++v) {
        if (cls[v] != VertexClass::External) continue;
        const double y = pos[v].y * s, x = pos[v].x * s, z = pos[v].z * s;
        pos[v].x += q * (0.3 * y * y + 0.1 * std::sin(6.0 * z + 3.0 * y));
        pos[v].z += q * 0.1 * std::cos(4.0 * x) * y;
        pos[v].y += q * 0.05 * x * y;
    }
    return m;
}

// STREAM-style triad a = b + s c with TBB, best of several runs, in GB/s (24 bytes/element:
// two reads, one write; write-allocate traffic not counted, as in STREAM).
double triadBandwidth(std::size_t bytesTotal)
{
    const std::size_t n = std::max<std::size_t>(1 << 16, bytesTotal / 24);
    std::vector<double> a(n), b(n, 1.0), c(n, 2.0);
    auto run = [&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, n, 1 << 14),
            [&](const tbb::blocked_range<std::size_t>& r) {
                for (std::size_t i = r.begin(); i != r.end(); ++i)
                    a[i] = b[i] + 0.5 * c[i];
            },
            tbb::static_partitioner());
    };
    run();
    const int reps = std::max<int>(3, int(2e9 / double(24 * n)));
    double best = 1e30;
    for (int i = 0; i < reps; ++i) {
        Stopwatch w;  // the same clock as the iterations it is compared with
        run();
        best = std::min(best, w.seconds());
    }
    if (a[n / 2] != 2.0) std::printf("(triad check failed)\n");
    return 24.0 * double(n) / best / 1e9;
}

using RowMat = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
using ColMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

RowMat eigenMatrix(const InternalSystem& s)
{
    const int n = int(s.freeVertices.size());
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(s.columns.size());
    for (int i = 0; i < n; ++i)
        for (int64_t k = s.rowOffsets[i]; k < s.rowOffsets[i + 1]; ++k)
            t.emplace_back(i, s.columns[k], s.values[k]);
    RowMat A(n, n);
    A.setFromTriplets(t.begin(), t.end());
    A.makeCompressed();
    return A;
}

struct Column {
    Eigen::VectorXd b, x0;
};

Column column(const InternalSystem& s, int k)
{
    const int n = int(s.freeVertices.size());
    Column c{Eigen::VectorXd(n), Eigen::VectorXd(n)};
    for (int i = 0; i < n; ++i) {
        c.b[i] = s.rhs[i][k];
        c.x0[i] = s.start[i][k];
    }
    return c;
}

struct Flags {
    bool quick = false;    // per iteration only
    bool warmOnly = false; // only the warm re-solves (HAIRMESH_BENCH_WARM_ONLY=1)
    bool warmJacobi = true;  // Jacobi and strand rows in the warm re-solves, not only layers
    bool ldlt = true;
    bool warmEdit = true;
    int tolCap = 0;        // cap iterations of the time-to-tolerance runs (0: none)
};

// Run f with `threads` threads for both TBB (ours) and OpenMP (Eigen).
template <typename F>
auto withThreads(int threads, F&& f)
{
#ifdef _OPENMP
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
#endif
    Eigen::setNbThreads(threads);
    tbb::task_arena arena(threads);
    auto r = arena.execute(f);
#ifdef _OPENMP
    omp_set_num_threads(before);
#endif
    Eigen::setNbThreads(0);
    return r;
}

// Warm re-solve after an edit of 1% of the external vertices: a brush (the external vertices
// nearest one point, moved with a smooth falloff) and a scattered selection, at two tolerances,
// with the deviation from the converged (1e-12) result of the same edit.
void warmEdits(const HairMesh& base, const HairMesh& oursSolved, InternalSolver& solver,
               const SolveOptions& opt, const Flags& flags, int hw)
{
    Vec3 lo(1e300), hi(-1e300);
    for (const Vec3& p : base.positions()) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const double diag = glm::length(hi - lo);
    // Warm re-solve after an edit of 1% of the external vertices: a brush (the external
    // vertices nearest one point, moved with a smooth falloff) and a scattered selection. At
    // several tolerances, with the deviation from the converged (1e-12) result.
    auto cls = oursSolved.classifyVertices();
    std::vector<int32_t> ext;
    for (std::size_t v = 0; v < cls.size(); ++v)
        if (cls[v] == VertexClass::External) ext.push_back(int32_t(v));
    const std::size_t count = std::max<std::size_t>(1, ext.size() / 100);
    std::printf(
        "\nWarm re-solve after moving %zu of %zu external vertices (moveExternal, system cached), "
        "%d threads:\n\n",
        count, ext.size(), hw);
    std::printf("| edit, preconditioner | threads | tolerance | iterations | time (median) | max "
                "deviation from converged / bbox diagonal |\n");
    std::printf("|---|---|---|---|---|---|\n");
    for (int mode = 0; mode < 2; ++mode) {
        std::vector<int32_t> ids;
        std::vector<Vec3> to;
        Span<const Vec3> p = static_cast<const HairMesh&>(oursSolved).positions();
        if (mode == 0) {
            const Vec3 c = p[ext[ext.size() / 3]];
            std::vector<int32_t> sorted = ext;
            std::partial_sort(sorted.begin(), sorted.begin() + std::ptrdiff_t(count), sorted.end(),
                              [&](int32_t a, int32_t b) {
                                  return glm::length(p[a] - c) < glm::length(p[b] - c);
                              });
            ids.assign(sorted.begin(), sorted.begin() + std::ptrdiff_t(count));
            const double r = glm::length(p[ids.back()] - c) + 1e-9;
            for (int32_t v : ids) {
                const double w = 1.0 - glm::length(p[v] - c) / r;
                to.push_back(p[v] + Vec3(2.0, 1.0, -1.0) * (w * w));
            }
        } else {
            for (std::size_t i = 0; i < count; ++i) {
                int32_t v = ext[(i * 7919) % ext.size()];
                ids.push_back(v);
                to.push_back(p[v] + Vec3(0.3, 0.1, -0.2));
            }
        }
        HairMesh exact = oursSolved;
        SolveOptions exactOpt = opt;
        exactOpt.tolerance = 1e-12;
        exactOpt.maxIterations = 20000;
        exactOpt.preconditioner = Preconditioner::Layers;
        solver.moveExternal(exact, {ids.data(), ids.size()}, {to.data(), to.size()}, exactOpt);
        const Preconditioner pcs[] = {Preconditioner::Jacobi, Preconditioner::Strand,
                                      Preconditioner::Layers};
        for (Preconditioner pc : pcs)
            for (double t : {1e-8, 1e-4}) {
                if (pc != Preconditioner::Layers && !flags.warmJacobi) continue;
                SolveOptions o = opt;
                o.tolerance = t;
                o.preconditioner = pc;
                const bool fast = pc == Preconditioner::Layers;
                // Layers: also on one thread, on the thread's CPU clock (immune to time slicing).
                for (int threads : {hw, 1}) {
                    if (threads == 1 && (!fast || hw == 1)) continue;
                    gThreadCpu = threads == 1;
                    SolveResult last;
                    HairMesh m;
                    const double secs = withThreads(threads, [&] {
                        return median(fast ? 9 : 3, [&] {
                            m = oursSolved;
                            Stopwatch w;
                            last = solver.moveExternal(m, {ids.data(), ids.size()},
                                                       {to.data(), to.size()}, o);
                            return w.seconds();
                        });
                    });
                    gThreadCpu = false;
                    double dev = 0.0;
                    for (std::size_t v = 0; v < m.vertexCount(); ++v)
                        dev = std::max(dev, glm::length(m.positions()[v] - exact.positions()[v]));
                    const char* name = pc == Preconditioner::Jacobi   ? "Jacobi"
                                       : pc == Preconditioner::Strand ? "strand"
                                                                      : "layers";
                    std::printf("| %s, %s | %s | %.0e | %d | %.2f ms | %.1e |\n",
                                mode == 0 ? "brush, smooth falloff" : "scattered", name,
                                threads == 1 ? "1 (thread CPU time)"
                                             : std::to_string(threads).c_str(),
                                t, last.state.iterations, secs * 1e3, dev / diag);
                }
            }
    }
}

void runCase(const char* label, int q, const Flags& flags)
{
    auto tb = Clock::now();
    HairMesh base = benchMesh(q, 11);
    const double buildS = since(tb);
    SolveOptions opt;  // tolerance 1e-8, warm start
    opt.preconditioner = Preconditioner::Jacobi;  // like for like with Eigen's CG
    InternalSolver solver;
    {
        HairMesh m = base;
        SolveOptions one = opt;
        one.maxIterations = 1;
        SolveResult r = solver.relax(m, one);
        std::printf("\n#### %s: %zu free, %zu fixed vertices (mesh built in %.2f s, system "
                    "assembled in %.3f s)\n\n",
                    label, r.freeVertices, r.fixedVertices, buildS, r.assembleSeconds);
    }
    InternalSystem sys = solver.system(base, opt);
    const std::size_t n = sys.freeVertices.size(), nnz = sys.columns.size();
    const RowMat A = eigenMatrix(sys);
    Eigen::ConjugateGradient<RowMat, Eigen::Lower | Eigen::Upper> cg;
    cg.compute(A);
    Column cols[3] = {column(sys, 0), column(sys, 1), column(sys, 2)};

    const int hw = tbb::info::default_concurrency();
    HairMesh oursSolved = base;
    if (flags.warmOnly) {
        SolveOptions o = opt;
        o.preconditioner = Preconditioner::Layers;
        solver.relax(oursSolved, o);
        warmEdits(base, oursSolved, solver, opt, flags, hw);
        return;
    }
    // Per iteration: the difference of two fixed-iteration runs (set-up cancels), median of 5.
    const int n1 = q > 200 ? 5 : 20, n2 = q > 200 ? 35 : 120;
    auto oursFixed = [&](int iters, uint32_t axes, Preconditioner pc = Preconditioner::Jacobi) {
        return best(5, [&] {
            HairMesh m = base;
            SolveOptions o = opt;
            o.preconditioner = pc;
            o.tolerance = 0.0;
            o.maxIterations = iters;
            o.axes = axes;
            Stopwatch w;
            solver.relax(m, o);
            return w.seconds();
        });
    };
    auto eigenFixed = [&](int iters, int ncols) {
        return best(5, [&] {
            cg.setTolerance(0.0);
            cg.setMaxIterations(iters);
            Stopwatch w;
            for (int k = 0; k < ncols; ++k) {
                Eigen::VectorXd x = cg.solveWithGuess(cols[k].b, cols[k].x0);
                if (!std::isfinite(x[0])) std::printf("(eigen nan)\n");
            }
            return w.seconds();
        });
    };
    struct PerIter { double ours3, ours1, eig1, eig3; };
    auto perIteration = [&] {
        PerIter r;
        r.ours3 = (oursFixed(n2, AxisAll) - oursFixed(n1, AxisAll)) / (n2 - n1);
        r.ours1 = (oursFixed(n2, AxisX) - oursFixed(n1, AxisX)) / (n2 - n1);
        r.eig1 = (eigenFixed(n2, 1) - eigenFixed(n1, 1)) / (n2 - n1);
        r.eig3 = (eigenFixed(n2, 3) - eigenFixed(n1, 3)) / (n2 - n1);
        return r;
    };

    // Bytes an iteration must move (each array element once; write-allocate not counted).
    const double matBytes = 8.0 * (n + 1) + 4.0 * nnz + 1.0 * nnz;  // rowPtr, cols, int8 values
    const double vec3 = 24.0 * n, vec1 = 8.0 * n;
    // A: P read, Q write; B: R, Q read, R write; C: X, P, R read, X, P write; D^-1 in B and C.
    const double bytes3 = matBytes + 10 * vec3 + 16.0 * n, bytes1 = matBytes + 10 * vec1 + 16.0 * n;

    std::printf("Per iteration (the same system; Eigen's x, y, z are three solves):\n\n");
    std::printf(
        "| threads | ours x,y,z block | ours one coord. | Eigen CG one coord. | Eigen CG x,y,z | "
        "Eigen/ours one coord. | Eigen/ours x,y,z | floor x,y,z (triad GB/s) | ours/floor x,y,z | "
        "floor one coord. | ours/floor one |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    std::vector<int> threadCounts = {hw};
    if (hw > 1) threadCounts.push_back(1);
    std::vector<PerIter> perThreads;
    std::vector<double> dram;
    for (int t : threadCounts) {
        gThreadCpu = t == 1;
        PerIter r = withThreads(t, perIteration);
        const double bw3 = withThreads(t, [&] { return triadBandwidth(std::size_t(bytes3)); });
        const double bw1 = withThreads(t, [&] { return triadBandwidth(std::size_t(bytes1)); });
        // The memory (DRAM) bandwidth: a triad over 1 GiB, far beyond any cache.
        dram.push_back(withThreads(t, [&] { return triadBandwidth(std::size_t(1) << 30); }));
        perThreads.push_back(r);
        gThreadCpu = false;
        const double floor3 = bytes3 / (bw3 * 1e9), floor1 = bytes1 / (bw1 * 1e9);
        std::printf("| %s | %.3f ms | %.3f ms | %.3f ms | %.3f ms | %.2fx | %.2fx | %.3f ms (%.1f) "
                    "| %.2fx | "
                    "%.3f ms (%.1f) | %.2fx |\n",
                    t == 1 ? "1 (thread CPU time)" : std::to_string(t).c_str(), r.ours3 * 1e3,
                    r.ours1 * 1e3, r.eig1 * 1e3, r.eig3 * 1e3, r.eig1 / r.ours1, r.eig3 / r.ours3,
                    floor3 * 1e3, bw3, r.ours3 / floor3, floor1 * 1e3, bw1, r.ours1 / floor1);
    }
    std::printf(
        "\nAgainst the memory (DRAM) bandwidth, a triad over 1 GiB of arrays (where the footprint "
        "fits a cache in part, an iteration can beat this floor):\n\n");
    std::printf("| threads | DRAM triad GB/s | floor x,y,z | ours/floor x,y,z | floor one coord. | "
                "ours/floor one |\n");
    std::printf("|---|---|---|---|---|---|\n");
    for (std::size_t k = 0; k < threadCounts.size(); ++k) {
        const double f3 = bytes3 / (dram[k] * 1e9), f1 = bytes1 / (dram[k] * 1e9);
        std::printf(
            "| %s | %.1f | %.3f ms | %.2fx | %.3f ms | %.2fx |\n",
            threadCounts[k] == 1 ? "1 (thread CPU time)" : std::to_string(threadCounts[k]).c_str(),
            dram[k], f3 * 1e3, perThreads[k].ours3 / f3, f1 * 1e3, perThreads[k].ours1 / f1);
    }
    std::printf(
        "\nBytes an iteration moves: x,y,z block %.1f MB, one coordinate %.1f MB (matrix %.1f MB: "
        "%zu non-zeros, %.1f a row, int32 column + int8 value each).\n",
        bytes3 / 1e6, bytes1 / 1e6, matBytes / 1e6, nnz, double(nnz) / n);
    if (flags.quick) return;

    // To tolerance from the current positions (internal straight, external bent).
    SolveOptions tolOpt = opt;
    cg.setTolerance(opt.tolerance);
    cg.setMaxIterations(opt.maxIterations);
    if (flags.tolCap > 0) {
        tolOpt.maxIterations = flags.tolCap;
        cg.setMaxIterations(flags.tolCap);
    }
    SolveResult tol;
    const double oursTol = median(1, [&] {
        oursSolved = base;
        auto t0 = Clock::now();
        tol = solver.relax(oursSolved, tolOpt);
        return since(t0);
    });
    HairMesh strandSolved = base;
    SolveResult strandTol;
    SolveOptions strandOpt = tolOpt;
    strandOpt.preconditioner = Preconditioner::Strand;
    const double strandSecs = median(1, [&] {
        strandSolved = base;
        auto t0 = Clock::now();
        strandTol = solver.relax(strandSolved, strandOpt);
        return since(t0);
    });
    // The layers preconditioner: the first solve includes factorising the layer Laplacians.
    HairMesh layersSolved = base;
    SolveOptions layersOpt = tolOpt;
    layersOpt.preconditioner = Preconditioner::Layers;
    SolveResult layersTol;
    auto t0l = Clock::now();
    layersTol = solver.relax(layersSolved, layersOpt);
    const double layersFirst = since(t0l);
    const double layersAgain = median(3, [&] {
        layersSolved = base;
        auto t0 = Clock::now();
        layersTol = solver.relax(layersSolved, layersOpt);
        return since(t0);
    });
    Eigen::MatrixXd eigX(n, 3);
    int eigIters[3] = {0, 0, 0};
    double eigErr = 0.0;
    const double eigTol = median(1, [&] {
        auto t0 = Clock::now();
        for (int k = 0; k < 3; ++k) {
            eigX.col(k) = cg.solveWithGuess(cols[k].b, cols[k].x0);
            eigIters[k] = int(cg.iterations());
            eigErr = std::max(eigErr, cg.error());
        }
        return since(t0);
    });
    Vec3 lo(1e300), hi(-1e300);
    for (const Vec3& p : base.positions()) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const double diag = glm::length(hi - lo);
    auto deviation = [&](const Eigen::MatrixXd& X) {
        double d = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            Vec3 e = sys.origin + Vec3(X(i, 0), X(i, 1), X(i, 2));
            d = std::max(d, glm::length(e - oursSolved.positions()[sys.freeVertices[i]]));
        }
        return d / diag;
    };
    const double devCg = deviation(eigX);
    double devStrand = 0.0;
    for (std::size_t v = 0; v < base.vertexCount(); ++v)
        devStrand = std::max(devStrand,
                             glm::length(strandSolved.positions()[v] - oursSolved.positions()[v]));
    devStrand /= diag;
    double devLayers = 0.0;
    for (std::size_t v = 0; v < base.vertexCount(); ++v)
        devLayers = std::max(devLayers,
                             glm::length(layersSolved.positions()[v] - oursSolved.positions()[v]));
    devLayers /= diag;
    double ldltFactor = -1, ldltSolve = -1, devLdlt = -1;
    if (flags.ldlt) {
        ColMat Ac(A);
        Eigen::SimplicialLDLT<ColMat> ldlt;
        auto t0 = Clock::now();
        ldlt.compute(Ac);
        ldltFactor = since(t0);
        Eigen::MatrixXd B(n, 3);
        for (int k = 0; k < 3; ++k) B.col(k) = cols[k].b;
        t0 = Clock::now();
        Eigen::MatrixXd X = ldlt.solve(B);
        ldltSolve = since(t0);
        devLdlt = deviation(X);
    }
    std::printf("\nTo tolerance %.0e from the current positions, %d threads%s:\n\n", opt.tolerance,
                hw, flags.tolCap > 0 ? " (iterations capped: see the residuals)" : "");
    std::printf("| solver | iterations | time | relative residual | max deviation from ours / bbox "
                "diagonal |\n");
    std::printf("|---|---|---|---|---|\n");
    std::printf("| ours, x,y,z block, Jacobi | %d | %.3f s | %.1e | |\n", tol.state.iterations,
                oursTol, tol.state.relativeError);
    std::printf("| ours, x,y,z block, strand preconditioner | %d | %.3f s | %.1e | %.1e |\n",
                strandTol.state.iterations, strandSecs, strandTol.state.relativeError, devStrand);
    std::printf("| ours, x,y,z block, layers preconditioner | %d | %.3f s (first solve, with the "
                "factorisation: %.3f s) | %.1e | %.1e |\n",
                layersTol.state.iterations, layersAgain, layersFirst, layersTol.state.relativeError,
                devLayers);
    std::printf("| Eigen CG, x then y then z | %d + %d + %d | %.3f s | %.1e | %.1e |\n",
                eigIters[0], eigIters[1], eigIters[2], eigTol, eigErr, devCg);
    if (flags.ldlt)
        std::printf(
            "| Eigen SimplicialLDLT | | %.3f s (factor %.3f s, 3 solves %.3f s) | | %.1e |\n",
            ldltFactor + ldltSolve, ldltFactor, ldltSolve, devLdlt);
    std::printf("\nTime to tolerance, Eigen CG / ours: %.2fx%s.\n", eigTol / oursTol,
                flags.ldlt
                    ? (", SimplicialLDLT / ours: " +
                       std::to_string(std::round((ldltFactor + ldltSolve) / oursTol * 100) / 100)
                           .substr(0, 5) +
                       "x")
                          .c_str()
                    : "");

    // From the converged layers result (the Jacobi one is capped on the 1M mesh).
    if (flags.warmEdit) warmEdits(base, layersSolved, solver, opt, flags, hw);
}

} // namespace

int main()
{
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // lines appear as they are measured
#ifdef _OPENMP
    const int ompThreads = omp_get_max_threads();
#else
    const int ompThreads = 1;
#endif
    double load[3] = {0, 0, 0};
    if (FILE* f = std::fopen("/proc/loadavg", "r")) {
        if (std::fscanf(f, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = -1;
        std::fclose(f);
    }
    std::printf(
        "Threads: ours %d (TBB), Eigen %d (OpenMP, Eigen::nbThreads() = %d). Load average at start "
        "%.1f %.1f %.1f. Per iteration = difference of two fixed-iteration runs, each the best of "
        "5 (wall clock; thread CPU time for 1 thread); runs to tolerance once; warm edits median "
        "of 3.\n",
        tbb::info::default_concurrency(), ompThreads, Eigen::nbThreads(), load[0], load[1],
        load[2]);
    Flags f100, f1m;
    f100.quick = f1m.quick = std::getenv("HAIRMESH_BENCH_QUICK") != nullptr;
    f1m.ldlt = std::getenv("HAIRMESH_BENCH_LDLT_1M") != nullptr;
    f1m.warmJacobi = false;  // thousands of iterations a solve: only the layers rows
    if (std::getenv("HAIRMESH_BENCH_LAYERS_ONLY")) f100.warmJacobi = false;
    f100.warmOnly = f1m.warmOnly = std::getenv("HAIRMESH_BENCH_WARM_ONLY") != nullptr;
    f1m.tolCap = 300;
    runCase("100k free vertices (101 x 101 grid, 11 layers)", 101, f100);
    if (!std::getenv("HAIRMESH_BENCH_SMALL"))
        runCase("1M free vertices (317 x 317 grid, 11 layers)", 317, f1m);
    return 0;
}

// Block preconditioned conjugate gradients: C independent CG recurrences (one per coordinate,
// each with its own alpha and beta, so each column follows exactly the iterates of a
// single-column CG) advanced in lockstep, so that one sweep over the matrix serves all of them.
//
// Per iteration three passes over the rows, in fixed chunks of kSolveChunk rows:
//   A: Q = A P and the partial sums of P.Q
//   B: R -= alpha Q and the partial sums of R.R and R.Z, with Z = D^-1 R never stored
//   C: X += alpha P and P = Z + beta P
// Partial sums are kept per chunk and added in chunk order, so every result is independent of
// the number of threads. A column leaves the recurrence once it converges. Convergence is then
// confirmed with the true residual B - A X (a restart if the recurrence drifted), unless a
// rounding-error bound on the gap between the recursive and the true residual already proves
// the true one below the tolerance (the drift bound in pcg() below): a solve of one or two
// iterations then costs no extra product.
#include "solve/system.hpp"
#include "util/simd.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include <immintrin.h>

namespace hairmesh {
namespace internal {

namespace {

// The kernels for each SIMD level (util/simd.hpp), chosen per solve.
namespace base {
#define HM_KERNEL_TARGET
#include "solve/kernels.inl"
#undef HM_KERNEL_TARGET
} // namespace base
namespace avx2 {
#define HM_KERNELS_AVX2 1
#define HM_KERNEL_TARGET HAIRMESH_TARGET_AVX2
#include "solve/kernels.inl"
#undef HM_KERNEL_TARGET
#undef HM_KERNELS_AVX2
} // namespace avx2

template <typename F>
void forChunks(std::size_t n, F&& f)
{
    const std::size_t nChunks = (n + kSolveChunk - 1) / kSolveChunk;
    if (nChunks <= 1) {
        if (n) f(std::size_t(0), std::size_t(0), n);
        return;
    }
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, nChunks, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t c = r.begin(); c != r.end(); ++c)
                f(c, c * kSolveChunk, std::min(n, (c + 1) * kSolveChunk));
        },
        tbb::static_partitioner());
}

// Sum per-chunk partials (K values per chunk) in chunk order.
template <int K>
void reduce(const std::vector<double>& partial, std::size_t nChunks, double* out)
{
    for (int j = 0; j < K; ++j) out[j] = 0.0;
    for (std::size_t c = 0; c < nChunks; ++c)
        for (int j = 0; j < K; ++j) out[j] += partial[c * K + j];
}

// Pass B: R -= alpha Q; acc = (R.R, R.D^-1 R) per column (MODE as residualRows: the strand
// and layers preconditioners recompute R.Z from their Z, so MODE 2 sums only R.R).
template <int C, int MODE>
void residualDots(const double* __restrict__ dinv, const double* __restrict__ Q, double* __restrict__ R,
                  const double* alpha, std::size_t i0, std::size_t i1, double* out)
{
    double acc[2 * C] = {};
    double al[C];
    for (int k = 0; k < C; ++k) al[k] = alpha[k];
    for (std::size_t i = i0; i < i1; ++i) {
        const double d = MODE == 0 ? dinv[i] : 1.0;
        for (int k = 0; k < C; ++k) {
            const double r = R[i * C + k] - al[k] * Q[i * C + k];
            R[i * C + k] = r;
            acc[k] += r * r;
            if (MODE != 2) acc[C + k] += d * r * r;
        }
    }
    for (int k = 0; k < 2 * C; ++k) out[k] = acc[k];
}

// Pass C: X += alpha P, P = zeta D^-1 R + beta P (MODE 0 or 1 as residualRows).
template <int C, int MODE>
void updateXP(const double* __restrict__ dinv, const double* __restrict__ R, double* __restrict__ P,
              double* __restrict__ X, const double* alpha, const double* zeta, const double* beta, std::size_t i0,
              std::size_t i1)
{
    double al[C], ze[C], be[C];
    for (int k = 0; k < C; ++k) al[k] = alpha[k], ze[k] = zeta[k], be[k] = beta[k];
    for (std::size_t i = i0; i < i1; ++i) {
        const double d = MODE == 0 ? dinv[i] : 1.0;
        for (int k = 0; k < C; ++k) {
            const double p = P[i * C + k];
            X[i * C + k] += al[k] * p;
            P[i * C + k] = ze[k] * d * R[i * C + k] + be[k] * p;
        }
    }
}

// Pass C after the last iteration: X += alpha P.
template <int C>
void updateX(const double* __restrict__ P, double* __restrict__ X, const double* alpha, std::size_t i0,
             std::size_t i1)
{
    for (std::size_t i = i0; i < i1; ++i)
        for (int k = 0; k < C; ++k) X[i * C + k] += alpha[k] * P[i * C + k];
}

// Pass C with a stored Z: X += alpha P, P = zeta Z + beta P.
template <int C>
void updateXPZ(const double* __restrict__ Z, double* __restrict__ P, double* __restrict__ X, const double* alpha,
               const double* zeta, const double* beta, std::size_t i0, std::size_t i1)
{
    for (std::size_t i = i0; i < i1; ++i)
        for (int k = 0; k < C; ++k) {
            const double p = P[i * C + k];
            X[i * C + k] += alpha[k] * p;
            P[i * C + k] = zeta[k] * Z[i * C + k] + beta[k] * p;
        }
}

// Z = D^-1 W^-1 D^-T R, the strand preconditioner: a sweep down the layers (each row gathers
// its free children: D^T z = r), the scaling, and a sweep up (each row adds its parent's value:
// D x = y). Rows of one layer are independent, so each sweep is parallel per layer; no sums
// cross rows in a thread-dependent order. With the layer preconditioner the scaling by W^-1 is
// a solve with the layer Laplacians L (layers.hpp): Z = D^-1 L^-1 D^-T R.
template <int C>
void strandApply(const SolveSystem& s, const LayerPreconditioner* lp, const double* R, double* Z, double* T,
                 LayerReal* scratch)
{
    const std::size_t layers = s.layerPtr.size() - 1;
    const int32_t* order = s.byLayer.data();
    // A row costs nanoseconds: below kParallelLayer rows a layer's sweep is cheaper on the
    // calling thread than as a parallel loop. Rows are independent either way.
    constexpr int64_t kParallelLayer = 8192;
    auto forLayer = [&](std::size_t l, auto&& f) {
        const int64_t b = s.layerPtr[l], e = s.layerPtr[l + 1];
        if (e - b < kParallelLayer) {
            for (int64_t j = b; j != e; ++j) f(std::size_t(order[j]));
            return;
        }
        tbb::parallel_for(tbb::blocked_range<int64_t>(b, e, 4096), [&](const tbb::blocked_range<int64_t>& r) {
            for (int64_t j = r.begin(); j != r.end(); ++j) f(std::size_t(order[j]));
        });
    };
    // Down: D^T t = r (each row gathers its free children). With the layer preconditioner the
    // sweeps write and read the layer solve's slots directly (no gather/scatter).
    const int64_t* slot = lp ? lp->slot[C].data() : nullptr;
    for (std::size_t l = layers; l-- > 0;)
        forLayer(l, [&](std::size_t i) {
            double z[C];
            for (int k = 0; k < C; ++k) z[k] = R[i * C + k];
            for (int64_t c = s.childPtr[i]; c < s.childPtr[i + 1]; ++c) {
                const double* zc = Z + std::size_t(s.childRows[c]) * C;
                for (int k = 0; k < C; ++k) z[k] += zc[k];
            }
            for (int k = 0; k < C; ++k) Z[i * C + k] = z[k];
            if (slot)
                for (int k = 0; k < C; ++k) scratch[slot[i] + k] = LayerReal(z[k]);
        });
    // Middle: L^-1 (layers) or W^-1 (strand), then up: D z = y (each row adds its parent's
    // finished value).
    if (lp)
        lp->solve(scratch, C);
    else
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, s.rows(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t i = r.begin(); i != r.end(); ++i)
                for (int k = 0; k < C; ++k) T[i * C + k] = s.invWeight[i] * Z[i * C + k];
        });
    for (std::size_t l = 0; l < layers; ++l)
        forLayer(l, [&](std::size_t i) {
            const int32_t p = s.freeParent[i];
            for (int k = 0; k < C; ++k) {
                const double y = slot ? double(scratch[slot[i] + k]) : T[i * C + k];
                Z[i * C + k] = y + (p >= 0 ? Z[std::size_t(p) * C + k] : 0.0);
            }
        });
}

template <int C, typename V>
SolveState pcg(const SolveSystem& sys, const V* vals, const double* B, double* X,
               const bool* solve, const PcgControl& ctl)
{
    const std::size_t n = sys.rows();
    const std::size_t nChunks = (n + kSolveChunk - 1) / kSolveChunk;
    const int64_t* rowPtr = sys.rowPtr.data();
    const int32_t* cols = sys.cols.data();
    const double* dinv = sys.invDiag.data();  // read only by Jacobi (MODE 0)
    // Kernel variants: 0 Jacobi, 1 no preconditioner (D = I), 2 strand or layers (P and R.Z
    // come from the preconditioner, so the passes skip them).
    const int mode = ctl.jacobi ? 0 : ctl.strand ? 2 : 1;
    auto byMode = [mode](auto&& f) {
        if (mode == 0) f(std::integral_constant<int, 0>{});
        else if (mode == 1) f(std::integral_constant<int, 1>{});
        else f(std::integral_constant<int, 2>{});
    };
    PcgWorkspace local;
    PcgWorkspace& ws = ctl.workspace ? *ctl.workspace : local;
    // The AVX2 products: for three columns where X has its padding double (P gets one below).
    const bool avx = (C == 1 || ctl.paddedX) && simdLevel() >= SimdLevel::Avx2;
    // resize() keeps old contents: every array is written before it is read.
    ws.R.resize(n * C);
    ws.P.resize(n * C + 1);  // + 1: the AVX2 product reads one double past the last row
    ws.Q.resize(n * C);
    std::vector<double>& Rv = ws.R;
    std::vector<double>& Pv = ws.P;
    std::vector<double>& Qv = ws.Q;
    double* R = Rv.data();
    double* P = Pv.data();
    double* Q = Qv.data();
    std::vector<double>& partial = ws.partial;
    partial.resize(nChunks * 4 * C);

    double bb[C], rr[C], rz[C], pq[C], alpha[C], beta[C], zeta[C];
    // Gap between the true residual b - A x and the recursive r (f = b - A x - r), bounded per
    // column from the standard rounding analysis of the CG updates (Greenbaum, "Estimating the
    // attainable accuracy of recursive residual methods", SIMAX 1997), with u the unit
    // roundoff, m the longest row and |A| its largest absolute row sum (a bound on the 2-norm
    // of |A|): the start residual adds u (m + 2) (||b|| + |A| ||x0||); an iteration adds
    // u ((m + 4) |A| |alpha| ||p|| + 2 ||r|| + 2 |A| ||x||), with ||x|| bounded by ||x0|| plus
    // the steps. Used with a factor 4 of margin.
    double drift[C], xBound[C];
    const double unit = 0x1p-53, rowLen = double(sys.maxRowLength), normA = sys.maxRowAbs;
    bool active[C], converged[C];
    SolveState state;
    const double tol2 = ctl.tolerance * ctl.tolerance;

    const bool strand = ctl.strand;
    // Z is read (times zero) by the last update even where it was not recomputed: resize
    // zero-fills new elements, and old ones are finite values of an earlier solve.
    ws.Z.resize(strand ? n * C : 0);
    ws.T.resize(strand && !ctl.layers ? n * C : 0);  // the layer solve keeps its values in scratch
    ws.scratch.resize(ctl.layers ? ctl.layers->scratchSize(C) : 0);
    std::vector<double>& Zv = ws.Z;
    std::vector<double>& Tv = ws.T;
    std::vector<LayerReal>& scratch = ws.scratch;
    double* Z = Zv.data();
    // out = R.Z per column, in fixed chunks.
    auto dotRZ = [&](const double* Zp, double* out) {
        forChunks(n, [&](std::size_t c, std::size_t i0, std::size_t i1) {
            double acc[C] = {};
            for (std::size_t i = i0; i < i1; ++i)
                for (int k = 0; k < C; ++k) acc[k] += R[i * C + k] * Zp[i * C + k];
            std::copy(acc, acc + C, &partial[c * C]);
        });
        reduce<C>(partial, nChunks, out);
    };

    // R = B - A X, P = Z; partial sums of B.B, R.R, R.Z. Also the final true residual.
    bool pcPending = false;
    auto restart = [&]() {
        forChunks(n, [&](std::size_t c, std::size_t i0, std::size_t i1) {
            double* out = &partial[c * 4 * C];
            byMode([&](auto M) {
                if (avx) avx2::residualRows<C, M.value>(rowPtr, cols, vals, dinv, B, X, R, P, i0, i1, out);
                else base::residualRows<C, M.value>(rowPtr, cols, vals, dinv, B, X, R, P, i0, i1, out);
            });
        });
        double sums[4 * C];
        reduce<4 * C>(partial, nChunks, sums);
        for (int k = 0; k < C; ++k) {
            bb[k] = sums[k];
            rr[k] = sums[C + k];
            rz[k] = sums[2 * C + k];
            xBound[k] = std::sqrt(sums[3 * C + k]);
            drift[k] = unit * (rowLen + 2.0) * (std::sqrt(bb[k]) + normA * xBound[k]);
        }
        // The strand preconditioner's P = M^-1 R is applied where the recurrence continues
        // (the loop below): a restart that only confirms convergence never needs it.
        pcPending = strand;
    };
    auto precondition = [&]() {
        strandApply<C>(sys, ctl.layers, R, P, Tv.data(), scratch.data());
        dotRZ(P, rz);
        pcPending = false;
    };

    auto finish = [&]() {
        state.success = true;
        state.relativeError = state.absoluteError = 0.0;
        for (int k = 0; k < C; ++k) {
            if (!solve[k]) continue;
            const double rel = bb[k] > 0.0 ? std::sqrt(rr[k] / bb[k]) : 0.0;
            state.relativeError = std::max(state.relativeError, rel);
            state.absoluteError = std::max(state.absoluteError, std::sqrt(rr[k]));
            if (!(rr[k] <= tol2 * bb[k])) state.success = false;
        }
        return state;
    };

    restart();
    // A zero right-hand side has the exact solution zero.
    bool zeroed = false;
    for (int k = 0; k < C; ++k)
        if (solve[k] && bb[k] == 0.0) {
            for (std::size_t i = 0; i < n; ++i) X[i * C + k] = 0.0;
            zeroed = true;
        }
    if (zeroed) restart();

    const double rr0Log = [&] {
        double worst = 1.0;
        for (int k = 0; k < C; ++k)
            if (solve[k] && bb[k] > 0.0) worst = std::max(worst, std::sqrt(rr[k] / (tol2 * bb[k])));
        return std::log(worst);
    }();
    double lastFraction = 0.0;

    for (;;) {
        bool any = false;
        for (int k = 0; k < C; ++k) {
            converged[k] = !solve[k] || rr[k] <= tol2 * bb[k];
            active[k] = !converged[k];
            any = any || active[k];
        }
        if (!any || state.iterations >= ctl.maxIterations) return finish();
        if (pcPending) precondition();

        // Inner CG until every active column converges by its recurrence.
        for (;;) {
            // A: Q = A P, P.Q
            forChunks(n, [&](std::size_t c, std::size_t i0, std::size_t i1) {
                if (avx) avx2::spmvDot<C>(rowPtr, cols, vals, P, Q, i0, i1, &partial[c * 2 * C]);
                else base::spmvDot<C>(rowPtr, cols, vals, P, Q, i0, i1, &partial[c * 2 * C]);
            });
            double pqpp[2 * C];
            reduce<2 * C>(partial, nChunks, pqpp);
            std::copy(pqpp, pqpp + C, pq);
            bool broke = false;
            for (int k = 0; k < C; ++k) {
                alpha[k] = 0.0;
                if (!active[k]) continue;
                if (!(pq[k] > 0.0) || !std::isfinite(pq[k])) {
                    active[k] = false;  // breakdown: leave it to the restart below
                    broke = true;
                    continue;
                }
                alpha[k] = rz[k] / pq[k];
                const double step = std::abs(alpha[k]) * std::sqrt(pqpp[C + k]);
                xBound[k] += step;
                drift[k] += unit * ((rowLen + 4.0) * normA * step + 2.0 * std::sqrt(rr[k]) + 2.0 * normA * xBound[k]);
            }
            // B: R -= alpha Q, R.R, R.Z
            forChunks(n, [&](std::size_t c, std::size_t i0, std::size_t i1) {
                byMode([&](auto M) { residualDots<C, M.value>(dinv, Q, R, alpha, i0, i1, &partial[c * 2 * C]); });
            });
            double sums[2 * C];
            reduce<2 * C>(partial, nChunks, sums);
            // Z = M^-1 R only when some column goes on (the last iteration of an easy solve
            // then costs no preconditioner application).
            bool goesOn = false;
            for (int k = 0; k < C; ++k) goesOn = goesOn || (active[k] && !(sums[k] <= tol2 * bb[k]));
            if (strand && goesOn) {
                strandApply<C>(sys, ctl.layers, R, Z, Tv.data(), scratch.data());
                dotRZ(Z, sums + C);
            }
            ++state.iterations;
            bool stillActive = false;
            for (int k = 0; k < C; ++k) {
                zeta[k] = 0.0;
                beta[k] = 1.0;
                if (!active[k]) continue;
                rr[k] = sums[k];
                if (rr[k] <= tol2 * bb[k]) {
                    active[k] = false;
                    continue;
                }
                zeta[k] = 1.0;
                beta[k] = sums[C + k] / rz[k];
                rz[k] = sums[C + k];
                stillActive = true;
            }
            // C: X += alpha P, P = Z + beta P (columns that just stopped keep P). After the
            // last iteration P is never read again (a restart rewrites it): X only.
            forChunks(n, [&](std::size_t, std::size_t i0, std::size_t i1) {
                if (!stillActive) updateX<C>(P, X, alpha, i0, i1);
                else if (strand) updateXPZ<C>(Z, P, X, alpha, zeta, beta, i0, i1);
                else if (mode == 0) updateXP<C, 0>(dinv, R, P, X, alpha, zeta, beta, i0, i1);
                else updateXP<C, 1>(dinv, R, P, X, alpha, zeta, beta, i0, i1);
            });

            if (ctl.progress && *ctl.progress) {
                double worst = 0.0;
                for (int k = 0; k < C; ++k)
                    if (active[k] && bb[k] > 0.0) worst = std::max(worst, std::sqrt(rr[k] / (tol2 * bb[k])));
                double f = double(state.iterations) / std::max(1, ctl.maxIterations);
                if (rr0Log > 0.0 && worst > 0.0) f = std::max(f, 1.0 - std::log(std::max(worst, 1.0)) / rr0Log);
                lastFraction = std::min(1.0, std::max(lastFraction, f));
                if (!(*ctl.progress)(lastFraction)) throw Error(ErrorCode::Cancelled, "relax cancelled");
            }
            if (!stillActive || broke || state.iterations >= ctl.maxIterations) break;
        }
        // Every column below the tolerance by a margin larger than the bound on the gap: the
        // true residual is too, no product needed to confirm it.
        bool proven = true;
        for (int k = 0; k < C; ++k)
            if (solve[k] && !(std::sqrt(rr[k]) + 4.0 * drift[k] <= ctl.tolerance * std::sqrt(bb[k]))) proven = false;
        if (proven) return finish();
        // Confirm with the true residual (and restart the recurrence from X where needed).
        restart();
        if (state.iterations >= ctl.maxIterations) return finish();
    }
}

} // namespace

SolveState blockPcg(const SolveSystem& s, const double* B, double* X, uint32_t axes, const PcgControl& ctl)
{
    // Solved coordinates go to a contiguous block of 1 or 3 columns; one coordinate gets a
    // one-column recurrence, so it reads a third of the vector bytes.
    const std::size_t n = s.rows();
    int count = 0, only = 0;
    for (int k = 0; k < 3; ++k)
        if (axes & (1u << k)) { ++count; only = k; }
    if (count == 0 || n == 0) return SolveState{true, 0, 0.0, 0.0};
    if (count == 1) {
        std::vector<double> b(n), x(n);
        for (std::size_t i = 0; i < n; ++i) { b[i] = B[i * 3 + only]; x[i] = X[i * 3 + only]; }
        const bool solve[1] = {true};
        SolveState st = s.small ? pcg<1>(s, s.vals8.data(), b.data(), x.data(), solve, ctl)
                                : pcg<1>(s, s.valsF.data(), b.data(), x.data(), solve, ctl);
        for (std::size_t i = 0; i < n; ++i) X[i * 3 + only] = x[i];
        return st;
    }
    const bool solve[3] = {(axes & 1u) != 0, (axes & 2u) != 0, (axes & 4u) != 0};
    return s.small ? pcg<3>(s, s.vals8.data(), B, X, solve, ctl) : pcg<3>(s, s.valsF.data(), B, X, solve, ctl);
}

void multiply(const SolveSystem& s, const double* X, double* Y)
{
    forChunks(s.rows(), [&](std::size_t, std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i) {
            if (s.small) base::rowTimes<3>(s.rowPtr.data(), s.cols.data(), s.vals8.data(), X, i, Y + 3 * i);
            else base::rowTimes<3>(s.rowPtr.data(), s.cols.data(), s.valsF.data(), X, i, Y + 3 * i);
        }
    });
}

} // namespace internal
} // namespace hairmesh

// SPDX-License-Identifier: Apache-2.0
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
// the true one below the tolerance (the drift bound in BlockPcg below): a solve of one or two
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
void residualDots(const double* __restrict__ dinv, const double* __restrict__ Q,
                  double* __restrict__ R, const double* alpha, std::size_t i0, std::size_t i1,
                  double* out)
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
              double* __restrict__ X, const double* alpha, const double* zeta, const double* beta,
              std::size_t i0, std::size_t i1)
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
void updateX(const double* __restrict__ P, double* __restrict__ X, const double* alpha,
             std::size_t i0, std::size_t i1)
{
    for (std::size_t i = i0; i < i1; ++i)
        for (int k = 0; k < C; ++k) X[i * C + k] += alpha[k] * P[i * C + k];
}

// Pass C with a stored Z: X += alpha P, P = zeta Z + beta P.
template <int C>
void updateXPZ(const double* __restrict__ Z, double* __restrict__ P, double* __restrict__ X,
               const double* alpha, const double* zeta, const double* beta, std::size_t i0,
               std::size_t i1)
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
void strandApply(const SolveSystem& s, const LayerPreconditioner* lp, const double* R, double* Z,
                 double* T, LayerReal* scratch)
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
        tbb::parallel_for(tbb::blocked_range<int64_t>(b, e, 4096),
                          [&](const tbb::blocked_range<int64_t>& r) {
                              for (int64_t j = r.begin(); j != r.end(); ++j)
                                  f(std::size_t(order[j]));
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
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, s.rows(), 4096),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t i = r.begin(); i != r.end(); ++i)
                                  for (int k = 0; k < C; ++k)
                                      T[i * C + k] = s.invWeight[i] * Z[i * C + k];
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

// One block PCG solve (the file comment): the C recurrences' state and one member per step.
// run() is the algorithm; the passes over the rows are the kernels above, in fixed chunks.
template <int C, typename V>
class BlockPcg {
public:
    BlockPcg(const SolveSystem& sys, const V* vals, const double* B, double* X, const bool* solve,
             const PcgControl& ctl)
        : mSys(sys), mVals(vals), mB(B), mX(X), mSolve(solve), mCtl(ctl), mN(sys.rows()),
          mChunks((mN + kSolveChunk - 1) / kSolveChunk), mRowPtr(sys.rowPtr.data()),
          mCols(sys.cols.data()), mDinv(sys.invDiag.data()), mMode(ctl.jacobi   ? 0
                                                                   : ctl.strand ? 2
                                                                                : 1),
          // The AVX2 products: for three columns where X has its padding double (P gets one below).
          mAvx((C == 1 || ctl.paddedX) && simdLevel() >= SimdLevel::Avx2), mStrand(ctl.strand),
          mTol2(ctl.tolerance * ctl.tolerance), mRowLen(double(sys.maxRowLength)),
          mNormA(sys.maxRowAbs)
    {
        PcgWorkspace& ws = ctl.workspace ? *ctl.workspace : mLocal;
        // resize() keeps old contents: every array is written before it is read.
        ws.R.resize(mN * C);
        ws.P.resize(mN * C + 1);  // + 1: the AVX2 product reads one double past the last row
        ws.Q.resize(mN * C);
        ws.partial.resize(mChunks * 4 * C);
        // Z is read (times zero) by the last update even where it was not recomputed: resize
        // zero-fills new elements, and old ones are finite values of an earlier solve.
        ws.Z.resize(mStrand ? mN * C : 0);
        ws.T.resize(mStrand && !ctl.layers ? mN * C
                                           : 0); // the layer solve keeps its values in scratch
        ws.scratch.resize(ctl.layers ? ctl.layers->scratchSize(C) : 0);
        mR = ws.R.data();
        mP = ws.P.data();
        mQ = ws.Q.data();
        mZ = ws.Z.data();
        mT = ws.T.data();
        mScratch = ws.scratch.data();
        mPartial = &ws.partial;
    }

    SolveState run()
    {
        restart();
        // A zero right-hand side has the exact solution zero.
        if (zeroTrivialColumns()) restart();
        mRr0Log = std::log(worstResidualRatio(mSolve, 1.0));
        for (;;) {
            if (!markActive() || mState.iterations >= mCtl.maxIterations) return finish();
            if (mPcPending) precondition();
            // Inner CG until every active column converges by its recurrence.
            while (iterate()) {
            }
            if (provenConverged()) return finish();
            // Confirm with the true residual (and restart the recurrence from X where needed).
            restart();
            if (mState.iterations >= mCtl.maxIterations) return finish();
        }
    }

private:
    // Kernel variants: 0 Jacobi, 1 no preconditioner (D = I), 2 strand or layers (P and R.Z
    // come from the preconditioner, so the passes skip them).
    template <typename F>
    void byMode(F&& f) const
    {
        if (mMode == 0) f(std::integral_constant<int, 0>{});
        else if (mMode == 1) f(std::integral_constant<int, 1>{});
        else f(std::integral_constant<int, 2>{});
    }

    // out = R.Z per column, in fixed chunks.
    void dotRZ(const double* Zp, double* out)
    {
        std::vector<double>& partial = *mPartial;
        const double* R = mR;
        forChunks(mN, [&](std::size_t c, std::size_t i0, std::size_t i1) {
            double acc[C] = {};
            for (std::size_t i = i0; i < i1; ++i)
                for (int k = 0; k < C; ++k) acc[k] += R[i * C + k] * Zp[i * C + k];
            std::copy(acc, acc + C, &partial[c * C]);
        });
        reduce<C>(partial, mChunks, out);
    }

    // R = B - A X, P = Z; the norms B.B, R.R, R.Z and the start of the drift bound. Also the
    // final true residual.
    void restart()
    {
        std::vector<double>& partial = *mPartial;
        forChunks(mN, [&](std::size_t c, std::size_t i0, std::size_t i1) {
            double* out = &partial[c * 4 * C];
            byMode([&](auto M) {
                if (mAvx)
                    avx2::residualRows<C, M.value>(mRowPtr, mCols, mVals, mDinv, mB, mX, mR, mP, i0,
                                                   i1, out);
                else
                    base::residualRows<C, M.value>(mRowPtr, mCols, mVals, mDinv, mB, mX, mR, mP, i0,
                                                   i1, out);
            });
        });
        double sums[4 * C];
        reduce<4 * C>(partial, mChunks, sums);
        for (int k = 0; k < C; ++k) {
            mBb[k] = sums[k];
            mRr[k] = sums[C + k];
            mRz[k] = sums[2 * C + k];
            mXBound[k] = std::sqrt(sums[3 * C + k]);
            mDrift[k] = kUnit * (mRowLen + 2.0) * (std::sqrt(mBb[k]) + mNormA * mXBound[k]);
        }
        // The strand preconditioner's P = M^-1 R is applied where the recurrence continues
        // (run()): a restart that only confirms convergence never needs it.
        mPcPending = mStrand;
    }

    // X = 0 in the solved columns whose right-hand side is zero; true when there was one.
    bool zeroTrivialColumns()
    {
        bool zeroed = false;
        for (int k = 0; k < C; ++k)
            if (mSolve[k] && mBb[k] == 0.0) {
                for (std::size_t i = 0; i < mN; ++i) mX[i * C + k] = 0.0;
                zeroed = true;
            }
        return zeroed;
    }

    void precondition()
    {
        strandApply<C>(mSys, mCtl.layers, mR, mP, mT, mScratch);
        dotRZ(mP, mRz);
        mPcPending = false;
    }

    // The largest ||r|| / (tol ||b||) over the columns in mask (at least floor).
    double worstResidualRatio(const bool* mask, double floor) const
    {
        double worst = floor;
        for (int k = 0; k < C; ++k)
            if (mask[k] && mBb[k] > 0.0)
                worst = std::max(worst, std::sqrt(mRr[k] / (mTol2 * mBb[k])));
        return worst;
    }

    // The columns the recurrence still has to move; false when there is none.
    bool markActive()
    {
        bool any = false;
        for (int k = 0; k < C; ++k) {
            mConverged[k] = !mSolve[k] || mRr[k] <= mTol2 * mBb[k];
            mActive[k] = !mConverged[k];
            any = any || mActive[k];
        }
        return any;
    }

    // One CG iteration of the active columns; false when the inner loop ends (every column
    // converged by its recurrence, a breakdown, or the iteration limit).
    bool iterate()
    {
        double pqpp[2 * C];
        productPass(pqpp);
        const bool broke = stepLengths(pqpp);
        double sums[2 * C];
        residualPass(sums);
        ++mState.iterations;
        const bool stillActive = nextDirections(sums);
        updatePass(stillActive);
        reportProgress();
        return stillActive && !broke && mState.iterations < mCtl.maxIterations;
    }

    // Pass A: Q = A P; pqpp = (P.Q, P.P) per column.
    void productPass(double* pqpp)
    {
        std::vector<double>& partial = *mPartial;
        forChunks(mN, [&](std::size_t c, std::size_t i0, std::size_t i1) {
            if (mAvx) avx2::spmvDot<C>(mRowPtr, mCols, mVals, mP, mQ, i0, i1, &partial[c * 2 * C]);
            else base::spmvDot<C>(mRowPtr, mCols, mVals, mP, mQ, i0, i1, &partial[c * 2 * C]);
        });
        reduce<2 * C>(partial, mChunks, pqpp);
    }

    // alpha = R.Z / P.Q per active column, and the drift bound's growth; true on a breakdown
    // (the column leaves the recurrence; the restart after the inner loop takes it up again).
    bool stepLengths(const double* pqpp)
    {
        bool broke = false;
        for (int k = 0; k < C; ++k) {
            const double pq = pqpp[k];
            mAlpha[k] = 0.0;
            if (!mActive[k]) continue;
            if (!(pq > 0.0) || !std::isfinite(pq)) {
                mActive[k] = false;
                broke = true;
                continue;
            }
            mAlpha[k] = mRz[k] / pq;
            const double step = std::abs(mAlpha[k]) * std::sqrt(pqpp[C + k]);
            mXBound[k] += step;
            mDrift[k] += kUnit * ((mRowLen + 4.0) * mNormA * step + 2.0 * std::sqrt(mRr[k]) +
                                  2.0 * mNormA * mXBound[k]);
        }
        return broke;
    }

    // Pass B: R -= alpha Q; sums = (R.R, R.Z) per column, with Z = M^-1 R computed only when
    // some column goes on (the last iteration of an easy solve then costs no preconditioner).
    void residualPass(double* sums)
    {
        std::vector<double>& partial = *mPartial;
        forChunks(mN, [&](std::size_t c, std::size_t i0, std::size_t i1) {
            byMode([&](auto M) {
                residualDots<C, M.value>(mDinv, mQ, mR, mAlpha, i0, i1, &partial[c * 2 * C]);
            });
        });
        reduce<2 * C>(partial, mChunks, sums);
        bool goesOn = false;
        for (int k = 0; k < C; ++k) goesOn = goesOn || (mActive[k] && !(sums[k] <= mTol2 * mBb[k]));
        if (mStrand && goesOn) {
            strandApply<C>(mSys, mCtl.layers, mR, mZ, mT, mScratch);
            dotRZ(mZ, sums + C);
        }
    }

    // The new R.R and R.Z; beta and zeta for the columns that go on (the others keep P: beta 1,
    // zeta 0). False when none goes on.
    bool nextDirections(const double* sums)
    {
        bool stillActive = false;
        for (int k = 0; k < C; ++k) {
            mZeta[k] = 0.0;
            mBeta[k] = 1.0;
            if (!mActive[k]) continue;
            mRr[k] = sums[k];
            if (mRr[k] <= mTol2 * mBb[k]) {
                mActive[k] = false;
                continue;
            }
            mZeta[k] = 1.0;
            mBeta[k] = sums[C + k] / mRz[k];
            mRz[k] = sums[C + k];
            stillActive = true;
        }
        return stillActive;
    }

    // Pass C: X += alpha P, P = Z + beta P. After the last iteration P is never read again (a
    // restart rewrites it): X only.
    void updatePass(bool stillActive)
    {
        forChunks(mN, [&](std::size_t, std::size_t i0, std::size_t i1) {
            if (!stillActive) updateX<C>(mP, mX, mAlpha, i0, i1);
            else if (mStrand) updateXPZ<C>(mZ, mP, mX, mAlpha, mZeta, mBeta, i0, i1);
            else if (mMode == 0) updateXP<C, 0>(mDinv, mR, mP, mX, mAlpha, mZeta, mBeta, i0, i1);
            else updateXP<C, 1>(mDinv, mR, mP, mX, mAlpha, mZeta, mBeta, i0, i1);
        });
    }

    // The progress callback: the larger of the iteration fraction and the log-residual
    // fraction, never decreasing. Throws Error(Cancelled) when it returns false.
    void reportProgress()
    {
        if (!mCtl.progress || !*mCtl.progress) return;
        const double worst = worstResidualRatio(mActive, 0.0);
        double f = double(mState.iterations) / std::max(1, mCtl.maxIterations);
        if (mRr0Log > 0.0 && worst > 0.0)
            f = std::max(f, 1.0 - std::log(std::max(worst, 1.0)) / mRr0Log);
        mLastFraction = std::min(1.0, std::max(mLastFraction, f));
        if (!(*mCtl.progress)(mLastFraction)) throw Error(ErrorCode::Cancelled, "relax cancelled");
    }

    // Every column below the tolerance by a margin larger than the bound on the gap: the true
    // residual is too, no product needed to confirm it.
    bool provenConverged() const
    {
        for (int k = 0; k < C; ++k)
            if (mSolve[k] &&
                !(std::sqrt(mRr[k]) + 4.0 * mDrift[k] <= mCtl.tolerance * std::sqrt(mBb[k])))
                return false;
        return true;
    }

    SolveState finish()
    {
        mState.success = true;
        mState.relativeError = mState.absoluteError = 0.0;
        for (int k = 0; k < C; ++k) {
            if (!mSolve[k]) continue;
            const double rel = mBb[k] > 0.0 ? std::sqrt(mRr[k] / mBb[k]) : 0.0;
            mState.relativeError = std::max(mState.relativeError, rel);
            mState.absoluteError = std::max(mState.absoluteError, std::sqrt(mRr[k]));
            if (!(mRr[k] <= mTol2 * mBb[k])) mState.success = false;
        }
        return mState;
    }

    static constexpr double kUnit = 0x1p-53;  // the unit roundoff

    const SolveSystem& mSys;
    const V* mVals;
    const double* mB;
    double* mX;
    const bool* mSolve;
    const PcgControl& mCtl;
    const std::size_t mN, mChunks;
    const int64_t* mRowPtr;
    const int32_t* mCols;
    const double* mDinv;  // read only by Jacobi (mode 0)
    const int mMode;
    const bool mAvx, mStrand;
    const double mTol2;
    // Gap between the true residual b - A x and the recursive r (f = b - A x - r), bounded per
    // column from the standard rounding analysis of the CG updates (Greenbaum, "Estimating the
    // attainable accuracy of recursive residual methods", SIMAX 1997), with u the unit
    // roundoff, m the longest row and |A| its largest absolute row sum (a bound on the 2-norm
    // of |A|): the start residual adds u (m + 2) (||b|| + |A| ||x0||); an iteration adds
    // u ((m + 4) |A| |alpha| ||p|| + 2 ||r|| + 2 |A| ||x||), with ||x|| bounded by ||x0|| plus
    // the steps. Used with a factor 4 of margin.
    const double mRowLen, mNormA;
    double mDrift[C], mXBound[C];

    PcgWorkspace mLocal;  // when the caller gives no workspace
    double *mR, *mP, *mQ, *mZ, *mT;
    LayerReal* mScratch;
    std::vector<double>* mPartial;

    double mBb[C], mRr[C], mRz[C], mAlpha[C], mBeta[C], mZeta[C];
    bool mActive[C], mConverged[C];
    bool mPcPending = false;
    double mRr0Log = 0.0, mLastFraction = 0.0;
    SolveState mState;
};

template <int C, typename V>
SolveState pcg(const SolveSystem& sys, const V* vals, const double* B, double* X, const bool* solve,
               const PcgControl& ctl)
{
    return BlockPcg<C, V>(sys, vals, B, X, solve, ctl).run();
}

} // namespace

SolveState blockPcg(const SolveSystem& s, const double* B, double* X, uint32_t axes,
                    const PcgControl& ctl)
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
    return s.small ? pcg<3>(s, s.vals8.data(), B, X, solve, ctl)
                   : pcg<3>(s, s.valsF.data(), B, X, solve, ctl);
}

void multiply(const SolveSystem& s, const double* X, double* Y)
{
    forChunks(s.rows(), [&](std::size_t, std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i) {
            if (s.small)
                base::rowTimes<3>(s.rowPtr.data(), s.cols.data(), s.vals8.data(), X, i, Y + 3 * i);
            else base::rowTimes<3>(s.rowPtr.data(), s.cols.data(), s.valsF.data(), X, i, Y + 3 * i);
        }
    });
}

} // namespace internal
} // namespace hairmesh

// The matrix kernels of the block PCG, included twice by pcg.cpp: once for the SSE2 baseline
// (namespace base) and once under #pragma GCC target("avx2") (namespace avx2), where __AVX2__
// selects 256-bit loads for the three-column product. Both add the same products in the same
// order without fused multiply-adds, so they give the same bits; the AVX2 form reads one double
// past a row's z, so its vectors carry one double of padding. No #include here.

// s = row i of A times P (C interleaved columns). Two partial sums (even and odd non-zeros)
// per column break the add latency chain; the one- and three-column kernels add in exactly the
// same order, so a coordinate solved alone gives the same bits as in the block. Sums stay in
// registers: writing them through s inside the loop would force a store per non-zero.
template <int C, typename V>
inline void rowTimes(const int64_t* rowPtr, const int32_t* cols, const V* vals, const double* P,
                     std::size_t i, double* s)
{
    int64_t k = rowPtr[i];
    const int64_t e = rowPtr[i + 1];
    if (C == 1) {
        double a0 = 0.0, a1 = 0.0;
        for (; k + 1 < e; k += 2) {
            a0 += double(vals[k]) * P[cols[k]];
            a1 += double(vals[k + 1]) * P[cols[k + 1]];
        }
        if (k < e) a0 += double(vals[k]) * P[cols[k]];
        s[0] = a0 + a1;
    } else {
#ifdef __AVX2__
        // x, y, z (and the next row's x, ignored) in one register; two sums as below.
        __m256d a0 = _mm256_setzero_pd(), a1 = _mm256_setzero_pd();
        for (; k + 1 < e; k += 2) {
            a0 = _mm256_add_pd(a0, _mm256_mul_pd(_mm256_set1_pd(double(vals[k])),
                                                 _mm256_loadu_pd(P + std::size_t(cols[k]) * 3)));
            a1 = _mm256_add_pd(a1, _mm256_mul_pd(_mm256_set1_pd(double(vals[k + 1])),
                                                 _mm256_loadu_pd(P + std::size_t(cols[k + 1]) * 3)));
        }
        if (k < e)
            a0 = _mm256_add_pd(a0, _mm256_mul_pd(_mm256_set1_pd(double(vals[k])),
                                                 _mm256_loadu_pd(P + std::size_t(cols[k]) * 3)));
        const __m256d t = _mm256_add_pd(a0, a1);
        _mm_storeu_pd(s, _mm256_castpd256_pd128(t));
        s[2] = _mm_cvtsd_f64(_mm256_extractf128_pd(t, 1));
        return;
#endif
        // x and y in one SSE2 register, z beside it.
        __m128d xy0 = _mm_setzero_pd(), xy1 = _mm_setzero_pd();
        double z0 = 0.0, z1 = 0.0;
        for (; k + 1 < e; k += 2) {
            const double v0 = double(vals[k]), v1 = double(vals[k + 1]);
            const double* p0 = P + std::size_t(cols[k]) * 3;
            const double* p1 = P + std::size_t(cols[k + 1]) * 3;
            xy0 = _mm_add_pd(xy0, _mm_mul_pd(_mm_set1_pd(v0), _mm_loadu_pd(p0)));
            z0 += v0 * p0[2];
            xy1 = _mm_add_pd(xy1, _mm_mul_pd(_mm_set1_pd(v1), _mm_loadu_pd(p1)));
            z1 += v1 * p1[2];
        }
        if (k < e) {
            const double v0 = double(vals[k]);
            const double* p0 = P + std::size_t(cols[k]) * 3;
            xy0 = _mm_add_pd(xy0, _mm_mul_pd(_mm_set1_pd(v0), _mm_loadu_pd(p0)));
            z0 += v0 * p0[2];
        }
        _mm_storeu_pd(s, _mm_add_pd(xy0, xy1));
        s[2] = z0 + z1;
    }
}

// Pass A over rows [i0, i1): Q = A P and acc = P.Q per column. A plain function with restrict
// pointers keeps the inner loop free of spills.
template <int C, typename V>
void spmvDot(const int64_t* __restrict__ rowPtr, const int32_t* __restrict__ cols, const V* __restrict__ vals,
             const double* __restrict__ P, double* __restrict__ Q, std::size_t i0, std::size_t i1, double* acc)
{
    double dot[C] = {};
    for (std::size_t i = i0; i < i1; ++i) {
        double q[C];
        rowTimes<C>(rowPtr, cols, vals, P, i, q);
        for (int k = 0; k < C; ++k) {
            Q[i * C + k] = q[k];
            dot[k] += P[i * C + k] * q[k];
        }
    }
    for (int k = 0; k < C; ++k) acc[k] = dot[k];
}

// The restart pass over rows [i0, i1): R = B - A X, P = D^-1 R; acc = (B.B, R.R, R.D^-1 R).
template <int C, typename V>
void residualRows(const int64_t* __restrict__ rowPtr, const int32_t* __restrict__ cols, const V* __restrict__ vals,
                  const double* __restrict__ dinv, const double* __restrict__ B, const double* __restrict__ X,
                  double* __restrict__ R, double* __restrict__ P, std::size_t i0, std::size_t i1, double* out)
{
    double acc[3 * C] = {};
    for (std::size_t i = i0; i < i1; ++i) {
        double ax[C];
        rowTimes<C>(rowPtr, cols, vals, X, i, ax);
        const double d = dinv[i];
        for (int k = 0; k < C; ++k) {
            const double b = B[i * C + k], r = b - ax[k];
            R[i * C + k] = r;
            P[i * C + k] = d * r;
            acc[k] += b * b;
            acc[C + k] += r * r;
            acc[2 * C + k] += d * r * r;
        }
    }
    for (int k = 0; k < 3 * C; ++k) out[k] = acc[k];
}

// SPDX-License-Identifier: Apache-2.0
// The matrix kernels of the block PCG, included twice by pcg.cpp: once for the SSE2 baseline
// (namespace base) and once for AVX2 (namespace avx2), where HM_KERNELS_AVX2 selects 256-bit
// loads for the three-column product and four-lane sums for the one-column product, and
// HM_KERNEL_TARGET marks every function HAIRMESH_TARGET_AVX2 (util/simd.hpp: the intrinsics
// need the mark on the function that uses them). Both add the same products in the same order
// without fused multiply-adds, so they give the same bits; the AVX2 form reads one double past
// a row's z, so its vectors carry one double of padding. No #include here.

#ifdef HM_KERNELS_AVX2
// Four matrix values as doubles.
HM_KERNEL_TARGET inline __m256d values4(const int8_t* v)
{
    int32_t w;
    __builtin_memcpy(&w, v, 4);
    return _mm256_cvtepi32_pd(_mm_cvtepi8_epi32(_mm_cvtsi32_si128(w)));
}
HM_KERNEL_TARGET inline __m256d values4(const float* v) { return _mm256_cvtps_pd(_mm_loadu_ps(v)); }
// acc += v p[0..3] (the tail of a three-column row; p[3] is ignored).
HM_KERNEL_TARGET inline __m256d addScaled(__m256d acc, double v, const double* p)
{
    return _mm256_add_pd(acc, _mm256_mul_pd(_mm256_set1_pd(v), _mm256_loadu_pd(p)));
}
#endif

// s = row i of A times P (C interleaved columns). Four partial sums per column (non-zero j of
// the row goes to sum j mod 4) break the add latency chain and let AVX2 take four non-zeros at
// once; they are added as (s0 + s1) + (s2 + s3). The one- and three-column kernels, base and
// AVX2, all add in exactly this order, so a coordinate solved alone gives the same bits as in
// the block, on either path. Sums stay in registers.
template <int C, typename V>
HM_KERNEL_TARGET inline void rowTimes(const int64_t* rowPtr, const int32_t* cols, const V* vals,
                                      const double* P, std::size_t i, double* s)
{
    int64_t k = rowPtr[i];
    const int64_t e = rowPtr[i + 1];
    if (C == 1) {
#ifdef HM_KERNELS_AVX2
        // Lane j sums non-zeros j mod 4; the last partial group is a masked group, whose
        // masked lanes add +0 (a sum that starts at +0 is never -0, so +0 changes nothing).
        __m256d acc = _mm256_setzero_pd();
        // Four scalar loads, not a gather: vgatherdpd is microcoded on AMD Zen 1/2 (the one-column
        // product took 1.7x as long with it there) and no faster on Intel for four lanes.
        for (; k + 3 < e; k += 4) {
            const __m256d p =
                _mm256_setr_pd(P[cols[k]], P[cols[k + 1]], P[cols[k + 2]], P[cols[k + 3]]);
            acc = _mm256_add_pd(acc, _mm256_mul_pd(values4(vals + k), p));
        }
        if (k < e) {
            const __m128i lanes =
                _mm_cmpgt_epi32(_mm_set1_epi32(int(e - k)), _mm_setr_epi32(0, 1, 2, 3));
            const __m256d m = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(lanes));
            // Lanes past the row load the row's last neighbour again (in bounds, finite) and
            // are masked off; a store-and-reload of the tail would stall every row.
            const int64_t l = e - 1;
            const __m256d p =
                _mm256_setr_pd(P[cols[k]], P[cols[std::min(k + 1, l)]], P[cols[std::min(k + 2, l)]],
                               P[cols[std::min(k + 3, l)]]);
            acc = _mm256_add_pd(acc, _mm256_and_pd(_mm256_mul_pd(values4(vals + k), p), m));
        }
        const __m128d lo = _mm256_castpd256_pd128(acc), hi = _mm256_extractf128_pd(acc, 1);
        s[0] = _mm_cvtsd_f64(_mm_add_sd(_mm_add_sd(lo, _mm_unpackhi_pd(lo, lo)),
                                        _mm_add_sd(hi, _mm_unpackhi_pd(hi, hi))));
#else
        double a[4] = {0.0, 0.0, 0.0, 0.0};
        for (; k + 3 < e; k += 4)
            for (int j = 0; j < 4; ++j) a[j] += double(vals[k + j]) * P[cols[k + j]];
        // The tail (0 to 3 non-zeros) unrolled: a variable index would keep a[] in memory.
        if (k < e) a[0] += double(vals[k]) * P[cols[k]];
        if (k + 1 < e) a[1] += double(vals[k + 1]) * P[cols[k + 1]];
        if (k + 2 < e) a[2] += double(vals[k + 2]) * P[cols[k + 2]];
        s[0] = (a[0] + a[1]) + (a[2] + a[3]);
#endif
    } else {
#ifdef HM_KERNELS_AVX2
        // x, y, z (and the next row's x, ignored) in one register.
        __m256d a[4] = {_mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd(),
                        _mm256_setzero_pd()};
        for (; k + 3 < e; k += 4) {
            // Four values converted at once, each spread over a register by a lane permute.
            const __m256d v = values4(vals + k);
            const __m256d w[4] = {_mm256_permute4x64_pd(v, 0x00), _mm256_permute4x64_pd(v, 0x55),
                                  _mm256_permute4x64_pd(v, 0xAA), _mm256_permute4x64_pd(v, 0xFF)};
            for (int j = 0; j < 4; ++j)
                a[j] = _mm256_add_pd(
                    a[j], _mm256_mul_pd(w[j], _mm256_loadu_pd(P + std::size_t(cols[k + j]) * 3)));
        }
        // The tail unrolled (a variable index would spill the sums to the stack).
        if (k < e) a[0] = addScaled(a[0], double(vals[k]), P + std::size_t(cols[k]) * 3);
        if (k + 1 < e)
            a[1] = addScaled(a[1], double(vals[k + 1]), P + std::size_t(cols[k + 1]) * 3);
        if (k + 2 < e)
            a[2] = addScaled(a[2], double(vals[k + 2]), P + std::size_t(cols[k + 2]) * 3);
        const __m256d t = _mm256_add_pd(_mm256_add_pd(a[0], a[1]), _mm256_add_pd(a[2], a[3]));
        _mm_storeu_pd(s, _mm256_castpd256_pd128(t));
        s[2] = _mm_cvtsd_f64(_mm256_extractf128_pd(t, 1));
#else
        // x and y in one SSE2 register, z beside it.
        __m128d xy[4] = {_mm_setzero_pd(), _mm_setzero_pd(), _mm_setzero_pd(), _mm_setzero_pd()};
        double z[4] = {0.0, 0.0, 0.0, 0.0};
        auto add = [&](int j, int64_t q) {
            const double v = double(vals[q]);
            const double* p = P + std::size_t(cols[q]) * 3;
            xy[j] = _mm_add_pd(xy[j], _mm_mul_pd(_mm_set1_pd(v), _mm_loadu_pd(p)));
            z[j] += v * p[2];
        };
        for (; k + 3 < e; k += 4)
            for (int j = 0; j < 4; ++j) add(j, k + j);
        if (k < e) add(0, k);
        if (k + 1 < e) add(1, k + 1);
        if (k + 2 < e) add(2, k + 2);
        _mm_storeu_pd(s, _mm_add_pd(_mm_add_pd(xy[0], xy[1]), _mm_add_pd(xy[2], xy[3])));
        s[2] = (z[0] + z[1]) + (z[2] + z[3]);
#endif
    }
}

// Pass A over rows [i0, i1): Q = A P and acc = (P.Q, P.P) per column (P.P for the rounding
// bound of the recursive residual). A plain function with restrict pointers keeps the inner
// loop free of spills.
template <int C, typename V>
HM_KERNEL_TARGET void spmvDot(const int64_t* __restrict__ rowPtr, const int32_t* __restrict__ cols,
                              const V* __restrict__ vals, const double* __restrict__ P,
                              double* __restrict__ Q, std::size_t i0, std::size_t i1, double* acc)
{
    double dot[2 * C] = {};
    for (std::size_t i = i0; i < i1; ++i) {
        double q[C];
        rowTimes<C>(rowPtr, cols, vals, P, i, q);
        for (int k = 0; k < C; ++k) {
            const double p = P[i * C + k];
            Q[i * C + k] = q[k];
            dot[k] += p * q[k];
            dot[C + k] += p * p;
        }
    }
    for (int k = 0; k < 2 * C; ++k) acc[k] = dot[k];
}

// The restart pass over rows [i0, i1): R = B - A X, P = D^-1 R; acc = (B.B, R.R, R.D^-1 R, X.X).
// MODE 0: D^-1 = dinv; 1: D = I (no array read); 2: P is not needed (the strand and layers
// preconditioners compute it next) and is neither written nor summed.
template <int C, int MODE, typename V>
HM_KERNEL_TARGET void
residualRows(const int64_t* __restrict__ rowPtr, const int32_t* __restrict__ cols,
             const V* __restrict__ vals, const double* __restrict__ dinv,
             const double* __restrict__ B, const double* __restrict__ X, double* __restrict__ R,
             double* __restrict__ P, std::size_t i0, std::size_t i1, double* out)
{
    double acc[4 * C] = {};
    for (std::size_t i = i0; i < i1; ++i) {
        double ax[C];
        rowTimes<C>(rowPtr, cols, vals, X, i, ax);
        const double d = MODE == 0 ? dinv[i] : 1.0;
        for (int k = 0; k < C; ++k) {
            const double b = B[i * C + k], r = b - ax[k];
            R[i * C + k] = r;
            if (MODE != 2) P[i * C + k] = d * r;
            acc[k] += b * b;
            acc[C + k] += r * r;
            if (MODE != 2) acc[2 * C + k] += d * r * r;
            acc[3 * C + k] += X[i * C + k] * X[i * C + k];
        }
    }
    for (int k = 0; k < 4 * C; ++k) out[k] = acc[k];
}

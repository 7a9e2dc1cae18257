// SPDX-License-Identifier: Apache-2.0
// Which SIMD code a module runs, and the one way every module builds and picks it.
//
// A kernel is written once and compiled once per level as separate functions: the wider ones
// are marked HAIRMESH_TARGET_AVX2 or HAIRMESH_TARGET_AVX512 (a per-function target attribute,
// honoured by GCC and clang alike; a `#pragma GCC target` region is not, clang ignores it).
// Functions that use the level's intrinsics must carry the mark themselves (clang checks an
// intrinsic against the function it is written in, before inlining, and a lambda does not
// inherit its enclosing function's mark); code written with vector types only may instead be
// an always_inline template instantiated inside a marked wrapper. simdLevel() then picks the
// variant at run time (simdSelect for a table of function pointers).
//
// Every wider path gives the same bits as the SSE2 baseline (the modules compile their kernels
// without FMA contraction); HAIRMESH_SIMD=sse2 or avx2 caps the choice so that tests and
// benchmarks can compare the paths. Read on every call (cheap), so a test may change it
// between calls.
#pragma once

#include <cstdlib>
#include <cstring>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
// Wider variants exist (1) or only the baseline is built (0).
#define HAIRMESH_SIMD_DISPATCH 1
#define HAIRMESH_TARGET_AVX2 __attribute__((target("avx2")))
#define HAIRMESH_TARGET_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl")))
#else
#define HAIRMESH_SIMD_DISPATCH 0
#define HAIRMESH_TARGET_AVX2
#define HAIRMESH_TARGET_AVX512
#endif

namespace hairmesh {
namespace internal {

// Instruction-set levels, ordered: a level includes those below it.
enum class SimdLevel : int {
    Sse2 = 0,    // the x86-64 baseline, always there
    Avx2 = 1,
    Avx512 = 2,  // AVX-512 F, DQ and VL
};

// The widest level this CPU has, capped by HAIRMESH_SIMD ("sse2" or "avx2").
inline SimdLevel simdLevel()
{
#if HAIRMESH_SIMD_DISPATCH
    const char* e = std::getenv("HAIRMESH_SIMD");
    if (e && std::strcmp(e, "sse2") == 0) return SimdLevel::Sse2;
    if (!__builtin_cpu_supports("avx2")) return SimdLevel::Sse2;
    if (e && std::strcmp(e, "avx2") == 0) return SimdLevel::Avx2;
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512vl"))
        return SimdLevel::Avx512;
    return SimdLevel::Avx2;
#else
    return SimdLevel::Sse2;
#endif
}

// The variant for simdLevel(): one per level, the widest not above it.
template <typename T>
T simdSelect(T sse2, T avx2)
{
    return simdLevel() >= SimdLevel::Avx2 ? avx2 : sse2;
}
template <typename T>
T simdSelect(T sse2, T avx2, T avx512)
{
    const SimdLevel l = simdLevel();
    return l >= SimdLevel::Avx512 ? avx512 : l >= SimdLevel::Avx2 ? avx2 : sse2;
}

} // namespace internal
} // namespace hairmesh

// Which SIMD code a module may pick at run time. Every module's wider paths give the same bits
// as its SSE2 baseline; HAIRMESH_SIMD=sse2 or avx2 caps the choice so tests and benchmarks can
// compare the paths. Read on every call (cheap), so a test may change it between calls.
#pragma once

#include <cstdlib>
#include <cstring>

namespace hairmesh {
namespace internal {

// true when the CPU has AVX2 and HAIRMESH_SIMD does not cap the code at sse2.
inline bool simdAllowsAvx2()
{
    const char* e = std::getenv("HAIRMESH_SIMD");
    return !(e && std::strcmp(e, "sse2") == 0) && __builtin_cpu_supports("avx2");
}

// true when the CPU has AVX-512 F, DQ and VL and HAIRMESH_SIMD does not cap the code below it.
inline bool simdAllowsAvx512()
{
    const char* e = std::getenv("HAIRMESH_SIMD");
    return !(e && (std::strcmp(e, "sse2") == 0 || std::strcmp(e, "avx2") == 0)) &&
           __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512vl");
}

} // namespace internal
} // namespace hairmesh

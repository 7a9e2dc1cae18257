// SPDX-License-Identifier: Apache-2.0
// Shared vocabulary of the C++ API: vectors, spans, errors and progress callbacks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include <glm/vec3.hpp>

#if defined(_WIN32)
#  define HAIRMESH_API __declspec(dllexport)
#else
#  define HAIRMESH_API __attribute__((visibility("default")))
#endif

namespace hairmesh {

// Positions are double precision in mesh units; the library never assumes a unit
// (the bundled examples are in centimetres). Strand output is float32.
using Vec3 = glm::dvec3;

// A non-owning view of contiguous elements (std::span is C++20).
template <typename T>
class Span {
public:
    constexpr Span() noexcept = default;
    constexpr Span(T* data, std::size_t size) noexcept : mData(data), mSize(size) {}
    template <typename C>
    Span(C& c) noexcept : mData(c.data()), mSize(c.size()) {}
    constexpr T* data() const noexcept { return mData; }
    constexpr std::size_t size() const noexcept { return mSize; }
    constexpr bool empty() const noexcept { return mSize == 0; }
    constexpr T& operator[](std::size_t i) const noexcept { return mData[i]; }
    constexpr T* begin() const noexcept { return mData; }
    constexpr T* end() const noexcept { return mData + mSize; }

private:
    T* mData = nullptr;
    std::size_t mSize = 0;
};

// Error categories; the numbers are shared with the C API and never change.
enum class ErrorCode : int {
    None = 0,
    Unknown = 1,
    InvalidArgument = 2,   // a bad value from the caller: NaN, out-of-range index, ...
    InvalidOperation = 3,  // the operation's preconditions do not hold on this mesh
    Io = 4,                // the file system refused (open, write, rename)
    Parse = 5,             // a file's content is malformed or truncated
    OutOfMemory = 6,
    Cancelled = 7,         // a progress callback returned false
    InvalidMesh = 8,       // the mesh violates the hair-mesh constraints (validate())
};

// Every error the library throws in C++ is an Error; the C API turns it into a code.
class HAIRMESH_API Error : public std::runtime_error {
public:
    Error(ErrorCode code, const std::string& message) : std::runtime_error(message), mCode(code) {}
    ErrorCode code() const noexcept { return mCode; }

private:
    ErrorCode mCode;
};

// Long operations report a fraction in [0, 1]; returning false cancels the operation, which
// then throws Error(Cancelled) and leaves every input untouched.
using ProgressFn = std::function<bool(double fraction)>;

// The bounds every reader of untrusted input checks before it allocates (.hmesh, OBJ, .hair,
// style JSON, operations files; docs/reliability.md). A count in a header is checked against
// its bound and against the file's size before any array is sized; a file larger than its
// byte bound is refused before it is read. Exceeding a bound is Error(Parse) naming the bound
// (Error(Io) for the file size). The defaults admit everything the library writes at
// production sizes; a fuzzer or a service lowers them.
struct ReadLimits {
    uint64_t maxFileBytes = uint64_t(1) << 40;  // a .hmesh, .hair or OBJ file (1 TiB)
    uint64_t maxTextBytes = uint64_t(16) << 20; // a style or operations file (16 MiB)
    uint64_t maxVertices = INT32_MAX;           // vertices of a mesh (.hmesh, OBJ)
    uint64_t maxFaces = INT32_MAX;              // bundles of a .hmesh, faces of an OBJ
    uint64_t maxCorners = INT32_MAX;            // corner references of a mesh
    uint64_t maxStrands = UINT32_MAX;           // strands of a .hair file
    uint64_t maxPoints = UINT32_MAX;            // points of a .hair file
    uint32_t maxDepth = 64;                     // nesting of a style's JSON
    uint64_t maxValues = uint64_t(1) << 20;     // JSON values of a style, lines of an ops file
};

} // namespace hairmesh

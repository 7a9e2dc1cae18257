// SPDX-License-Identifier: Apache-2.0
// Cem Yuksel's .hair format (../shared/notes/formats.md): 128-byte header, then arrays.
#include "io/atomic_file.hpp"
#include "util/error.hpp"

#include <hairmesh/io.hpp>
#include <hairmesh/version.h>

#include <cmath>
#include <cstdio>
#include <cstring>

namespace hairmesh {

namespace {
enum : uint32_t { kSegments = 1, kPoints = 2, kThickness = 4, kTransparency = 8, kColors = 16 };
}

void writeHair(const Strands& s, const std::string& path)
{
    if (!s.valid())
        throw Error(ErrorCode::InvalidOperation,
                    path + ": the strands are invalid (an in-place re-synthesis was cancelled or "
                           "failed part way): resynthesize them first");
    const std::size_t N = s.strandCount(), P = s.pointCount();
    if (N > UINT32_MAX || P > UINT32_MAX)
        throw Error(ErrorCode::InvalidArgument,
                    path + ": too many strands or points for .hair (uint32 counts)");
    if (s.widths.size() != P || s.offsets.size() != N + 1 || (N && std::size_t(s.offsets[N]) != P))
        throw Error(ErrorCode::InvalidArgument, path + ": the strand arrays are inconsistent");
    std::vector<uint16_t> seg(N);
    bool uniform = true;
    for (std::size_t i = 0; i < N; ++i) {
        int64_t c = s.offsets[i + 1] - s.offsets[i];
        if (c < 1 || c > 65536)
            internal::throwError(ErrorCode::InvalidArgument, path, ": strand ", i, " has ", c,
                                 " points (.hair allows 1 to 65536)");
        seg[i] = uint16_t(c - 1);
        uniform = uniform && seg[i] == seg[0];
    }
    unsigned char h[128] = {};
    std::memcpy(h, "HAIR", 4);
    uint32_t n32 = uint32_t(N), p32 = uint32_t(P);
    uint32_t flags = kPoints | kThickness | (uniform && N ? 0u : kSegments);
    uint32_t dseg = N ? seg[0] : 0;
    float dthick = s.widths.empty() ? 1.0f : s.widths[0], dtrans = 0.0f, dcol[3] = {1, 1, 1};
    std::memcpy(h + 4, &n32, 4);
    std::memcpy(h + 8, &p32, 4);
    std::memcpy(h + 12, &flags, 4);
    std::memcpy(h + 16, &dseg, 4);
    std::memcpy(h + 20, &dthick, 4);
    std::memcpy(h + 24, &dtrans, 4);
    std::memcpy(h + 28, dcol, 12);
    std::snprintf(reinterpret_cast<char*>(h + 40), 88, "libhairmesh %s", HM_VERSION_STRING);
    internal::AtomicFile f(path);
    f.write(h, 128);
    if (flags & kSegments) f.write(seg.data(), seg.size() * 2);
    f.write(s.points.data(), s.points.size() * 4);
    f.write(s.widths.data(), s.widths.size() * 4);
    f.commit();
}

Strands readHair(const std::string& path, const ReadLimits& limits)
{
    auto bytes = internal::readFile(path, limits.maxFileBytes);
    const unsigned char* d = bytes.data();
    const std::size_t size = bytes.size();
    auto fail = [&](const auto&... what) {
        internal::throwError(ErrorCode::Parse, path, ": ", what...);
    };
    if (size < 128) fail("truncated header (", size, " of 128 bytes)");
    if (std::memcmp(d, "HAIR", 4) != 0) fail("not a .hair file (bad signature at byte 0)");
    uint32_t N, P, flags, dseg;
    float dthick;
    std::memcpy(&N, d + 4, 4);
    std::memcpy(&P, d + 8, 4);
    std::memcpy(&flags, d + 12, 4);
    std::memcpy(&dseg, d + 16, 4);
    std::memcpy(&dthick, d + 20, 4);
    if (N > limits.maxStrands) fail(N, " strands exceed the limit of ", limits.maxStrands);
    if (P > limits.maxPoints) fail(P, " points exceed the limit of ", limits.maxPoints);
    if (flags & ~31u) fail("unknown array flags ", flags);
    if (!(flags & kPoints)) fail("the file has no points array");
    // Expected length from the counts, before allocating anything.
    uint64_t need = 128;
    if (flags & kSegments) need += uint64_t(N) * 2;
    need += uint64_t(P) * 12;
    if (flags & kThickness) need += uint64_t(P) * 4;
    if (flags & kTransparency) need += uint64_t(P) * 4;
    if (flags & kColors) need += uint64_t(P) * 12;
    if (size < need)
        fail("truncated: ", size, " bytes, the header's counts need ", need);
    if (size > need) fail(size - need, " unexpected bytes after the arrays");

    // The strand count against the point count before the offsets are allocated: a strand has
    // at least one point, and without a segments array every strand has dseg + 1.
    if (N > P) fail(N, " strands need at least ", N, " points but the file has ", P);
    if (!(flags & kSegments)) {
        if (dseg > 65535) fail("default segment count ", dseg, " exceeds 65535");
        if (uint64_t(N) * (uint64_t(dseg) + 1) != P)
            fail("point count ", P, " does not match ", N, " strands of ", dseg, " segments (",
                 uint64_t(N) * (uint64_t(dseg) + 1), " points)");
    }
    const unsigned char* p = d + 128;
    Strands s;
    s.offsets.assign(std::size_t(N) + 1, 0);
    if (flags & kSegments) {
        for (uint32_t i = 0; i < N; ++i) {
            uint16_t g;
            std::memcpy(&g, p + 2 * i, 2);
            s.offsets[i + 1] = s.offsets[i] + g + 1;
        }
        p += uint64_t(N) * 2;
    } else {
        if (dseg > 65535) fail("default segment count ", dseg, " exceeds 65535");
        for (uint32_t i = 0; i < N; ++i) s.offsets[i + 1] = s.offsets[i] + dseg + 1;
    }
    if (uint64_t(s.offsets[N]) != P)
        fail("point count ", P, " does not match the segments (", s.offsets[N], " points)");
    s.points.resize(std::size_t(P) * 3);
    if (P) std::memcpy(s.points.data(), p, std::size_t(P) * 12);
    p += uint64_t(P) * 12;
    for (std::size_t i = 0; i < s.points.size(); ++i)
        if (!std::isfinite(s.points[i]))
            fail("point ", i / 3, " has a non-finite coordinate");
    s.widths.assign(P, dthick);
    if (flags & kThickness) {
        if (P) std::memcpy(s.widths.data(), p, std::size_t(P) * 4);
        p += uint64_t(P) * 4;
    }
    s.bundleIds.assign(N, -1);
    s.groupIds.assign(N, 0);
    s.weightOffsets.clear();
    return s;
}

} // namespace hairmesh

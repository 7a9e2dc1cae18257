// SPDX-License-Identifier: Apache-2.0
// The Embree side of RayScene, shared by the scene, the cage and the renderer (render/ only).
#pragma once

#include <hairmesh/render.hpp>

#include <embree3/rtcore.h>

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <memory>
#include <vector>

namespace hairmesh {
namespace internal {

// The one Embree device of the process (created on first use; Embree errors are thrown as
// Error(Unknown) by the calls that check rtcGetDeviceError).
RTCDevice embreeDevice();
// Throws Error naming `what` when the device reports an error since the last check.
void checkEmbree(const char* what);

// Embree asks for flush-to-zero and denormals-are-zero in every thread that traces (else a
// "severe performance impact"): set for the guard's lifetime, the caller's mode restored after.
class FtzDazGuard {
public:
    FtzDazGuard() : mCsr(_mm_getcsr()) { _mm_setcsr(mCsr | 0x8040); }
    ~FtzDazGuard() { _mm_setcsr(mCsr); }
    FtzDazGuard(const FtzDazGuard&) = delete;
    FtzDazGuard& operator=(const FtzDazGuard&) = delete;

private:
    unsigned mCsr;
};

// An intersection context that carries the transmittance accumulated by the occlusion filter.
// Embree reports a round curve where the ray enters and where it leaves it, and both
// neighbouring segments near a joint: each strand attenuates once per ray (the strands it
// already counted are kept here; past kSeen of them the transmittance is ~0 anyway).
struct TransmittanceContext {
    static constexpr int kSeen = 48;
    RTCIntersectContext base;   // first member: Embree passes &base to the filter
    const RayScene::Impl* scene;
    glm::vec3 perCrossing;     // transmittance of one fiber crossing
    glm::vec3 transmittance;   // accumulated
    int seenCount;
    uint32_t seen[kSeen];
};

// The occlusion filter that accumulates hair transmittance in a TransmittanceContext.
void transmittanceFilter(const RTCFilterFunctionNArguments* args);

} // namespace internal

struct RayScene::Impl {
    RaySceneOptions options;
    RTCScene scene = nullptr;        // hair, bodies, cage
    RTCScene bodyScene = nullptr;    // bodies only, for point queries
    bool committed = false;
    bool dirty = true;

    // What each Embree geometry id of `scene` is, and its object index (body index).
    std::vector<HitKind> geomKind;
    std::vector<int64_t> geomObject;

    // Hair: one Catmull-Rom curve per strand over (points + 2 phantom ends).
    unsigned hairGeom = RTC_INVALID_GEOMETRY_ID;
    RTCGeometry hairHandle = nullptr;   // owned by `scene` while attached
    std::vector<int64_t> strandOffsets;     // copy of the strands' offsets (the layout)
    std::vector<uint32_t> segmentStrand;    // strand of each curve segment
    std::vector<uint32_t> strandFirstSegment;
    std::size_t segments = 0;

    std::vector<std::unique_ptr<BodyMesh>> bodies;
    std::vector<unsigned> bodyGeomInBodyScene;

    // Cage: triangles (face id and class per triangle), edges, vertices.
    unsigned cageFaceGeom = RTC_INVALID_GEOMETRY_ID;
    std::vector<int64_t> cageTriangleFace;
    std::vector<int8_t> cageTriangleClass;
    std::vector<int8_t> cageVertexClass;

    std::array<glm::vec3, 2> bounds{glm::vec3(1e30f), glm::vec3(-1e30f)};

    ~Impl();
    void requireCommitted() const;
    RayHit toHit(const RTCRayHit& rh) const;
    unsigned attach(RTCGeometry g, HitKind kind, int64_t object);
    void grow(const glm::vec3& p, float r);
};

} // namespace hairmesh

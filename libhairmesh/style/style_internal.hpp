// SPDX-License-Identifier: Apache-2.0
// Internals shared by styling, wisps and cylinders: the mesh frame along a strand, fractal
// noise, and the checks every entry point makes on strands and meshes.
#pragma once

#include <hairmesh/style.hpp>

#include "core/mesh_data.hpp"

#include <cmath>
#include <vector>

namespace hairmesh {
namespace internal {

constexpr double kTwoPi = 6.283185307179586476925286766559;

// Per face id: the unit direction from the face centroid to the middle of its first edge (the
// in-face reference of the frame), the centroid, the unit Newell normal and the area.
struct FaceFrames {
    std::vector<Vec3> ref;
    std::vector<Vec3> centroid;
    std::vector<Vec3> normal;
    std::vector<double> area;
};
FaceFrames buildFaceFrames(const MeshData& m);

// The layer parameter (0 at the root face, tip at the tip face) of point q of count points of
// a strand in a bundle with tip layer n, for the synthesis layout.
inline double layerParam(const SynthesisOptions& o, int32_t n, int64_t q, int64_t count)
{
    if (o.pointsPerStrand > 0) return count > 1 ? double(q) * n / double(count - 1) : 0.0;
    return double(q) / double(std::max(1, o.samplesPerSegment));
}
// Points per strand of a bundle with tip n under the layout.
inline int64_t layoutCount(const SynthesisOptions& o, int32_t n)
{
    return o.pointsPerStrand > 0 ? o.pointsPerStrand
                                 : int64_t(n) * std::max(1, o.samplesPerSegment) + 1;
}

// The frame along one strand. T from central differences of the points, N the interpolated
// face reference made orthogonal to T, B = T x N; s the arc length, t = s / length.
struct StrandFrame {
    std::vector<Vec3> T, N, B;
    std::vector<double> s, t;
    double length = 0.0;
};
void strandFrame(StrandFrame& f, const FaceFrames& ff, const MeshData& m, int32_t bundle,
                 const SynthesisOptions& o, const Vec3* points, std::size_t count);
// Strand i's float points as Vec3 into P (resized to its point count); returns the count.
inline std::size_t strandPoints(std::vector<Vec3>& P, const Strands& s, std::size_t i)
{
    const std::size_t n = std::size_t(s.offsets[i + 1] - s.offsets[i]);
    const float* src = s.points.data() + 3 * s.offsets[i];
    P.resize(n);
    for (std::size_t j = 0; j < n; ++j) P[j] = Vec3(src[3 * j], src[3 * j + 1], src[3 * j + 2]);
    return n;
}
// The two halves of strandFrame: s, t and length; then T, N, B (s and t not needed).
void strandArcLength(StrandFrame& f, const Vec3* points, std::size_t count);
void strandFrameVectors(StrandFrame& f, const FaceFrames& ff, const MeshData& m, int32_t bundle,
                        const SynthesisOptions& o, const Vec3* points, std::size_t count);

// R of strandFrameVectors (the face references interpolated at the layer parameter) at the
// points of each bundle's synthesis layout, shared by the bundle's strands: bundle b's values
// are [offset[b], offset[b + 1]) of x, y, z.
struct BundleRefs {
    std::vector<int64_t> offset;
    std::vector<double> x, y, z;
};
BundleRefs buildBundleRefs(const FaceFrames& ff, const MeshData& m, const SynthesisOptions& o);

// Variance of one octave of the value noise below at a uniformly random position: lattice
// values uniform in [-1, 1] (variance 1/3), quintic fade f: (2/3) * integral of f^2 = 181/693.
constexpr double kValueNoiseVariance = 181.0 / 693.0;

// Fractal (fBm) value noise along a strand: a[j] += scale * sum_o gain^o n_o(x_j * lac^o),
// with the sum normalised to unit RMS; b (when not null) gets an independent second axis from
// the other half of the same lattice hashes. Each octave has its own stream and offset.
// x must be non-negative and ascending.
void addFractalNoise(double* a, double* b, const double* x, std::size_t count, uint64_t seed,
                     uint64_t stream, int32_t octaves, double lacunarity, double gain,
                     double scale);

// out[j] = scale * ramp(t[j]) for ascending t.
void evaluateRamp(const Ramp& ramp, const double* t, std::size_t count, double scale, double* out);

// Checks that strands carry an embedding of this mesh; throws Error(InvalidArgument) naming
// what. With layout, also that every strand has its synthesis layout's point count.
void checkEmbedding(const Strands& s, const MeshData& m, uint64_t topologyHash, bool layout,
                    const char* what);

// Curves through the centroids of each bundle's faces (the bundle centre curves), one per
// bundle in bundle order, in the synthesis layout.
Strands bundleCentres(const MeshData& m, const SynthesisOptions& o);

}  // namespace internal
}  // namespace hairmesh

// SPDX-License-Identifier: Apache-2.0
// Strands traced through a hair mesh (paper 3.1): roots sampled on the root faces, mean value
// coordinates in the root face, the weighted face point on every layer of the bundle, joined
// by a C1 Catmull-Rom spline.
//
// Storage is CSR in structure-of-arrays form (Blender's curves): the points of strand i are
// [offsets[i], offsets[i+1]); attributes are parallel arrays.
#pragma once

#include <hairmesh/buffer.hpp>
#include <hairmesh/common.hpp>
#include <hairmesh/geometry.hpp>

#include <vector>

namespace hairmesh {

class HairMesh;
namespace internal {
struct StrandsState;
}

// How layer points become strand points; kept with the strands for re-synthesis.
struct SynthesisOptions {
    SplineType spline = SplineType::Centripetal;
    // Points per strand: samplesPerSegment per layer span plus the tip (n * s + 1 points), so
    // every layer point is a strand point. pointsPerStrand > 0 instead spreads exactly that many
    // points evenly in the spline's segment parameter (layer points are hit when
    // (pointsPerStrand - 1) is a multiple of the bundle's span count).
    int32_t samplesPerSegment = 4;
    int32_t pointsPerStrand = 0;
    // Widths are diameters in mesh units, tapering linearly from root to tip.
    float rootWidth = 0.008f;
    float tipWidth = 0.002f;
};

struct GrowOptions {
    // Either a total count, or a density in strands per unit of root area (count wins when > 0).
    int64_t count = 0;
    double density = 0.0;
    uint64_t seed = 0;
    // Poisson-disk spacing of the roots (greedy dart throwing over seeded candidates, in a
    // fixed order, so it is deterministic). radius 0 picks one from the count and area.
    bool poisson = false;
    double poissonRadius = 0.0;
    SynthesisOptions synthesis;
    ProgressFn progress;
};

// The arrays are Buffers (buffer.hpp): refilled in place, they keep their memory, so pointers
// and numpy views on them stay valid while the sizes do not grow; they may wrap caller-owned
// memory. The embedding weights stay double: float weights would move strand points
// (docs/strands.md says why).
struct HAIRMESH_API Strands {
    Strands();

    Buffer<int64_t> offsets{0};   // strandCount + 1
    Buffer<float> points;         // 3 per point: x, y, z
    Buffer<float> widths;         // 1 per point (diameter)
    Buffer<int32_t> bundleIds;    // 1 per strand: the root face / bundle it grows from
    Buffer<int32_t> groupIds;     // 1 per strand (0 unless hair groups are used)

    // Embedding: what re-synthesis needs. Weights of strand i are
    // [weightOffsets[i], weightOffsets[i+1]) (arity of its bundle).
    Buffer<int64_t> weightOffsets{0};
    Buffer<double> weights;
    Buffer<double> rootPoints;    // 3 per strand, on the root face

    // Level of detail: empty, or a permutation of [0, strandCount) listing the strands from the
    // most to the least important (draw the first k for a k-strand preview; lodLevel() makes
    // level k from the first lodStrandCount(k) of them, so levels nest). The arrays above stay
    // in bundle order. grow() fixes it: strand indices in bit-reversed order, which spreads
    // every prefix over the root area (docs/strands.md). Operations that keep the strands keep
    // it; the other constructions (readHair, growGroups, populateWisps, ...) leave it empty.
    Buffer<int32_t> lodOrder;

    SynthesisOptions synthesis;
    uint64_t topologyHash = 0;          // of the mesh the embedding belongs to

    std::size_t strandCount() const { return offsets.empty() ? 0 : offsets.size() - 1; }
    std::size_t pointCount() const { return points.size() / 3; }
    bool hasEmbedding() const
    {
        return weightOffsets.size() == offsets.size() && !bundleIds.empty();
    }

    // Changes to the strands, for caches (simulation, rendering, volumes): every library
    // operation that changes them gives them a new revision; values are unique in the process
    // (shared with HairMesh's revisions) and a copy keeps its original's until it changes.
    uint64_t revision() const { return mRevision; }
    // Call after writing through the arrays (the way Blender's CurvesGeometry tags changes).
    void tagChanged();

    // False after an in-place operation (Commit::InPlace) was cancelled or failed once it had
    // started writing: the arrays then hold a mix of old and new values. Every library
    // function that reads the strands (styling, layerPoints, writeHair, the C API's buffers,
    // the Python views) refuses them with Error(InvalidOperation) until a resynthesize() (or
    // growInto()) succeeds; copies keep the flag.
    bool valid() const { return !mInvalid; }

private:
    friend struct internal::StrandsState;
    uint64_t mRevision;
    bool mInvalid = false;
};

// How an operation that refills strands treats a cancel or a failure part way.
enum class Commit : int {
    // A cancelled or failed call leaves the strands exactly as they were (with a progress
    // callback the values go to new arrays first, taken at the end: one allocation per call).
    Transactional = 0,
    // Written straight into the strands' own memory, even with a progress callback: no
    // allocation, no zero fill, no page fault once the arrays are large enough (the per-frame
    // mode of animation). A cancel or a failure after the first write leaves the strands
    // invalid (Strands::valid()) until the next successful re-synthesis; checks that refuse
    // the input before anything is written still leave them unchanged and valid.
    InPlace = 1,
};

struct ResynthesisOptions {
    Commit commit = Commit::Transactional;
    ProgressFn progress;
};

// Sample roots and trace strands. Deterministic for a seed whatever the thread count.
// Bundles with tip layer 0 grow no strands. Throws Error on bad options or an invalid mesh.
HAIRMESH_API Strands grow(const HairMesh& mesh, const GrowOptions& options);
// grow() into existing strands: their arrays keep their memory when it is large enough (and
// arrays that wrap caller-owned memory are filled in place, InvalidArgument before anything is
// written when the new strands do not fit), so growing again with another count or seed, frame
// after frame, allocates nothing. The same values as grow(). It always writes in place: a
// cancel or a failure once writing has started leaves `into` invalid (Commit::InPlace).
HAIRMESH_API void growInto(Strands& into, const HairMesh& mesh, const GrowOptions& options);

// Re-trace the strands from their embedding after vertex positions changed (same topology):
// no root is resampled. Throws Error(InvalidArgument) when the topology differs. Without a
// progress callback the arrays are refilled in their own memory (pointers stay valid when the
// layout is unchanged); with one, new arrays are filled so a cancel changes nothing. Arrays
// that wrap caller-owned memory are always filled in place (InvalidArgument when too small).
HAIRMESH_API void resynthesize(Strands& strands, const HairMesh& mesh,
                               const ProgressFn& progress = {});
// The same with a commit mode: Commit::InPlace writes into the strands' memory even with a
// progress callback (see Commit). Strands marked invalid by an earlier in-place call are
// accepted and become valid again on success.
HAIRMESH_API void resynthesize(Strands& strands, const HairMesh& mesh,
                               const ResynthesisOptions& options);

// Levels of detail. Level k keeps lodStrandCount(N, k) = ceil(N strandFraction^k) strands (at
// least 1): the first of lodOrder, so level k + 1's strands are a subset of level k's. Their
// widths are scaled by N / (kept strands), which keeps the summed projected area and so the
// covered fraction of the image (docs/strands.md gives the rule and its measured error), and
// each span gets max(1, round(s0 pointFraction^k)) samples (s0: samplesPerSegment, or in
// pointsPerStrand mode (pointsPerStrand - 1) / the mesh's largest tip), so every layer point
// stays a strand point.
struct LodOptions {
    double strandFraction = 0.5;
    double pointFraction = 0.5;
};
HAIRMESH_API std::size_t lodStrandCount(std::size_t strandCount, int level,
                                        const LodOptions& options = {});
// Level `level` as strands of its own (level 0: a copy): the kept strands in storage (bundle)
// order with their embedding, their ranks in lodOrder, and the level's synthesis options, so
// resynthesize() re-traces a level frame after frame like any strands. Throws
// Error(InvalidArgument) for strands without an embedding on this mesh or without a LOD order.
HAIRMESH_API Strands lodLevel(const Strands& strands, const HairMesh& mesh, int level,
                              const LodOptions& options = {});

// The points of one strand on the layers of its bundle (sum of w_i V_i^k), tip + 1 of them.
HAIRMESH_API std::vector<Vec3> layerPoints(const Strands& strands, std::size_t strand,
                                           const HairMesh& mesh);

} // namespace hairmesh

// SPDX-License-Identifier: Apache-2.0
// The hair mesh of Yuksel et al. 2009, section 3.1: polygon layers stacked on a scalp.
//
// Vertices carry a position, a layer and a parent on the previous layer (-1 on the root layer),
// so the vertex map between consecutive layers is one-to-many by construction. Each root face
// starts a bundle; bundle b has one face per layer 0..tip(b), all with arity(b) corners, and
// corner i of its face on layer k+1 is a child of corner i on layer k.
//
// Faces are numbered bundle-major: face id = faceOffset(b) + layer. Ids change with topology;
// operations that change topology bump topologyRevision().
#pragma once

#include <hairmesh/common.hpp>

#include <memory>
#include <string>
#include <vector>

namespace hairmesh {

namespace internal {
struct MeshData;
struct MeshAccess;  // the library's modules reach the private core through it (not installed)
} // namespace internal

// The length unit of a mesh's positions: metadata the library keeps, stores (.hmesh 1.1) and
// reports, never a conversion it applies by itself. None: unknown or unitless.
enum class Units : int { None = 0, Millimetres = 1, Centimetres = 2, Metres = 3, Inches = 4 };

// "none", "mm", "cm", "m", "in".
HAIRMESH_API const char* unitsName(Units units);
// The inverse of unitsName (also "millimetres", "centimetres", "metres", "inches" and the
// "-ers" spellings); throws Error(InvalidArgument) naming the choices.
HAIRMESH_API Units parseUnits(const std::string& name);
// Metres per mesh unit: 0.001, 0.01, 1, 0.0254; 0 for None.
HAIRMESH_API double metresPerUnit(Units units);

// The largest coordinate magnitude validate() accepts (and grow() grows from). Strands are
// float32 (largest finite value 3.4e38) and their synthesis squares differences of points:
// (2 x 1e15)^2 x 3 = 1.2e31 stays far inside float range, so no strand grown from a valid mesh
// becomes inf (1e300 passed before and gave inf strands that readHair refused).
constexpr double kMaxCoordinate = 1e15;

struct FaceRef {
    int32_t bundle = -1;
    int32_t layer = -1;
};

// Plain description of a whole hair mesh (counts and arrays), as read from a file or a host.
struct MeshDescriptor {
    std::vector<Vec3> positions;        // one per vertex
    std::vector<int32_t> parents;       // one per vertex; -1 for root-layer vertices
    std::vector<int32_t> bundleArity;   // corners per face, one per bundle (>= 3)
    std::vector<int32_t> bundleTip;     // tip layer n_j, one per bundle (>= 0)
    std::vector<int32_t> corners;       // bundle by bundle, layer by layer, arity(b) per face
    // Optional metadata. Groups: names, and per bundle an index into them or -1 (empty: none).
    Units units = Units::None;
    std::vector<std::string> groupNames;
    std::vector<int32_t> bundleGroups;
};

enum class VertexClass : uint8_t { Root = 0, External = 1, Internal = 2 };

// How Face Extrude places the new tip vertices.
struct ExtrudeOptions {
    enum class Mode : int { Normal = 0, Translate = 1, Explicit = 2 };
    Mode mode = Mode::Normal;
    double distance = 1.0;            // Normal: offset along the (area-weighted) vertex normal
    Vec3 translation{0.0};            // Translate: offset of every new vertex
    std::vector<Vec3> positions;      // Explicit: one per new vertex, in newVertices order
    // A tip vertex that already has exactly one child (a neighbour was extruded before) reuses
    // it, so extruding faces one at a time gives the same topology as extruding them together.
    bool connectToExisting = true;
};

struct ExtrudeResult {
    std::vector<int32_t> newFaces;     // face id of each new tip face, in selection order
    std::vector<int32_t> newVertices;  // the vertices created, ascending
};

class HAIRMESH_API HairMesh {
public:
    HairMesh();
    ~HairMesh();
    HairMesh(const HairMesh& other);             // deep copy: a snapshot for undo
    HairMesh& operator=(const HairMesh& other);
    HairMesh(HairMesh&&) noexcept;
    HairMesh& operator=(HairMesh&&) noexcept;

    // A mesh from a descriptor; throws Error(InvalidMesh) listing every violation.
    static HairMesh fromDescriptor(const MeshDescriptor& desc);
    // A mesh with only a root layer from polygons (faceSizes[i] corners each, faceIndices
    // concatenated). Vertices not used by a face are dropped.
    static HairMesh fromPolygons(Span<const Vec3> positions, Span<const int32_t> faceSizes,
                                 Span<const int32_t> faceIndices);
    MeshDescriptor descriptor() const;

    std::size_t vertexCount() const;
    std::size_t bundleCount() const;
    std::size_t faceCount() const;
    std::size_t cornerCount() const;
    int32_t layerCount() const;  // 1 + the highest tip layer; 0 for an empty mesh

    Span<const Vec3> positions() const;
    // Writable positions: geometry edits that keep topology (strands can be re-synthesised).
    // Taking the writable span counts as a change: it bumps positionsRevision().
    Span<Vec3> positions();
    // Changes whenever positions may have changed (writable access, a solve, any topology
    // edit), so caches (volumes, render scenes, simulation state) know when to rebuild. Values
    // are unique in the process; a copy keeps its original's revision until it changes.
    uint64_t positionsRevision() const;
    // Say that positions changed through memory the library cannot watch (a numpy view, a
    // pointer kept from positions()): bumps positionsRevision().
    void tagPositionsChanged();
    // Exchange the position storage with the caller's vector, which must hold vertexCount()
    // positions (else Error(InvalidArgument), nothing changed); no copy. Lets a host move the
    // memory its views use out of the way of an operation and back (the Python bindings do).
    void swapPositions(std::vector<Vec3>& positions);
    Span<const int32_t> vertexLayers() const;
    Span<const int32_t> vertexParents() const;
    // The ancestor on the root layer of a vertex.
    int32_t rootVertex(int32_t v) const;

    // Per bundle, read-only, in bundle order: corners per face, tip layer, first face id
    // (bundleCount() + 1 entries; face id = faceOffsets()[b] + layer) and first corner
    // (bundleCount() + 1 entries, into corners()).
    Span<const int32_t> bundleArities() const;
    Span<const int32_t> bundleTips() const;
    Span<const int32_t> faceOffsets() const;
    Span<const int64_t> cornerOffsets() const;
    // Every corner, bundle by bundle, layer by layer, bundleArity(b) per face.
    Span<const int32_t> corners() const;

    int32_t bundleArity(int32_t bundle) const;
    int32_t bundleTip(int32_t bundle) const;

    // The length unit of the positions (metadata; kept by every operation).
    Units units() const;
    void setUnits(Units units);
    // Named groups of root faces (an OBJ's face groups, hair groups of a haircut). Every
    // topology operation keeps them: a bundle that is split or subdivided gives its group to
    // its parts. Names are unique and non-empty; bundleGroups() is empty when the mesh has no
    // groups, else one entry per bundle: an index into groupNames() or -1 (in no group).
    const std::vector<std::string>& groupNames() const;
    Span<const int32_t> bundleGroups() const;
    // Replace the groups (empty vectors remove them). Throws Error(InvalidArgument) on a
    // wrong length, an index out of range, an empty or repeated name; then nothing changes.
    void setGroups(std::vector<std::string> names, std::vector<int32_t> bundleGroups);
    // The bundles of one group, ascending; Error(InvalidArgument) for an unknown name.
    std::vector<int32_t> groupBundles(const std::string& name) const;
    // Corners of the bundle's face on one layer (0 <= layer <= tip).
    Span<const int32_t> bundleFace(int32_t bundle, int32_t layer) const;
    int32_t faceId(int32_t bundle, int32_t layer) const;
    FaceRef face(int32_t faceId) const;
    Span<const int32_t> faceCorners(int32_t faceId) const;
    bool isTipFace(int32_t faceId) const;
    std::vector<int32_t> tipFaces() const;

    // Every violation of the paper's constraints as a readable message; empty when valid.
    std::vector<std::string> validate() const;
    // Root-layer, external (on the volume's outer surface, paper 3.3) or internal, per vertex.
    std::vector<VertexClass> classifyVertices() const;
    std::vector<uint8_t> externalMask() const;  // 1 for Root and External vertices

    // Face Extrude (paper 3.2) of tip faces. Transactional: on error nothing changes.
    ExtrudeResult extrude(Span<const int32_t> faceIds, const ExtrudeOptions& options = {});
    // Extrude every tip face.
    ExtrudeResult extrudeAll(const ExtrudeOptions& options = {});

    // Changes whenever topology changes (not when only positions move).
    uint64_t topologyRevision() const;
    // Hash of topology only (parents, arities, tips, corners): equal meshes give equal values.
    uint64_t topologyHash() const;
    // Hash of topology and the exact bytes of the positions.
    uint64_t hash() const;
    bool operator==(const HairMesh& other) const;  // same topology and bitwise positions
    bool operator!=(const HairMesh& other) const { return !(*this == other); }

private:
    friend struct internal::MeshAccess;
    explicit HairMesh(std::unique_ptr<internal::MeshData> data);

    std::unique_ptr<internal::MeshData> mData;
    uint64_t mPositionsRevision;
    Units mUnits = Units::None;
};

} // namespace hairmesh

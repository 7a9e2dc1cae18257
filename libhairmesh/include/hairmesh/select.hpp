// SPDX-License-Identifier: Apache-2.0
// Selections for the modeler's tools (docs/modeling.md): vertices or faces picked by id, layer,
// group, a sphere or a box, and vertex class; grown or shrunk along the mesh's edges. A
// selection is a plain vector of ids, ascending and without repeats, so it can be carried
// through topology edits with remapIds (topology.hpp).
#pragma once

#include <hairmesh/mesh.hpp>

#include <optional>
#include <string>
#include <vector>

namespace hairmesh {

// Vertex classes for a selection, as flags: Root (layer 0), External and Internal (paper 3.3,
// HairMesh::classifyVertices), Tip (a corner of a tip face above the root layer; tip vertices
// are also External). A face is selected by class Root when it is on layer 0 and Tip when it
// is its bundle's tip face above the root layer; External and Internal do not apply to faces.
enum SelectClass : uint32_t {
    SelectRoot = 1u << 0,
    SelectExternal = 1u << 1,
    SelectInternal = 1u << 2,
    SelectTip = 1u << 3,
};

struct SelectSphere {
    Vec3 centre{0.0};
    double radius = 0.0; // >= 0; a point on the sphere is inside
};
struct SelectBox {
    Vec3 lo{0.0}; // lo <= hi per axis; the faces of the box are inside
    Vec3 hi{0.0};
};

// The criteria of a selection; every criterion that is set must hold (they intersect). A face
// is inside a sphere or box when the centroid of its corners is.
struct SelectQuery {
    std::optional<std::vector<int32_t>> ids;    // these ids only
    std::optional<std::vector<int32_t>> layers; // on one of these layers
    std::vector<std::string> groups;            // empty: any; else the bundle is in one of them
                                                // (a vertex: one of the faces using it is)
    std::optional<SelectSphere> sphere;
    std::optional<SelectBox> box;
    uint32_t classes = 0; // SelectClass flags, one must match; 0: any class
};

// Ascending vertex or face ids matching every criterion. Throws Error(InvalidArgument) for an
// id out of range, an unknown group, NaN or a negative radius, an inverted box, a class flag a
// face cannot have.
HAIRMESH_API std::vector<int32_t> selectVertices(const HairMesh& mesh, const SelectQuery& query);
HAIRMESH_API std::vector<int32_t> selectFaces(const HairMesh& mesh, const SelectQuery& query);

// Adjacency the grow and shrink steps walk. Vertices: the edges of the hair mesh (the edges of
// every face, and each vertex with its parent: the extruded edges of the prisms). Faces: faces
// of one layer sharing a vertex, and the consecutive faces of one bundle (the prism between).
HAIRMESH_API std::vector<int32_t> vertexNeighbours(const HairMesh& mesh, int32_t vertex);
HAIRMESH_API std::vector<int32_t> faceNeighbours(const HairMesh& mesh, int32_t face);

// steps > 0 grows the selection by that many rings of neighbours; steps < 0 shrinks it, each
// step dropping every selected element with a neighbour outside the selection. Ascending ids.
HAIRMESH_API std::vector<int32_t> growVertexSelection(const HairMesh& mesh,
                                                      Span<const int32_t> vertices, int steps);
HAIRMESH_API std::vector<int32_t> growFaceSelection(const HairMesh& mesh, Span<const int32_t> faces,
                                                    int steps);

// The corners of the faces, ascending without repeats (a face selection as vertices).
HAIRMESH_API std::vector<int32_t> faceVertices(const HairMesh& mesh, Span<const int32_t> faces);

} // namespace hairmesh

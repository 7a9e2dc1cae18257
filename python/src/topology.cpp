// SPDX-License-Identifier: Apache-2.0
// The topology module (paper 3.2): EditResult, the Face/Layer/Vertex/Edge operations on a
// HairMesh and the index-map helpers that carry selections through them.
#include "bindings.hpp"

#include <hairmesh/topology.hpp>

namespace hairmesh {
namespace python {

namespace {

using MeshClass = py::class_<PyMesh>;

std::vector<Edge> toEdgeList(py::handle obj, const char* what)
{
    auto flat = toIndexList(py::module_::import("numpy").attr("ravel")(obj), what);
    py::array arr = py::array::ensure(obj);
    bool shaped =
        arr && ((arr.ndim() == 2 && arr.shape(1) == 2) || (arr.ndim() == 1 && arr.shape(0) == 2));
    if (!shaped) throw py::value_error(std::string(what) + " must be vertex pairs: shape (n, 2)");
    std::vector<Edge> out(flat.size() / 2);
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = Edge{flat[2 * i], flat[2 * i + 1]};
    return out;
}

WeldPosition weldPosition(const std::string& position)
{
    WeldPosition p = position == "first" ? WeldPosition::First : WeldPosition::Mean;
    if (position != "first" && position != "mean")
        throw py::value_error("position must be 'mean' or 'first', not '" + position + "'");
    return p;
}

void exportEditResult(py::module_& m)
{
    py::class_<EditResult>(
        m, "EditResult",
        "What a topology operation did: old-to-new index maps (-1 where removed) "
        "so selections survive the edit, and what it created.")
        .def_property_readonly(
            "vertex_map", [](const EditResult& r) { return indexArray(r.vertexMap); },
            "Old vertex id -> new id, -1 when removed (int32 array).")
        .def_property_readonly(
            "face_map", [](const EditResult& r) { return indexArray(r.faceMap); },
            "Old face id -> new id, -1 when removed (int32 array).")
        .def_property_readonly(
            "new_vertices", [](const EditResult& r) { return indexArray(r.newVertices); },
            "Vertices the operation created (int32 array).")
        .def_property_readonly(
            "new_faces", [](const EditResult& r) { return indexArray(r.newFaces); },
            "Faces the operation created (int32 array).")
        .def_property_readonly(
            "vertex_origin", [](const EditResult& r) { return indexArray(r.vertexOrigin); },
            "New vertex id -> the old id it came from, -1 when made from several (int32 array).")
        .def_property_readonly(
            "face_origin", [](const EditResult& r) { return indexArray(r.faceOrigin); },
            "New face id -> the old id it came from, -1 when made from several (int32 array).")
        .def_readonly("topology_revision", &EditResult::topologyRevision,
                      "The mesh's topology revision after the edit.")
        .def("__repr__", [](const EditResult& r) {
            return "<hairmesh.EditResult: " + std::to_string(r.newVertices.size()) +
                   " new vertices, " + std::to_string(r.newFaces.size()) + " new faces>";
        });
}

// Face Extrude (as an EditResult) and Face Delete; the faces a layer operation acts on.
void defineFaceOperations(MeshClass& mesh)
{
    mesh.def(
            "face_extrude",
            [](PyMesh& s, py::object faces, double distance) {
                auto ids = toIndexList(faces, "faces");
                ExtrudeOptions o;
                o.distance = distance;
                return topologyEdit(s, "HairMesh.face_extrude", [&] {
                    return faceExtrude(s.mesh, {ids.data(), ids.size()}, o);
                });
            },
            py::arg("faces"), py::arg("distance") = 1.0,
            "Face Extrude of tip faces along the vertex normals, returning the index maps of an "
            "EditResult.")
        .def(
            "face_delete",
            [](PyMesh& s, py::object faces) {
                auto ids = toIndexList(faces, "faces");
                return topologyEdit(s, "HairMesh.face_delete", [&] {
                    return faceDelete(s.mesh, {ids.data(), ids.size()});
                });
            },
            py::arg("faces"),
            "Face Delete: remove the tip face (last prism) of each selected bundle; a tip face on "
            "the root layer deletes the bundle. Every face must be a tip face. Returns an "
            "EditResult.")
        .def(
            "connected_layer_faces",
            [](PyMesh& s, py::object faces) {
                ReadGuard g(s.busy, "HairMesh.connected_layer_faces");
                auto ids = toIndexList(faces, "faces");
                auto r = connectedLayerFaces(s.mesh, {ids.data(), ids.size()});
                return copyArray(r.data(), r.size());
            },
            py::arg("faces"),
            "The faces layer_insert/layer_remove act on: every face on the selection's layer "
            "connected to a selected face through shared vertices (ascending ids).");
}

// Layer Insert and Layer Remove.
void defineLayerOperations(MeshClass& mesh)
{
    mesh.def(
            "layer_insert",
            [](PyMesh& s, py::object faces, double t) {
                auto ids = toIndexList(faces, "faces");
                LayerInsertOptions o;
                o.t = t;
                return topologyEdit(s, "HairMesh.layer_insert", [&] {
                    return layerInsert(s.mesh, {ids.data(), ids.size()}, o);
                });
            },
            py::arg("faces"), py::arg("t") = 0.5,
            "Layer Insert: a new layer below the selected layer k >= 1 on every face connected to "
            "the selection, its vertices at lerp(parent, vertex, t). Returns an EditResult.")
        .def(
            "layer_remove",
            [](PyMesh& s, py::object faces) {
                auto ids = toIndexList(faces, "faces");
                return topologyEdit(s, "HairMesh.layer_remove", [&] {
                    return layerRemove(s.mesh, {ids.data(), ids.size()});
                });
            },
            py::arg("faces"),
            "Layer Remove: remove layer k >= 1 from every face connected to the selection; the "
            "root layer cannot be removed. Returns an EditResult.");
}

// Vertex Separate and Edge Separate: cuts.
void defineSeparations(MeshClass& mesh)
{
    mesh.def(
            "vertex_separate",
            [](PyMesh& s, int32_t vertex, py::object faces) {
                std::vector<int32_t> ids =
                    faces.is_none() ? std::vector<int32_t>() : toIndexList(faces, "faces");
                return topologyEdit(s, "HairMesh.vertex_separate", [&] {
                    return vertexSeparate(s.mesh, vertex, {ids.data(), ids.size()});
                });
            },
            py::arg("vertex"), py::arg("faces") = py::none(),
            "Vertex Separate: split a vertex (layer >= 1) shared by several faces of its layer "
            "into coincident copies (None: one per face; else the given faces share one new "
            "copy), propagated to every layer above. Returns an EditResult.")
        .def(
            "edge_separate",
            [](PyMesh& s, py::object edges) {
                auto e = toEdgeList(edges, "edges");
                return topologyEdit(s, "HairMesh.edge_separate", [&] {
                    return edgeSeparate(s.mesh, {e.data(), e.size()});
                });
            },
            py::arg("edges"),
            "Edge Separate: cut one layer (>= 1) along edges given as vertex pairs (n, 2), "
            "propagated to every layer above. Returns an EditResult.");
}

// Vertex Weld (one set or several) and Edge Weld: the inverses of the cuts.
void defineWelds(MeshClass& mesh)
{
    mesh.def(
            "vertex_weld",
            [](PyMesh& s, py::object vertices, const std::string& position) {
                auto v = toIndexList(vertices, "vertices");
                WeldPosition p = weldPosition(position);
                return topologyEdit(s, "HairMesh.vertex_weld", [&] {
                    return vertexWeld(s.mesh, {v.data(), v.size()}, p);
                });
            },
            py::arg("vertices"), py::arg("position") = "mean",
            "Vertex Weld: merge vertices of one layer that descend from the same root vertex (and "
            "their ancestors below), at their 'mean' or the 'first' one's position. Returns an "
            "EditResult.")
        .def(
            "vertex_weld_sets",
            [](PyMesh& s, py::object sets, const std::string& position) {
                std::vector<std::vector<int32_t>> v;
                for (py::handle set : sets)
                    v.push_back(toIndexList(set, "sets"));
                WeldPosition p = weldPosition(position);
                return topologyEdit(s, "HairMesh.vertex_weld_sets",
                                    [&] { return vertexWeldSets(s.mesh, v, p); });
            },
            py::arg("sets"), py::arg("position") = "mean",
            "Several vertex welds in one edit (e.g. undoing a cut along many edges): each set as "
            "in vertex_weld; sets may lie on different layers. Returns an EditResult.")
        .def(
            "edge_weld",
            [](PyMesh& s, py::object edges, const std::string& position) {
                auto e = toEdgeList(edges, "edges");
                WeldPosition p = weldPosition(position);
                return topologyEdit(s, "HairMesh.edge_weld", [&] {
                    return edgeWeld(s.mesh, {e.data(), e.size()}, p);
                });
            },
            py::arg("edges"), py::arg("position") = "mean",
            "Edge Weld: merge edges (vertex pairs) of one layer whose ends descend from the same "
            "root vertices, with their ancestors below. Returns an EditResult.");
}

// Face Divide and Edge Divide: new bundles and new vertices inside existing ones.
void defineDivisions(MeshClass& mesh)
{
    mesh.def(
            "face_divide",
            [](PyMesh& s, int32_t face, int32_t a, int32_t b) {
                return topologyEdit(s, "HairMesh.face_divide",
                                    [&] { return faceDivide(s.mesh, face, a, b); });
            },
            py::arg("face"), py::arg("corner_a"), py::arg("corner_b"),
            "Face Divide: a chord between two non-adjacent corners splits the face's bundle on "
            "every layer into two bundles (the second appended). Returns an EditResult.")
        .def(
            "edge_divide",
            [](PyMesh& s, py::object edge, double t) {
                auto e = toEdgeList(edge, "edge");
                if (e.size() != 1) throw py::value_error("edge must be one vertex pair (a, b)");
                return topologyEdit(s, "HairMesh.edge_divide",
                                    [&] { return edgeDivide(s.mesh, e[0], t); });
            },
            py::arg("edge"), py::arg("t") = 0.5,
            "Edge Divide: a new vertex at lerp(a, b, t) on edge (a, b), propagated through the "
            "bundle and every bundle on the same root edge. Returns an EditResult.");
}

// remap_ids and compose_edits: selections and edits through index maps.
void exportIndexMaps(py::module_& m)
{
    m.def(
        "remap_ids",
        [](py::object ids, py::object map) {
            auto i = toIndexList(ids, "ids");
            auto mp = toIndexList(map, "map");
            auto r = remapIds({i.data(), i.size()}, mp);
            return copyArray(r.data(), r.size());
        },
        py::arg("ids"), py::arg("map"),
        "Map a selection through an EditResult's vertex_map or face_map: removed ids dropped, "
        "merged ids kept once, first-seen order.");
    m.def("compose_edits", &composeEdits, py::arg("first"), py::arg("second"),
          "One EditResult equivalent to applying first, then second.");
}

} // namespace

void exportTopology(py::module_& m)
{
    exportEditResult(m);
    MeshClass mesh = m.attr("HairMesh");
    defineFaceOperations(mesh);
    defineLayerOperations(mesh);
    defineSeparations(mesh);
    defineWelds(mesh);
    defineDivisions(mesh);
    exportIndexMaps(m);
}

} // namespace python
} // namespace hairmesh

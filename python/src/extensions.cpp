// Operations that landed after the foundation: topology (paper 3.2), subdivision, the internal
// vertex solver (3.3) and the exporter registry. Each part is compiled when its library module
// is in the checkout (python/CMakeLists.txt defines HAIRMESH_PY_HAS_*), and hairmesh.features
// lists what this build has. Styling is in style.cpp.
#include "bindings.hpp"

#if HAIRMESH_PY_HAS_SUBDIV
#include <hairmesh/subdiv.hpp>
#endif
#if HAIRMESH_PY_HAS_SOLVE
#include <hairmesh/solve.hpp>
#endif
#if HAIRMESH_PY_HAS_PLUGIN
#include <hairmesh/plugins.hpp>
#endif

#include <cmath>
#include <sstream>

namespace hairmesh {
namespace python {

namespace {

[[maybe_unused]] std::vector<Edge> toEdgeList(py::handle obj, const char* what)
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

// Runs a topology operation on a mesh: exclusive use, GIL released, positions views settled.
template <typename Fn> auto topologyEdit(PyMesh& s, const char* what, Fn&& fn) -> decltype(fn())
{
    WriteGuard g(s.busy, what);
    return editMesh(s, [&] {
        py::gil_scoped_release release;
        return fn();
    });
}

#if HAIRMESH_PY_HAS_SUBDIV
struct SubdivideResult : EditResult {
    std::vector<int32_t> bundleOffsets;
};
#endif

#if HAIRMESH_PY_HAS_SOLVE
SolveOptions solveOptions(double tolerance, int maxIterations, const py::object& pins,
                          bool warmStart, const std::string& preconditioner,
                          const std::string& underConstrained, const std::string& axes)
{
    SolveOptions o;
    o.tolerance = tolerance;
    o.maxIterations = maxIterations;
    if (!pins.is_none()) o.pins = toIndexList(pins, "pins");
    o.warmStart = warmStart;
    if (preconditioner == "jacobi")
        o.preconditioner = Preconditioner::Jacobi;
    else if (preconditioner == "none")
        o.preconditioner = Preconditioner::None;
    else if (preconditioner == "strand")
        o.preconditioner = Preconditioner::Strand;
    else if (preconditioner == "layers")
        o.preconditioner = Preconditioner::Layers;
    else
        throw py::value_error("preconditioner must be 'layers', 'jacobi', 'strand' or 'none', not '" +
                              preconditioner + "'");
    if (underConstrained == "fail")
        o.underConstrained = UnderConstrainedRule::Fail;
    else if (underConstrained == "anchor-lowest")
        o.underConstrained = UnderConstrainedRule::AnchorLowest;
    else
        throw py::value_error("under_constrained must be 'fail' or 'anchor-lowest', not '" +
                              underConstrained + "'");
    o.axes = 0;
    for (char c : axes) {
        if (c == 'x')
            o.axes |= AxisX;
        else if (c == 'y')
            o.axes |= AxisY;
        else if (c == 'z')
            o.axes |= AxisZ;
        else
            throw py::value_error("axes must be letters of 'xyz', not '" + axes + "'");
    }
    return o;
}

const char* kSolveArgsDoc =
    "tolerance: stop when ||b - A x|| <= tolerance * ||b|| for every solved coordinate; "
    "max_iterations: cap (reaching it is no error: success is False); pins: extra fixed vertex "
    "ids; "
    "warm_start: start from the current positions (False: a cold start); preconditioner 'layers' "
    "(default: exact layer Laplacian solves in hair-direction variables, 1 to a few iterations) | 'jacobi' | "
    "'strand' (D^T W D, diagonal W; docs/solver.md) | 'none'; under_constrained "
    "'fail' (InvalidOperationError naming the vertices) | 'anchor-lowest' "
    "(pin the lowest vertex of each free component nothing fixes); axes: which of 'xyz' to solve; "
    "progress(f) once per iteration, False cancels (positions untouched). The GIL is released.";
#endif

#if HAIRMESH_PY_HAS_PLUGIN
ExportOptions exportOptions(const py::object& plugin, const py::object& options)
{
    ExportOptions o;
    if (!plugin.is_none()) o.pluginId = plugin.cast<std::string>();
    if (!options.is_none()) {
        for (auto item : options.cast<py::dict>()) {
            std::string key = py::str(item.first);
            py::handle v = item.second;
            std::string value;
            if (py::isinstance<py::bool_>(v)) {
                value = v.cast<bool>() ? "1" : "0";
            } else if (py::isinstance<py::str>(v)) {
                value = v.cast<std::string>();
            } else if (py::isinstance<py::tuple>(v) || py::isinstance<py::list>(v)) {
                for (py::handle e : v)
                    value += (value.empty() ? "" : ",") +
                             std::string(
                                 py::str(py::reinterpret_borrow<py::object>(e).cast<py::float_>()));
            } else {
                value = py::str(v);
            }
            o.options.emplace_back(key, value);
        }
    }
    return o;
}

py::dict pluginDict(const PluginInfo& p)
{
    py::dict d;
    d["id"] = p.id;
    d["name"] = p.name;
    d["path"] = p.path;
    d["extensions"] = p.extensions;
    d["option_help"] = p.optionHelp;
    d["built_in"] = p.builtIn;
    d["needs_strands"] = (p.flags & 1u) != 0;
    d["needs_mesh"] = (p.flags & 2u) != 0;
    return d;
}
#endif

} // namespace

void bindExtensions(py::module_& m)
{
    py::list features;
    py::class_<PyMesh> mesh = m.attr("HairMesh");
    [[maybe_unused]] py::class_<PyStrands> strands = m.attr("Strands");
    [[maybe_unused]] py::class_<EditResult> editResult = m.attr("EditResult");

#if HAIRMESH_PY_HAS_TOPOLOGY
    features.append("topology");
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
            "the "
            "root layer deletes the bundle. Every face must be a tip face. Returns an EditResult.")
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
            "connected "
            "to a selected face through shared vertices (ascending ids).")
        .def(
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
            "the "
            "selection, its vertices at lerp(parent, vertex, t). Returns an EditResult.")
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
            "root "
            "layer cannot be removed. Returns an EditResult.")
        .def(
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
            "into "
            "coincident copies (None: one per face; else the given faces share one new copy), "
            "propagated to every layer above. Returns an EditResult.")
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
            "propagated "
            "to every layer above. Returns an EditResult.")
        .def(
            "vertex_weld",
            [](PyMesh& s, py::object vertices, const std::string& position) {
                auto v = toIndexList(vertices, "vertices");
                WeldPosition p = position == "first" ? WeldPosition::First : WeldPosition::Mean;
                if (position != "first" && position != "mean")
                    throw py::value_error("position must be 'mean' or 'first', not '" + position +
                                          "'");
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
                WeldPosition p = position == "first" ? WeldPosition::First : WeldPosition::Mean;
                if (position != "first" && position != "mean")
                    throw py::value_error("position must be 'mean' or 'first', not '" + position +
                                          "'");
                return topologyEdit(s, "HairMesh.vertex_weld_sets",
                                    [&] { return vertexWeldSets(s.mesh, v, p); });
            },
            py::arg("sets"), py::arg("position") = "mean",
            "Several vertex welds in one edit (e.g. undoing a cut along many edges): each set as "
            "in "
            "vertex_weld; sets may lie on different layers. Returns an EditResult.")
        .def(
            "edge_weld",
            [](PyMesh& s, py::object edges, const std::string& position) {
                auto e = toEdgeList(edges, "edges");
                WeldPosition p = position == "first" ? WeldPosition::First : WeldPosition::Mean;
                if (position != "first" && position != "mean")
                    throw py::value_error("position must be 'mean' or 'first', not '" + position +
                                          "'");
                return topologyEdit(s, "HairMesh.edge_weld", [&] {
                    return edgeWeld(s.mesh, {e.data(), e.size()}, p);
                });
            },
            py::arg("edges"), py::arg("position") = "mean",
            "Edge Weld: merge edges (vertex pairs) of one layer whose ends descend from the same "
            "root "
            "vertices, with their ancestors below. Returns an EditResult.")
        .def(
            "face_divide",
            [](PyMesh& s, int32_t face, int32_t a, int32_t b) {
                return topologyEdit(s, "HairMesh.face_divide",
                                    [&] { return faceDivide(s.mesh, face, a, b); });
            },
            py::arg("face"), py::arg("corner_a"), py::arg("corner_b"),
            "Face Divide: a chord between two non-adjacent corners splits the face's bundle on "
            "every "
            "layer into two bundles (the second appended). Returns an EditResult.")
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
            "bundle "
            "and every bundle on the same root edge. Returns an EditResult.");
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
        "merged "
        "ids kept once, first-seen order.");
    m.def("compose_edits", &composeEdits, py::arg("first"), py::arg("second"),
          "One EditResult equivalent to applying first, then second.");
#endif

#if HAIRMESH_PY_HAS_SUBDIV
    features.append("subdiv");
    py::class_<SubdivideResult, EditResult>(m, "SubdivideResult",
                                            "An EditResult plus where each old bundle went.")
        .def_property_readonly(
            "bundle_offsets",
            [](const SubdivideResult& r) {
                return copyArray(r.bundleOffsets.data(), r.bundleOffsets.size());
            },
            "Old bundle b became new bundles bundle_offsets[b]:bundle_offsets[b+1] (int32 array).");
    mesh.def(
        "subdivide",
        [](PyMesh& s, py::object bundles, const std::string& scheme, int32_t levels) {
            SubdivScheme sc = parseSubdivScheme(scheme);
            std::vector<int32_t> ids;
            if (!bundles.is_none()) ids = toIndexList(bundles, "bundles");
            return topologyEdit(s, "HairMesh.subdivide", [&] {
                SubdivBundleMap map;
                SubdivideResult r;
                EditResult e = bundles.is_none()
                                   ? subdivideAll(s.mesh, sc, levels, &map)
                                   : subdivide(s.mesh, sc, {ids.data(), ids.size()}, levels, &map);
                static_cast<EditResult&>(r) = std::move(e);
                r.bundleOffsets = std::move(map.offsets);
                return r;
            });
        },
        py::arg("bundles") = py::none(), py::kw_only(), py::arg("scheme") = "catmull-clark",
        py::arg("levels") = 1,
        "Catmull-Clark ('catmull-clark') or Loop ('loop') subdivision of the given bundles (None: "
        "all), `levels` times, on every layer (positions from OpenSubdiv); each child face becomes "
        "a bundle. Loop needs triangles. Transactional. Returns a SubdivideResult.");
#endif

#if HAIRMESH_PY_HAS_SOLVE
    features.append("solve");
    py::class_<SolveState>(m, "SolveState",
                           "Outcome of an iterative solve (after OpenVDB's math::pcg::State).")
        .def_readonly("success", &SolveState::success,
                      "Every solved coordinate reached the tolerance.")
        .def_readonly("iterations", &SolveState::iterations,
                      "PCG iterations (the coordinates run in lockstep).")
        .def_readonly("relative_error", &SolveState::relativeError,
                      "Max over coordinates of ||b - A x|| / ||b||.")
        .def_readonly("absolute_error", &SolveState::absoluteError,
                      "Max over coordinates of ||b - A x|| (mesh units).")
        .def(
            "__bool__", [](const SolveState& s) { return s.success; },
            "True when the solve converged.")
        .def("__repr__", [](const SolveState& s) {
            std::ostringstream o;
            o << "<hairmesh.SolveState: " << (s.success ? "converged" : "not converged") << " in "
              << s.iterations << " iterations, relative error " << s.relativeError << ">";
            return o.str();
        });
    py::class_<SolveResult>(m, "SolveResult",
                            "What HairMesh.solve() did: the solver state and the system's size.")
        .def_readonly("state", &SolveResult::state, "The SolveState.")
        .def_property_readonly(
            "success", [](const SolveResult& r) { return r.state.success; }, "state.success.")
        .def_property_readonly(
            "iterations", [](const SolveResult& r) { return r.state.iterations; },
            "state.iterations.")
        .def_property_readonly(
            "relative_error", [](const SolveResult& r) { return r.state.relativeError; },
            "state.relative_error.")
        .def_property_readonly(
            "absolute_error", [](const SolveResult& r) { return r.state.absoluteError; },
            "state.absolute_error.")
        .def_readonly("free_vertices", &SolveResult::freeVertices, "Number of vertices solved for.")
        .def_readonly("fixed_vertices", &SolveResult::fixedVertices,
                      "Number of vertices held fixed.")
        .def_property_readonly(
            "anchored",
            [](const SolveResult& r) { return copyArray(r.anchored.data(), r.anchored.size()); },
            "Vertices pinned by under_constrained='anchor-lowest' (int32 array).")
        .def_readonly("reused_system", &SolveResult::reusedSystem,
                      "The assembled system came from the cache.")
        .def_readonly("assemble_seconds", &SolveResult::assembleSeconds,
                      "Time spent assembling the system.")
        .def_readonly("solve_seconds", &SolveResult::solveSeconds,
                      "Time spent in the right-hand side, PCG and write-back.")
        .def(
            "__bool__", [](const SolveResult& r) { return r.state.success; },
            "True when the solve converged.")
        .def("__repr__", [](const SolveResult& r) {
            std::ostringstream o;
            o << "<hairmesh.SolveResult: " << (r.state.success ? "converged" : "not converged")
              << " in " << r.state.iterations << " iterations, " << r.freeVertices
              << " free vertices>";
            return o.str();
        });

    mesh.def(
            "solve",
            [](PyMesh& s, double tolerance, int maxIterations, py::object pins, bool warmStart,
               const std::string& preconditioner, const std::string& underConstrained,
               const std::string& axes, py::object progress) {
                WriteGuard g(s.busy, "HairMesh.solve");
                SolveOptions o = solveOptions(tolerance, maxIterations, pins, warmStart,
                                              preconditioner, underConstrained, axes);
                Progress p(progress);
                o.progress = p.fn();
                return editMesh(
                    s, [&] { return withoutGil(p, [&] { return relaxInternal(s.mesh, o); }); });
            },
            py::kw_only(), py::arg("tolerance") = 1e-8, py::arg("max_iterations") = 5000,
            py::arg("pins") = py::none(), py::arg("warm_start") = true,
            py::arg("preconditioner") = "layers", py::arg("under_constrained") = "fail",
            py::arg("axes") = "xyz", py::arg("progress") = py::none(),
            (std::string(
                 "Place the internal vertices (paper 3.3): minimise the difference of hair "
                 "directions along every side quad with the root layer, the external vertices "
                 "and the pins fixed, by preconditioned CG (default: the exact layers preconditioner). "
                 "Positions views stay attached "
                 "and show the result. Returns a SolveResult. ") +
             kSolveArgsDoc)
                .c_str())
        .def(
            "move_external",
            [](PyMesh& s, py::object ids, py::object positions, double tolerance, int maxIterations,
               py::object pins, bool warmStart, const std::string& preconditioner,
               const std::string& underConstrained, const std::string& axes, py::object progress) {
                WriteGuard g(s.busy, "HairMesh.move_external");
                auto v = toIndexList(ids, "ids");
                auto p3 = toVec3List(positions, "positions");
                SolveOptions o = solveOptions(tolerance, maxIterations, pins, warmStart,
                                              preconditioner, underConstrained, axes);
                Progress p(progress);
                o.progress = p.fn();
                return editMesh(s, [&] {
                    return withoutGil(p, [&] {
                        return moveExternalVertices(s.mesh, {v.data(), v.size()},
                                                    {p3.data(), p3.size()}, o);
                    });
                });
            },
            py::arg("ids"), py::arg("positions"), py::kw_only(), py::arg("tolerance") = 1e-8,
            py::arg("max_iterations") = 5000, py::arg("pins") = py::none(),
            py::arg("warm_start") = true, py::arg("preconditioner") = "layers",
            py::arg("under_constrained") = "fail", py::arg("axes") = "xyz",
            py::arg("progress") = py::none(),
            (std::string("Move fixed vertices (root, external or pinned) to positions (n, 3), then "
                         "solve; on error nothing moves. Returns a SolveResult. ") +
             kSolveArgsDoc)
                .c_str())
        .def(
            "internal_system",
            [](PyMesh& s, py::object pins, const std::string& underConstrained) {
                ReadGuard g(s.busy, "HairMesh.internal_system");
                SolveOptions o =
                    solveOptions(1e-8, 1, pins, true, "jacobi", underConstrained, "xyz");
                InternalSystem sys;
                {
                    py::gil_scoped_release release;
                    sys = internalSystem(s.mesh, o);
                }
                py::dict d;
                d["free_vertices"] = copyArray(sys.freeVertices.data(), sys.freeVertices.size());
                d["row_offsets"] = copyArray(sys.rowOffsets.data(), sys.rowOffsets.size());
                d["columns"] = copyArray(sys.columns.data(), sys.columns.size());
                d["values"] = copyArray(sys.values.data(), sys.values.size());
                auto vec3 = [](const std::vector<Vec3>& v) {
                    py::array_t<double> a({py::ssize_t(v.size()), py::ssize_t(3)});
                    if (!v.empty())
                        std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(Vec3));
                    return a;
                };
                d["rhs"] = vec3(sys.rhs);
                d["start"] = vec3(sys.start);
                d["origin"] = py::make_tuple(sys.origin.x, sys.origin.y, sys.origin.z);
                return d;
            },
            py::kw_only(), py::arg("pins") = py::none(), py::arg("under_constrained") = "fail",
            "The SPD system A x = b solve() works on, as a dict of arrays: free_vertices (row i is "
            "that "
            "vertex), CSR row_offsets/columns/values of A, rhs b (n, 3), start (n, 3) and origin "
            "(solution position = origin + x). For checks with an external solver (e.g. scipy).");
    m.def("release_solver_cache", &releaseSolverCache, "Free the solver's cached systems.");
#endif

#if HAIRMESH_PY_HAS_PLUGIN
    features.append("plugin");
    m.def(
        "plugins",
        [] {
            py::list out;
            for (const PluginRef& p : PluginRegistry::global().plugins())
                out.append(pluginDict(p.info()));
            return out;
        },
        "Every registered exporter as a dict (id, name, path, extensions, option_help, built_in, "
        "needs_strands, needs_mesh): the built-ins (.hair, .hmesh) and the plugins found on "
        "HAIRMESH_PLUGIN_PATH and in the package's plugin folder.");
    m.def(
        "plugin_rejections", [] { return PluginRegistry::global().defaultRejections(); },
        "Why plugin files in the default folders were rejected (one message each).");
    m.def("plugin_folder", &pluginFolder, "The folder of installed plugins next to the library.");
    m.def(
        "load_plugin",
        [](py::object path) {
            return pluginDict(PluginRegistry::global().load(pathString(path)).info());
        },
        py::arg("path"),
        "Load one exporter plugin (a shared library built against hairmesh_plugin.h) into the "
        "registry; returns its description. Raises InvalidOperationError with the reason when it "
        "is refused (missing entry symbol, ABI mismatch, duplicate id, failing init).");
    strands.def(
        "export",
        [](PyStrands& s, py::object path, py::object plugin, py::object meshObj, py::object options,
           py::object progress) {
            std::string p = pathString(path);
            ReadGuard g(s.busy, "Strands.export");
            PyMesh* mp = meshObj.is_none() ? nullptr : &meshObj.cast<PyMesh&>();
            std::optional<ReadGuard> mg;
            if (mp) mg.emplace(mp->busy, "Strands.export");
            ExportOptions o = exportOptions(plugin, options);
            Progress pr(progress);
            o.progress = pr.fn();
            withoutGil(pr, [&] { exportFile(p, &s.strands, mp ? &mp->mesh : nullptr, o); });
        },
        py::arg("path"), py::arg("plugin") = py::none(), py::kw_only(),
        py::arg("mesh") = py::none(), py::arg("options") = py::none(),
        py::arg("progress") = py::none(),
        "Export through the exporter registry: by the path's extension (.hair, .pov, ...) or by "
        "plugin id. mesh: the hair mesh, for exporters that also write the scalp; options: a dict "
        "passed to the exporter (values become strings: True -> '1', (r, g, b) -> 'r,g,b'); see "
        "hairmesh.plugins() for each one's option_help. The GIL is released.");
    mesh.def(
        "export",
        [](PyMesh& s, py::object path, py::object plugin, py::object options) {
            std::string p = pathString(path);
            ReadGuard g(s.busy, "HairMesh.export");
            ExportOptions o = exportOptions(plugin, options);
            Progress pr{py::none()};
            o.progress = pr.fn();
            withoutGil(pr, [&] { exportFile(p, nullptr, &s.mesh, o); });
        },
        py::arg("path"), py::arg("plugin") = py::none(), py::kw_only(),
        py::arg("options") = py::none(),
        "Export the mesh alone through the exporter registry (e.g. the built-in .hmesh).");
#else
    strands.def(
        "export",
        [](PyStrands& s, py::object path, py::object plugin, py::object, py::object, py::object) {
            std::string p = pathString(path);
            bool hair = p.size() >= 5 && p.compare(p.size() - 5, 5, ".hair") == 0;
            if ((!plugin.is_none() && plugin.cast<std::string>() != "hair") ||
                (plugin.is_none() && !hair))
                throw py::value_error(
                    p + ": this build has no exporter registry; only .hair is written");
            ReadGuard g(s.busy, "Strands.export");
            py::gil_scoped_release release;
            writeHair(s.strands, p);
        },
        py::arg("path"), py::arg("plugin") = py::none(), py::kw_only(),
        py::arg("mesh") = py::none(), py::arg("options") = py::none(),
        py::arg("progress") = py::none(),
        "Export by extension; this build has no exporter registry, so only .hair is written.");
#endif

    m.attr("features") = py::tuple(features);
}

} // namespace python
} // namespace hairmesh

// SPDX-License-Identifier: Apache-2.0
// The modeling module (docs/modeling.md): selections, soft transforms with the internal
// vertices re-solved, mirror modeling, keep-out from a Python signed distance, extrude along a
// path, and the scalp checks. Geometry edits keep the positions views attached; a keep-out
// callback runs Python, so these edits hold the GIL.
#include "bindings.hpp"

#include <hairmesh/modeling.hpp>
#include <hairmesh/scalp.hpp>
#include <hairmesh/select.hpp>

namespace hairmesh {
namespace python {

namespace {

using MeshClass = py::class_<PyMesh>;

Vec3 vec3(py::handle obj, const char* what)
{
    auto v = toVec3List(obj, what);
    if (v.size() != 1) throw py::value_error(std::string(what) + " must be 3 numbers");
    return v[0];
}

uint32_t classFlags(py::handle obj)
{
    std::vector<std::string> names;
    if (py::isinstance<py::str>(obj))
        names.push_back(obj.cast<std::string>());
    else
        names = obj.cast<std::vector<std::string>>();
    uint32_t f = 0;
    for (const auto& n : names) {
        if (n == "root")
            f |= SelectRoot;
        else if (n == "external")
            f |= SelectExternal;
        else if (n == "internal")
            f |= SelectInternal;
        else if (n == "tip")
            f |= SelectTip;
        else
            throw py::value_error("classes must be 'root', 'external', 'internal' or 'tip', not '" +
                                  n + "'");
    }
    return f;
}

SelectQuery query(py::object ids, py::object layers, py::object groups, py::object sphere,
                  py::object box, py::object classes)
{
    SelectQuery q;
    if (!ids.is_none()) q.ids = toIndexList(ids, "ids");
    if (!layers.is_none()) q.layers = toIndexList(layers, "layers");
    if (!groups.is_none()) {
        if (py::isinstance<py::str>(groups))
            q.groups = {groups.cast<std::string>()};
        else
            q.groups = groups.cast<std::vector<std::string>>();
    }
    if (!sphere.is_none()) {
        auto t = sphere.cast<py::tuple>();
        if (t.size() != 2) throw py::value_error("sphere must be (centre, radius)");
        q.sphere = SelectSphere{vec3(t[0], "sphere centre"), t[1].cast<double>()};
    }
    if (!box.is_none()) {
        auto t = box.cast<py::tuple>();
        if (t.size() != 2) throw py::value_error("box must be (lo, hi)");
        q.box = SelectBox{vec3(t[0], "box lo"), vec3(t[1], "box hi")};
    }
    if (!classes.is_none()) q.classes = classFlags(classes);
    return q;
}

Falloff falloffOf(const std::string& s)
{
    if (s == "smooth") return Falloff::Smooth;
    if (s == "blender") return Falloff::Blender;
    if (s == "linear") return Falloff::Linear;
    if (s == "sharp") return Falloff::Sharp;
    if (s == "constant") return Falloff::Constant;
    throw py::value_error("falloff must be 'smooth', 'blender', 'linear', 'sharp' or 'constant', "
                          "not '" +
                          s + "'");
}

std::optional<KeepOutOptions> keepOutOf(py::object distance, py::object gradient, double margin,
                                        double tolerance)
{
    if (distance.is_none()) return std::nullopt;
    KeepOutOptions k;
    k.sdf.distance = [distance](const Vec3& p) { return distance(p.x, p.y, p.z).cast<double>(); };
    if (!gradient.is_none())
        k.sdf.gradient = [gradient](const Vec3& p) {
            return vec3(gradient(p.x, p.y, p.z), "gradient");
        };
    k.margin = margin;
    k.tolerance = tolerance;
    return k;
}

py::dict transformDict(const TransformResult& r)
{
    py::dict d;
    d["moved"] = indexArray(r.moved);
    d["pushed"] = indexArray(r.pushed);
    d["iterations"] = r.solve.state.iterations;
    d["relative_error"] = r.solve.state.relativeError;
    return d;
}

const char* kTransformDoc =
    "radius: soft-selection radius (0: only the selection); falloff 'smooth' (1-x^2)^2 | "
    "'blender' 3t^2-2t^3, t=1-x | 'linear' | 'sharp' (1-x)^2 | 'constant', x = d / radius; "
    "affect_root: let the falloff move root vertices; connected: distance along the mesh's "
    "edges; mirror=(point, normal): apply the edit "
    "mirrored too (pairs end as exact reflections); relax: place the internal vertices again "
    "(selected internal vertices are held); tolerance: the solver's; keep_out=f(x, y, z) -> "
    "signed distance (negative inside), keep_out_gradient, margin, keep_out_tolerance: push "
    "non-root vertices out afterwards. Transactional. Returns {'moved', 'pushed', 'iterations', "
    "'relative_error'}.";

py::dict transform(PyMesh& s, py::object ids, const Transform& t, double radius,
                   const std::string& falloff, bool affectRoot, bool connected, py::object mirror,
                   bool relax, double tolerance, py::object keepOutFn, py::object keepOutGradient,
                   double margin, double keepOutTolerance, const char* what)
{
    WriteGuard g(s.busy, what);
    auto v = toIndexList(ids, "ids");
    TransformOptions o;
    o.soft.radius = radius;
    o.soft.curve = falloffOf(falloff);
    o.soft.affectRoot = affectRoot;
    o.soft.connected = connected;
    if (!mirror.is_none()) {
        auto tp = mirror.cast<py::tuple>();
        if (tp.size() != 2) throw py::value_error("mirror must be (point, normal)");
        o.mirror = Plane{vec3(tp[0], "mirror point"), vec3(tp[1], "mirror normal")};
    }
    o.relax = relax;
    o.solve.tolerance = tolerance;
    o.keepOut = keepOutOf(keepOutFn, keepOutGradient, margin, keepOutTolerance);
    return transformDict(editMesh(s, [&] {
        return transformVertices(s.mesh, {v.data(), v.size()}, t, o);
    }));
}

#define HM_TRANSFORM_ARGS                                                                          \
    py::kw_only(), py::arg("radius") = 0.0, py::arg("falloff") = "smooth",                         \
                   py::arg("affect_root") = false, py::arg("connected") = false,                   \
                   py::arg("mirror") = py::none(), py::arg("relax") = true,                        \
                   py::arg("tolerance") = 1e-8, py::arg("keep_out") = py::none(),                  \
                   py::arg("keep_out_gradient") = py::none(), py::arg("margin") = 0.0,             \
                   py::arg("keep_out_tolerance") = 1e-6

void defineSelections(MeshClass& mesh)
{
    const char* doc = "Ascending ids matching every criterion given: ids, layers, groups (names), "
                      "sphere=(centre, radius), box=(lo, hi), classes ('root', 'external', "
                      "'internal', 'tip' or a list; faces: 'root' or 'tip'). docs/modeling.md.";
    mesh.def(
            "select_vertices",
            [](PyMesh& s, py::object ids, py::object layers, py::object groups, py::object sphere,
               py::object box, py::object classes) {
                ReadGuard g(s.busy, "HairMesh.select_vertices");
                return indexArray(
                    selectVertices(s.mesh, query(ids, layers, groups, sphere, box, classes)));
            },
            py::kw_only(), py::arg("ids") = py::none(), py::arg("layers") = py::none(),
            py::arg("groups") = py::none(), py::arg("sphere") = py::none(),
            py::arg("box") = py::none(), py::arg("classes") = py::none(), doc)
        .def(
            "select_faces",
            [](PyMesh& s, py::object ids, py::object layers, py::object groups, py::object sphere,
               py::object box, py::object classes) {
                ReadGuard g(s.busy, "HairMesh.select_faces");
                return indexArray(
                    selectFaces(s.mesh, query(ids, layers, groups, sphere, box, classes)));
            },
            py::kw_only(), py::arg("ids") = py::none(), py::arg("layers") = py::none(),
            py::arg("groups") = py::none(), py::arg("sphere") = py::none(),
            py::arg("box") = py::none(), py::arg("classes") = py::none(), doc)
        .def(
            "grow_vertex_selection",
            [](PyMesh& s, py::object ids, int steps) {
                ReadGuard g(s.busy, "HairMesh.grow_vertex_selection");
                auto v = toIndexList(ids, "ids");
                return indexArray(growVertexSelection(s.mesh, {v.data(), v.size()}, steps));
            },
            py::arg("ids"), py::arg("steps") = 1,
            "Grow by steps rings of neighbours along the mesh's edges (face edges and each "
            "vertex with its parent); negative steps shrink.")
        .def(
            "grow_face_selection",
            [](PyMesh& s, py::object ids, int steps) {
                ReadGuard g(s.busy, "HairMesh.grow_face_selection");
                auto v = toIndexList(ids, "ids");
                return indexArray(growFaceSelection(s.mesh, {v.data(), v.size()}, steps));
            },
            py::arg("ids"), py::arg("steps") = 1,
            "Grow by steps rings of neighbours (faces of one layer sharing a vertex, consecutive "
            "faces of a bundle); negative steps shrink.")
        .def(
            "face_vertices",
            [](PyMesh& s, py::object faces) {
                ReadGuard g(s.busy, "HairMesh.face_vertices");
                auto f = toIndexList(faces, "faces");
                return indexArray(faceVertices(s.mesh, {f.data(), f.size()}));
            },
            py::arg("faces"), "The corners of the faces, ascending without repeats.")
        .def(
            "soft_weights",
            [](PyMesh& s, py::object ids, double radius, const std::string& falloff,
               bool affectRoot, bool connected) {
                ReadGuard g(s.busy, "HairMesh.soft_weights");
                auto v = toIndexList(ids, "ids");
                SoftSelection soft{radius, falloffOf(falloff), affectRoot, connected};
                auto w = softWeights(s.mesh, {v.data(), v.size()}, soft);
                return copyArray(w.data(), w.size());
            },
            py::arg("ids"), py::arg("radius"), py::arg("falloff") = "smooth",
            py::arg("affect_root") = false, py::arg("connected") = false,
            "Per vertex the soft-selection weight: 1 on the selection, the falloff of the "
            "distance to the nearest selected vertex within radius, 0 beyond.")
        .def(
            "mirror_vertices",
            [](PyMesh& s, py::object point, py::object normal, double tolerance) {
                ReadGuard g(s.busy, "HairMesh.mirror_vertices");
                return indexArray(mirrorVertices(
                    s.mesh, Plane{vec3(point, "point"), vec3(normal, "normal")}, tolerance));
            },
            py::arg("point"), py::arg("normal"), py::arg("tolerance") = 1e-9,
            "Per vertex its mirror image across the plane (same layer, within tolerance), -1 "
            "when none.");
}

void defineTransforms(MeshClass& mesh)
{
    mesh.def(
            "move_vertices",
            [](PyMesh& s, py::object ids, py::object offset, double radius,
               const std::string& falloff, bool affectRoot, bool connected, py::object mirror,
               bool relax, double tolerance, py::object ko, py::object kg, double margin,
               double kt) {
                Transform t;
                t.translation = vec3(offset, "offset");
                return transform(s, ids, t, radius, falloff, affectRoot, connected, mirror, relax,
                                 tolerance, ko, kg, margin, kt, "HairMesh.move_vertices");
            },
            py::arg("ids"), py::arg("offset"), HM_TRANSFORM_ARGS,
            (std::string("Move the vertices by offset. ") + kTransformDoc).c_str())
        .def(
            "rotate_vertices",
            [](PyMesh& s, py::object ids, py::object axis, double angle, py::object pivot,
               double radius, const std::string& falloff, bool affectRoot, bool connected,
               py::object mirror, bool relax, double tolerance, py::object ko, py::object kg,
               double margin, double kt) {
                Transform t;
                t.axis = vec3(axis, "axis");
                t.angle = angle;
                auto v = toIndexList(ids, "ids");
                t.pivot = pivot.is_none() ? selectionCentroid(s.mesh, {v.data(), v.size()})
                                          : vec3(pivot, "pivot");
                return transform(s, ids, t, radius, falloff, affectRoot, connected, mirror, relax,
                                 tolerance, ko, kg, margin, kt, "HairMesh.rotate_vertices");
            },
            py::arg("ids"), py::arg("axis"), py::arg("angle"), py::arg("pivot") = py::none(),
            HM_TRANSFORM_ARGS,
            (std::string("Rotate the vertices by angle (radians) about axis through pivot "
                         "(default: their centroid). ") +
             kTransformDoc)
                .c_str())
        .def(
            "scale_vertices",
            [](PyMesh& s, py::object ids, py::object factor, py::object pivot, double radius,
               const std::string& falloff, bool affectRoot, bool connected, py::object mirror,
               bool relax, double tolerance, py::object ko, py::object kg, double margin,
               double kt) {
                Transform t;
                t.scale = py::isinstance<py::float_>(factor) || py::isinstance<py::int_>(factor)
                              ? Vec3(factor.cast<double>())
                              : vec3(factor, "factor");
                auto v = toIndexList(ids, "ids");
                t.pivot = pivot.is_none() ? selectionCentroid(s.mesh, {v.data(), v.size()})
                                          : vec3(pivot, "pivot");
                return transform(s, ids, t, radius, falloff, affectRoot, connected, mirror, relax,
                                 tolerance, ko, kg, margin, kt, "HairMesh.scale_vertices");
            },
            py::arg("ids"), py::arg("factor"), py::arg("pivot") = py::none(), HM_TRANSFORM_ARGS,
            (std::string("Scale the vertices by factor (a number or 3) about pivot (default: "
                         "their centroid). ") +
             kTransformDoc)
                .c_str())
        .def(
            "keep_out",
            [](PyMesh& s, py::object distance, py::object gradient, double margin,
               double tolerance) {
                WriteGuard g(s.busy, "HairMesh.keep_out");
                auto k = keepOutOf(distance, gradient, margin, tolerance);
                if (!k) throw py::value_error("keep_out needs a distance function");
                return indexArray(editMesh(s, [&] { return keepOut(s.mesh, *k); }));
            },
            py::arg("distance"), py::kw_only(), py::arg("gradient") = py::none(),
            py::arg("margin") = 0.0, py::arg("tolerance") = 1e-6,
            "Push every non-root vertex with distance(x, y, z) < margin out along the gradient "
            "(central differences unless gradient(x, y, z) is given), re-placing the internal "
            "vertices. Returns the vertices moved. Transactional.")
        .def(
            "extrude_along_path",
            [](PyMesh& s, py::object faces, py::object path, int layers, bool smooth, bool anchor,
               double twist, double scaleEnd, double taper, bool relax, py::object keepOutFn,
               double margin) {
                auto f = toIndexList(faces, "faces");
                PathExtrudeOptions o;
                o.path = toVec3List(path, "path");
                o.layers = layers;
                o.smooth = smooth;
                o.anchor = anchor;
                o.twist = twist;
                o.scaleEnd = scaleEnd;
                o.taper = taper;
                o.relax = relax;
                o.keepOut = keepOutOf(keepOutFn, py::none(), margin, 1e-6);
                if (o.keepOut) {
                    // The callback runs Python: keep the GIL.
                    WriteGuard g(s.busy, "HairMesh.extrude_along_path");
                    return editMesh(s, [&] {
                        return extrudeAlongPath(s.mesh, {f.data(), f.size()}, o);
                    });
                }
                return topologyEdit(s, "HairMesh.extrude_along_path", [&] {
                    return extrudeAlongPath(s.mesh, {f.data(), f.size()}, o);
                });
            },
            py::arg("faces"), py::arg("path"), py::kw_only(), py::arg("layers") = 0,
            py::arg("smooth") = true, py::arg("anchor") = true, py::arg("twist") = 0.0,
            py::arg("scale_end") = 1.0, py::arg("taper") = 1.0, py::arg("relax") = true,
            py::arg("keep_out") = py::none(), py::arg("margin") = 0.0,
            "Extrude tip faces along a path ((n, 3) points) for buns, knots and braids: layer k "
            "is the cross-section carried by a rotation-minimising frame to the path's sample k, "
            "twisted (radians, start to end) and scaled (1 + (scale_end - 1) t^taper). Returns "
            "an EditResult.")
        .def(
            "orient_scalp",
            [](PyMesh& s, const std::string& mode, bool fix, py::object inside) {
                OrientOptions o;
                if (mode == "keep")
                    o.mode = OrientMode::Keep;
                else if (mode != "outward")
                    throw py::value_error("mode must be 'outward' or 'keep', not '" + mode + "'");
                if (!inside.is_none()) o.inside = vec3(inside, "inside");
                OrientReport r;
                if (fix)
                    r = topologyEdit(s, "HairMesh.orient_scalp",
                                     [&] { return orientScalp(s.mesh, o); });
                else
                    r = checkScalpOrientation(s.mesh, o);
                py::dict d;
                d["components"] = r.components;
                d["flipped_winding"] = indexArray(r.flippedWinding);
                d["flipped_outward"] = indexArray(r.flippedOutward);
                d["inward_components"] = r.inwardComponents;
                d["flat_components"] = r.flatComponents;
                d["orientable"] = r.orientable;
                d["warnings"] = r.warnings;
                return d;
            },
            py::arg("mode") = "outward", py::kw_only(), py::arg("fix") = true,
            py::arg("inside") = py::none(),
            "Scalp checks: root faces wound against their neighbours are flipped (the winding "
            "most faces have wins), then normals pointing into the mesh's own volume (or toward "
            "inside=) are flipped ('outward') or reported ('keep'). fix=False only reports. "
            "Returns a dict with the flipped bundles and one-line warnings.")
        .def(
            "scalp_size_cm",
            [](PyMesh& s) {
                ReadGuard g(s.busy, "HairMesh.scalp_size_cm");
                return scalpSizeCentimetres(s.mesh);
            },
            "The root layer's bounding-box diagonal in centimetres.")
        .def(
            "scalp_size_warning",
            [](PyMesh& s) {
                ReadGuard g(s.busy, "HairMesh.scalp_size_warning");
                return scalpSizeWarning(s.mesh);
            },
            "A warning when the root layer's size does not fit the units ('' when it fits).");
}

} // namespace

void exportModeling(py::module_& m)
{
    MeshClass mesh = py::reinterpret_borrow<MeshClass>(m.attr("HairMesh"));
    defineSelections(mesh);
    defineTransforms(mesh);
    m.def(
        "falloff_weight",
        [](const std::string& curve, double d, double r) {
            return falloffWeight(falloffOf(curve), d, r);
        },
        py::arg("curve"), py::arg("distance"), py::arg("radius"),
        "The soft-selection weight of a falloff curve at distance for radius.");
    m.def(
        "default_length",
        [](const std::string& units, double cm) { return defaultLength(parseUnits(units), cm); },
        py::arg("units"), py::arg("centimetres"),
        "A default given in centimetres in the units ('none' reads as centimetres).");
    m.def(
        "rotation_minimising_frames",
        [](py::object points, py::object firstNormal) {
            auto p = toVec3List(points, "points");
            CurveFrames f = rotationMinimisingFrames(
                {p.data(), p.size()},
                firstNormal.is_none() ? Vec3(0.0) : vec3(firstNormal, "first_normal"));
            auto arr = [](const std::vector<Vec3>& v) {
                py::array_t<double> a({py::ssize_t(v.size()), py::ssize_t(3)});
                if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(Vec3));
                return a;
            };
            return py::make_tuple(arr(f.tangents), arr(f.normals),
                                  copyArray(f.arcLength.data(), f.arcLength.size()));
        },
        py::arg("points"), py::arg("first_normal") = py::none(),
        "Tangents, normals (double reflection, Wang et al. 2008) and arc lengths of a "
        "polyline.");
}

} // namespace python
} // namespace hairmesh

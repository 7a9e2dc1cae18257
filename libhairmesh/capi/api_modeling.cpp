// SPDX-License-Identifier: Apache-2.0
// C API: the modeler's tools and scalp checks (select.hpp, modeling.hpp, scalp.hpp).
#include "capi/handles.hpp"

#include <hairmesh/modeling.hpp>
#include <hairmesh/scalp.hpp>
#include <hairmesh/select.hpp>

#include <cstddef>

using namespace hairmesh;
using namespace hairmesh::capi;

namespace {

Vec3 vec(const double* p)
{
    return {p[0], p[1], p[2]};
}

SelectQuery selectQuery(const HMSelectArguments* a, const char* what)
{
    SelectQuery q;
    if (!a) return q;
    needArguments(a, sizeof(HMSelectArguments), what);
    if (a->useIds) {
        needIds(a->ids, a->idCount, what);
        q.ids = std::vector<int32_t>(a->ids, a->ids + a->idCount);
    }
    if (a->useLayers) {
        needIds(a->layers, a->layerCount, what);
        q.layers = std::vector<int32_t>(a->layers, a->layers + a->layerCount);
    }
    needIds(a->groups, a->groupCount, what);
    for (std::size_t i = 0; i < a->groupCount; ++i) {
        needString(a->groups[i], what);
        q.groups.push_back(a->groups[i]);
    }
    if (a->useSphere) q.sphere = SelectSphere{vec(a->sphereCentre), a->sphereRadius};
    if (a->useBox) q.box = SelectBox{vec(a->boxLo), vec(a->boxHi)};
    q.classes = a->classes;
    return q;
}

Falloff falloff(int f, const char* what)
{
    if (f < HM_FALLOFF_SMOOTH || f > HM_FALLOFF_CONSTANT)
        fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), ": unknown falloff ", f);
    return Falloff(f);
}

DistanceField signedDistance(HMSignedDistanceFunction f, void* user)
{
    DistanceField s;
    s.distance = [f, user](const Vec3& p) {
        const double x[3] = {p.x, p.y, p.z};
        double g[3] = {0.0, 0.0, 0.0};
        return f(user, x, g);
    };
    s.gradient = [f, user](const Vec3& p) {
        const double x[3] = {p.x, p.y, p.z};
        double g[3] = {0.0, 0.0, 0.0};
        f(user, x, g);
        return Vec3(g[0], g[1], g[2]);
    };
    return s;
}

template <typename F>
HMError selection(HMMesh mesh, int32_t* out, std::size_t capacity, std::size_t* count,
                  const char* what, F&& select)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, what);
    HM_SET_CONTEXT(m->context);
    needOutBuffer(out, capacity, count, what, "out");
    copyOut(select(m->mesh), out, capacity, count);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

} // namespace

extern "C" {

HM_API HMError hmSelectMeshVertices(HMMesh mesh, const HMSelectArguments* args, int32_t* out,
                                    size_t capacity, size_t* count)
{
    return selection(mesh, out, capacity, count, "hmSelectMeshVertices", [&](HairMesh& m) {
        return selectVertices(m, selectQuery(args, "hmSelectMeshVertices: args"));
    });
}

HM_API HMError hmSelectMeshFaces(HMMesh mesh, const HMSelectArguments* args, int32_t* out,
                                 size_t capacity, size_t* count)
{
    return selection(mesh, out, capacity, count, "hmSelectMeshFaces", [&](HairMesh& m) {
        return selectFaces(m, selectQuery(args, "hmSelectMeshFaces: args"));
    });
}

HM_API HMError hmGrowMeshVertexSelection(HMMesh mesh, const int32_t* ids, size_t idCount,
                                         int32_t steps, int32_t* out, size_t capacity,
                                         size_t* count)
{
    return selection(mesh, out, capacity, count, "hmGrowMeshVertexSelection", [&](HairMesh& m) {
        needIds(ids, idCount, "hmGrowMeshVertexSelection: ids");
        return growVertexSelection(m, {ids, idCount}, steps);
    });
}

HM_API HMError hmGrowMeshFaceSelection(HMMesh mesh, const int32_t* ids, size_t idCount,
                                       int32_t steps, int32_t* out, size_t capacity, size_t* count)
{
    return selection(mesh, out, capacity, count, "hmGrowMeshFaceSelection", [&](HairMesh& m) {
        needIds(ids, idCount, "hmGrowMeshFaceSelection: ids");
        return growFaceSelection(m, {ids, idCount}, steps);
    });
}

HM_API HMError hmTransformMeshVertices(HMMesh mesh, const int32_t* ids, size_t idCount,
                                       const HMTransformArguments* a, size_t* movedCount,
                                       size_t* pushedCount)
{
    HM_CATCH_BEGIN
    const char* what = "hmTransformMeshVertices";
    Use<HMMeshTy> m(mesh, what);
    HM_SET_CONTEXT(m->context);
    needIds(ids, idCount, "hmTransformMeshVertices: ids");
    needPointer(a, "hmTransformMeshVertices: args");
    needArguments(a, sizeof(HMTransformArguments), "hmTransformMeshVertices: args");
    Transform t;
    t.translation = vec(a->translation);
    t.pivot = vec(a->pivot);
    t.axis = vec(a->axis);
    t.angle = a->angle;
    t.scale = vec(a->scale);
    TransformOptions o;
    o.soft.radius = a->softRadius;
    o.soft.curve = falloff(enumValue(a->falloff), what);
    o.soft.affectRoot = a->affectRoot != 0;
    o.soft.connected = a->connected != 0;
    if (a->mirror) o.mirror = Plane{vec(a->mirrorPoint), vec(a->mirrorNormal)};
    o.mirrorTolerance = a->mirrorTolerance;
    o.relax = a->relax != 0;
    if (!std::isfinite(a->solveTolerance) || a->solveTolerance < 0 || a->solveMaxIterations < 0)
        fail(HM_ERROR_INVALID_ARGUMENT, "hmTransformMeshVertices: solveTolerance and "
                                        "solveMaxIterations must be >= 0");
    o.solve.tolerance = a->solveTolerance;
    o.solve.maxIterations = a->solveMaxIterations;
    if (a->keepOut) {
        KeepOutOptions k;
        k.sdf = signedDistance(a->keepOut, a->keepOutUserData);
        k.margin = a->keepOutMargin;
        k.tolerance = a->keepOutTolerance;
        o.keepOut = k;
    }
    const TransformResult r = transformVertices(m->mesh, {ids, idCount}, t, o);
    if (movedCount) *movedCount = r.moved.size();
    if (pushedCount) *pushedCount = r.pushed.size();
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmKeepMeshOut(HMMesh mesh, HMSignedDistanceFunction distance, void* userData,
                             double margin, double tolerance, size_t* pushedCount)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmKeepMeshOut: mesh");
    HM_SET_CONTEXT(m->context);
    needPointer(reinterpret_cast<const void*>(distance), "hmKeepMeshOut: distance");
    KeepOutOptions k;
    k.sdf = signedDistance(distance, userData);
    k.margin = margin;
    k.tolerance = tolerance;
    const auto pushed = keepOut(m->mesh, k);
    if (pushedCount) *pushedCount = pushed.size();
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetMeshSoftWeights(HMMesh mesh, const int32_t* ids, size_t idCount, double radius,
                                    HMFalloff curve, double* weights, size_t capacity)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGetMeshSoftWeights: mesh");
    HM_SET_CONTEXT(m->context);
    needIds(ids, idCount, "hmGetMeshSoftWeights: ids");
    if (capacity < m->mesh.vertexCount() || !weights)
        fail(HM_ERROR_INVALID_ARGUMENT, "hmGetMeshSoftWeights: weights needs room for ",
             m->mesh.vertexCount(), " values");
    SoftSelection s;
    s.radius = radius;
    s.curve = falloff(enumValue(curve), "hmGetMeshSoftWeights");
    const auto w = softWeights(m->mesh, {ids, idCount}, s);
    std::copy(w.begin(), w.end(), weights);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmExtrudeMeshAlongPath(HMMesh mesh, const int32_t* tipFaces, size_t faceCount,
                                      const HMPathExtrudeArguments* a, HMEditResult* result)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmExtrudeMeshAlongPath: mesh");
    HM_SET_CONTEXT(m->context);
    if (result) *result = nullptr;
    needIds(tipFaces, faceCount, "hmExtrudeMeshAlongPath: tipFaces");
    needPointer(a, "hmExtrudeMeshAlongPath: args");
    needArguments(a, sizeof(HMPathExtrudeArguments), "hmExtrudeMeshAlongPath: args");
    if (a->pointCount > (std::size_t(1) << 24))
        fail(HM_ERROR_INVALID_ARGUMENT, "hmExtrudeMeshAlongPath: pointCount ", a->pointCount,
             " is too large");
    if (a->pointCount) needPointer(a->path, "hmExtrudeMeshAlongPath: path");
    PathExtrudeOptions o;
    for (std::size_t i = 0; i < a->pointCount; ++i)
        o.path.push_back(vec(a->path + 3 * i));
    o.layers = a->layers;
    o.smooth = a->smooth != 0;
    o.anchor = a->anchor != 0;
    o.twist = a->twist;
    o.scaleEnd = a->scaleEnd;
    o.taper = a->taper;
    o.relax = a->relax != 0;
    if (a->keepOut) {
        KeepOutOptions k;
        k.sdf = signedDistance(a->keepOut, a->keepOutUserData);
        k.margin = a->keepOutMargin;
        o.keepOut = k;
    }
    EditResult r = extrudeAlongPath(m->mesh, {tipFaces, faceCount}, o);
    publishEdit(m->context, std::move(r), result);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmOrientMeshScalp(HMMesh mesh, HMOrientMode mode, int fix, HMOrientReport* report)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmOrientMeshScalp: mesh");
    HM_SET_CONTEXT(m->context);
    const int md = enumValue(mode);
    if (md != HM_ORIENT_OUTWARD && md != HM_ORIENT_KEEP)
        fail(HM_ERROR_INVALID_ARGUMENT, "hmOrientMeshScalp: unknown mode ", md);
    if (report) needArguments(report, sizeof(HMOrientReport), "hmOrientMeshScalp: report");
    OrientOptions o;
    o.mode = OrientMode(md);
    const OrientReport r = fix ? orientScalp(m->mesh, o) : checkScalpOrientation(m->mesh, o);
    if (report) {
        report->components = r.components;
        report->flippedWinding = r.flippedWinding.size();
        report->flippedOutward = r.flippedOutward.size();
        report->inwardComponents = r.inwardComponents;
        report->flatComponents = r.flatComponents;
        report->orientable = r.orientable ? 1 : 0;
    }
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetDefaultLength(HMUnits units, double centimetres, double* length)
{
    HM_CATCH_BEGIN
    needPointer(length, "hmGetDefaultLength: length");
    const int u = enumValue(units);
    if (u < HM_UNITS_NONE || u > HM_UNITS_INCHES)
        fail(HM_ERROR_INVALID_ARGUMENT, "hmGetDefaultLength: unknown units ", u);
    *length = defaultLength(Units(u), centimetres);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetMeshScalpSize(HMMesh mesh, double* centimetres)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGetMeshScalpSize: mesh");
    HM_SET_CONTEXT(m->context);
    needPointer(centimetres, "hmGetMeshScalpSize: centimetres");
    *centimetres = scalpSizeCentimetres(m->mesh);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

} // extern "C"

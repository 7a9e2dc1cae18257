// SPDX-License-Identifier: Apache-2.0
// C API: meshes (construction, files, queries, validation, classification) and Face Extrude.
#include "capi/handles.hpp"

#include <cmath>
#include <cstddef>
#include <cstring>

using namespace hairmesh;
using namespace hairmesh::capi;

namespace {

// Counts above this are refused before any allocation (ids are int32 in the C++ core).
constexpr std::size_t kMaxElements = std::size_t(INT32_MAX);

void needCount(std::size_t n, const char* what)
{
    if (n > kMaxElements)
        fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), " ", n, " is too large");
}

void needArray(const void* p, std::size_t n, const char* what)
{
    needCount(n, what);
    if (n && !p)
        fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), " is NULL with a count of ", n);
}

std::vector<Vec3> readPositions(const double* p, std::size_t n, std::size_t stride,
                                const char* what)
{
    needArray(p, n, what);
    if (stride == 0) stride = 3 * sizeof(double);
    if (stride < 3 * sizeof(double) || stride > 4096)
        fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), ": stride ", stride,
             " is not plausible");
    std::vector<Vec3> out(n);
    for (std::size_t i = 0; i < n; ++i) {
        double xyz[3];
        std::memcpy(xyz, reinterpret_cast<const char*>(p) + i * stride, sizeof(xyz));
        if (!finite3(xyz))
            fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), ": position ", i, " is not finite");
        // validate()'s bound (strands are float): refused here so no call makes a mesh that
        // the library's own readers refuse (the C API fuzz target found 2e307 accepted).
        if (std::abs(xyz[0]) > kMaxCoordinate || std::abs(xyz[1]) > kMaxCoordinate ||
            std::abs(xyz[2]) > kMaxCoordinate)
            fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), ": position ", i,
                 " has a coordinate beyond +-", kMaxCoordinate);
        out[i] = Vec3(xyz[0], xyz[1], xyz[2]);
    }
    return out;
}

HMMesh wrapMesh(HMContextTy* c, HairMesh m)
{
    return publish(std::make_unique<HMMeshTy>(c, std::move(m)));
}

void setBuffer(const void** data, size_t* count, size_t* stride, const void* d, std::size_t n,
               std::size_t s)
{
    *data = n ? d : nullptr;
    *count = n;
    if (stride) *stride = s;
}

ExtrudeOptions extrudeOptions(const HMExtrudeArguments* args)
{
    ExtrudeOptions o;
    if (!args) return o;
    needArguments(args, sizeof(HMExtrudeArguments), "extrude: args");
    switch (enumValue(args->mode)) {
    case HM_EXTRUDE_MODE_NORMAL:
        o.mode = ExtrudeOptions::Mode::Normal;
        break;
    case HM_EXTRUDE_MODE_TRANSLATE:
        o.mode = ExtrudeOptions::Mode::Translate;
        break;
    case HM_EXTRUDE_MODE_EXPLICIT:
        o.mode = ExtrudeOptions::Mode::Explicit;
        break;
    default:
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("extrude: unknown mode "),
             enumValue(args->mode));
    }
    if (!std::isfinite(args->distance))
        fail(HM_ERROR_INVALID_ARGUMENT, "extrude: distance is not finite");
    if (!finite3(args->translation))
        fail(HM_ERROR_INVALID_ARGUMENT, "extrude: translation is not finite");
    o.distance = args->distance;
    o.translation = Vec3(args->translation[0], args->translation[1], args->translation[2]);
    if (o.mode == ExtrudeOptions::Mode::Explicit)
        o.positions = readPositions(args->positions, args->positionCount, 0, "extrude: positions");
    o.connectToExisting = args->connectToExisting != 0;
    return o;
}

} // namespace

extern "C" {

HM_API HMMesh hmNewMesh(HMContext context, const HMMeshDescriptor* d)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmNewMesh: context");
    HM_SET_CONTEXT(c.get());
    if (!d) return wrapMesh(c.get(), HairMesh());
    needArguments(d, sizeof(HMMeshDescriptor), "hmNewMesh: descriptor");
    MeshDescriptor desc;
    desc.positions =
        readPositions(d->positions, d->vertexCount, d->positionStride, "hmNewMesh: positions");
    needArray(d->parents, d->vertexCount, "hmNewMesh: parents");
    needArray(d->bundleArity, d->bundleCount, "hmNewMesh: bundleArity");
    needArray(d->bundleTip, d->bundleCount, "hmNewMesh: bundleTip");
    needArray(d->corners, d->cornerCount, "hmNewMesh: corners");
    desc.parents.assign(d->parents, d->parents + d->vertexCount);
    desc.bundleArity.assign(d->bundleArity, d->bundleArity + d->bundleCount);
    desc.bundleTip.assign(d->bundleTip, d->bundleTip + d->bundleCount);
    desc.corners.assign(d->corners, d->corners + d->cornerCount);
    return wrapMesh(c.get(), HairMesh::fromDescriptor(desc));
    HM_CATCH_END
    return nullptr;
}

HM_API HMMesh hmNewMeshFromPolygons(HMContext context, const double* positions, size_t vertexCount,
                                    const int32_t* faceSizes, size_t faceCount,
                                    const int32_t* faceIndices, size_t indexCount)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmNewMeshFromPolygons: context");
    HM_SET_CONTEXT(c.get());
    auto p = readPositions(positions, vertexCount, 0, "hmNewMeshFromPolygons: positions");
    needArray(faceSizes, faceCount, "hmNewMeshFromPolygons: faceSizes");
    needArray(faceIndices, indexCount, "hmNewMeshFromPolygons: faceIndices");
    std::size_t total = 0;
    for (std::size_t i = 0; i < faceCount; ++i) {
        if (faceSizes[i] < 3)
            fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmNewMeshFromPolygons: face "), i, " has ",
                 faceSizes[i], " corners (at least 3 needed)");
        total += std::size_t(faceSizes[i]);
    }
    if (total != indexCount)
        fail(HM_ERROR_INVALID_ARGUMENT,
             std::string("hmNewMeshFromPolygons: the face sizes add up to "), total,
             " indices, indexCount is ", indexCount);
    for (std::size_t i = 0; i < indexCount; ++i)
        if (faceIndices[i] < 0 || std::size_t(faceIndices[i]) >= vertexCount)
            fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmNewMeshFromPolygons: index "),
                 faceIndices[i], " (entry ", i, ") is not a vertex");
    return wrapMesh(c.get(), HairMesh::fromPolygons({p.data(), p.size()}, {faceSizes, faceCount},
                                                    {faceIndices, indexCount}));
    HM_CATCH_END
    return nullptr;
}

HM_API HMMesh hmReadMeshObj(HMContext context, const char* path, const HMObjArguments* args)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmReadMeshObj: context");
    HM_SET_CONTEXT(c.get());
    needString(path, "hmReadMeshObj: path");
    ObjOptions o;
    if (args) {
        // The struct grew (units): callers built against the shorter one stay valid.
        needArguments(args, offsetof(HMObjArguments, units), "hmReadMeshObj: args");
        if (args->byteSize >= offsetof(HMObjArguments, units) + sizeof(HMUnits)) {
            const int units = enumValue(args->units);
            if (units < HM_UNITS_NONE || units > HM_UNITS_INCHES)
                fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmReadMeshObj: unknown units "),
                     units);
            o.units = Units(units);
        }
        if (args->groupCount > 65536)
            fail(HM_ERROR_INVALID_ARGUMENT, "hmReadMeshObj: groupCount is absurd");
        needArray(args->groups, args->groupCount, "hmReadMeshObj: groups");
        for (std::size_t i = 0; i < args->groupCount; ++i) {
            if (!args->groups[i])
                fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmReadMeshObj: group "), i,
                     " is NULL");
            o.groups.emplace_back(args->groups[i]);
        }
    }
    return wrapMesh(c.get(), readObj(path, o, c->readLimits()));
    HM_CATCH_END
    return nullptr;
}

HM_API HMMesh hmLoadMesh(HMContext context, const char* path)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmLoadMesh: context");
    HM_SET_CONTEXT(c.get());
    needString(path, "hmLoadMesh: path");
    return wrapMesh(c.get(), loadMesh(path, c->readLimits()));
    HM_CATCH_END
    return nullptr;
}

HM_API HMError hmSaveMesh(HMMesh mesh, const char* path)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmSaveMesh: mesh");
    HM_SET_CONTEXT(m->context);
    needString(path, "hmSaveMesh: path");
    saveMesh(m->mesh, path);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmWriteMeshLayeredObj(HMMesh mesh, const char* path, uint32_t flags,
                                     HMProgressFunction progress, void* progressUserData)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmWriteMeshLayeredObj: mesh");
    HM_SET_CONTEXT(m->context);
    needString(path, "hmWriteMeshLayeredObj: path");
    if (flags & ~uint32_t(HM_LAYERED_OBJ_FLAG_OUTER))
        fail(HM_ERROR_INVALID_ARGUMENT, "hmWriteMeshLayeredObj: unknown flags ", flags);
    LayeredObjOptions o;
    o.outer = (flags & HM_LAYERED_OBJ_FLAG_OUTER) != 0;
    o.progress = progressFn(progress, progressUserData);
    writeLayeredObj(m->mesh, path, o);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMMesh hmReadMeshLayeredObj(HMContext context, const char* path)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmReadMeshLayeredObj: context");
    HM_SET_CONTEXT(c.get());
    needString(path, "hmReadMeshLayeredObj: path");
    return wrapMesh(c.get(), readLayeredObj(path));
    HM_CATCH_END
    return nullptr;
}

HM_API HMMesh hmCopyMesh(HMMesh mesh)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmCopyMesh: mesh");
    HM_SET_CONTEXT(m->context);
    return wrapMesh(m->context, m->mesh);
    HM_CATCH_END
    return nullptr;
}

HM_API HMError hmRetainMesh(HMMesh mesh)
{
    HM_CATCH_BEGIN
    retain(mesh, Kind::Mesh, "hmRetainMesh: mesh");
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmReleaseMesh(HMMesh mesh)
{
    HM_CATCH_BEGIN
    release(mesh, Kind::Mesh, "hmReleaseMesh: mesh");
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetMeshInfo(HMMesh mesh, HMMeshInfo* info)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGetMeshInfo: mesh");
    HM_SET_CONTEXT(m->context);
    needArguments(info, sizeof(HMMeshInfo), "hmGetMeshInfo: info");
    const HairMesh& h = m->mesh;
    info->vertexCount = h.vertexCount();
    info->bundleCount = h.bundleCount();
    info->faceCount = h.faceCount();
    info->cornerCount = h.cornerCount();
    info->layerCount = h.layerCount();
    info->topologyRevision = h.topologyRevision();
    info->topologyHash = h.topologyHash();
    info->hash = h.hash();
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetMeshBuffer(HMMesh mesh, HMMeshBuffer buffer, const void** data, size_t* count,
                               size_t* stride)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGetMeshBuffer: mesh");
    HM_SET_CONTEXT(m->context);
    needPointer(data, "hmGetMeshBuffer: data");
    needPointer(count, "hmGetMeshBuffer: count");
    const HairMesh& hm = m->mesh;
    switch (enumValue(buffer)) {
    case HM_MESH_BUFFER_POSITIONS:
        setBuffer(data, count, stride, hm.positions().data(), hm.vertexCount(), sizeof(Vec3));
        break;
    case HM_MESH_BUFFER_PARENTS:
        setBuffer(data, count, stride, hm.vertexParents().data(), hm.vertexCount(),
                  sizeof(int32_t));
        break;
    case HM_MESH_BUFFER_LAYERS:
        setBuffer(data, count, stride, hm.vertexLayers().data(), hm.vertexCount(), sizeof(int32_t));
        break;
    case HM_MESH_BUFFER_BUNDLE_ARITY:
        setBuffer(data, count, stride, hm.bundleArities().data(), hm.bundleCount(),
                  sizeof(int32_t));
        break;
    case HM_MESH_BUFFER_BUNDLE_TIP:
        setBuffer(data, count, stride, hm.bundleTips().data(), hm.bundleCount(), sizeof(int32_t));
        break;
    case HM_MESH_BUFFER_CORNERS:
        setBuffer(data, count, stride, hm.corners().data(), hm.cornerCount(), sizeof(int32_t));
        break;
    case HM_MESH_BUFFER_FACE_OFFSETS:
        setBuffer(data, count, stride, hm.faceOffsets().data(), hm.faceOffsets().size(),
                  sizeof(int32_t));
        break;
    case HM_MESH_BUFFER_BUNDLE_GROUPS:
        setBuffer(data, count, stride, hm.bundleGroups().data(), hm.bundleGroups().size(),
                  sizeof(int32_t));
        break;
    case HM_MESH_BUFFER_CORNER_OFFSETS:
        setBuffer(data, count, stride, hm.cornerOffsets().data(), hm.cornerOffsets().size(),
                  sizeof(int64_t));
        break;
    default:
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmGetMeshBuffer: unknown buffer "),
             enumValue(buffer));
    }
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmSetMeshPositions(HMMesh mesh, size_t first, size_t count, const double* xyz,
                                  size_t stride)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmSetMeshPositions: mesh");
    HM_SET_CONTEXT(m->context);
    const std::size_t n = m->mesh.vertexCount();
    if (first > n || count > n - first)
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmSetMeshPositions: vertices "), first, " + ",
             count, " exceed the mesh's ", n);
    auto p = readPositions(xyz, count, stride, "hmSetMeshPositions: xyz");
    Span<Vec3> dst = m->mesh.positions();
    std::copy(p.begin(), p.end(), dst.begin() + first);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetMeshFace(HMMesh mesh, int32_t faceId, int32_t* bundle, int32_t* layer)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGetMeshFace: mesh");
    HM_SET_CONTEXT(m->context);
    FaceRef f = m->mesh.face(faceId);
    if (bundle) *bundle = f.bundle;
    if (layer) *layer = f.layer;
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetMeshFaceId(HMMesh mesh, int32_t bundle, int32_t layer, int32_t* faceId)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGetMeshFaceId: mesh");
    HM_SET_CONTEXT(m->context);
    needPointer(faceId, "hmGetMeshFaceId: faceId");
    *faceId = m->mesh.faceId(bundle, layer);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetMeshFaceCorners(HMMesh mesh, int32_t faceId, const int32_t** corners,
                                    size_t* count)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGetMeshFaceCorners: mesh");
    HM_SET_CONTEXT(m->context);
    needPointer(corners, "hmGetMeshFaceCorners: corners");
    needPointer(count, "hmGetMeshFaceCorners: count");
    Span<const int32_t> c = m->mesh.faceCorners(faceId);
    *corners = c.data();
    *count = c.size();
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmIsMeshTipFace(HMMesh mesh, int32_t faceId, int* isTip)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmIsMeshTipFace: mesh");
    HM_SET_CONTEXT(m->context);
    needPointer(isTip, "hmIsMeshTipFace: isTip");
    *isTip = m->mesh.isTipFace(faceId) ? 1 : 0;
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetMeshRootVertex(HMMesh mesh, int32_t vertex, int32_t* root)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGetMeshRootVertex: mesh");
    HM_SET_CONTEXT(m->context);
    needPointer(root, "hmGetMeshRootVertex: root");
    *root = m->mesh.rootVertex(vertex);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetMeshTipFaces(HMMesh mesh, int32_t* faces, size_t capacity, size_t* count)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGetMeshTipFaces: mesh");
    HM_SET_CONTEXT(m->context);
    needOutBuffer(faces, capacity, count, "hmGetMeshTipFaces", "faces");
    copyOut(m->mesh.tipFaces(), faces, capacity, count);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmValidateMesh(HMMesh mesh, size_t* violationCount)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmValidateMesh: mesh");
    HM_SET_CONTEXT(m->context);
    needPointer(violationCount, "hmValidateMesh: violationCount");
    m->violations = m->mesh.validate();
    *violationCount = m->violations.size();
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetMeshPositionsRevision(HMMesh mesh, uint64_t* revision)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGetMeshPositionsRevision: mesh");
    HM_SET_CONTEXT(m->context);
    needPointer(revision, "hmGetMeshPositionsRevision: revision");
    *revision = m->mesh.positionsRevision();
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmTagMeshPositionsChanged(HMMesh mesh)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmTagMeshPositionsChanged: mesh");
    HM_SET_CONTEXT(m->context);
    m->mesh.tagPositionsChanged();
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetMeshUnits(HMMesh mesh, HMUnits* units)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGetMeshUnits: mesh");
    HM_SET_CONTEXT(m->context);
    needPointer(units, "hmGetMeshUnits: units");
    *units = HMUnits(int(m->mesh.units()));
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmSetMeshUnits(HMMesh mesh, HMUnits units)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmSetMeshUnits: mesh");
    HM_SET_CONTEXT(m->context);
    const int value = enumValue(units);
    if (value < HM_UNITS_NONE || value > HM_UNITS_INCHES)
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmSetMeshUnits: unknown units "), value);
    m->mesh.setUnits(Units(value));
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetMeshGroupCount(HMMesh mesh, size_t* count)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGetMeshGroupCount: mesh");
    HM_SET_CONTEXT(m->context);
    needPointer(count, "hmGetMeshGroupCount: count");
    *count = m->mesh.groupNames().size();
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API const char* hmGetMeshGroupName(HMMesh mesh, size_t index)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGetMeshGroupName: mesh");
    HM_SET_CONTEXT(m->context);
    const std::vector<std::string>& names = m->mesh.groupNames();
    if (index >= names.size())
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmGetMeshGroupName: index "), index, " of ",
             names.size(), " groups");
    return names[index].c_str();
    HM_CATCH_END
    return nullptr;
}

HM_API HMError hmSetMeshGroups(HMMesh mesh, const char* const* names, size_t nameCount,
                               const int32_t* bundleGroups, size_t bundleCount)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmSetMeshGroups: mesh");
    HM_SET_CONTEXT(m->context);
    if (nameCount > 65536) fail(HM_ERROR_INVALID_ARGUMENT, "hmSetMeshGroups: nameCount is absurd");
    if (bundleCount != 0 && bundleCount != m->mesh.bundleCount())
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmSetMeshGroups: "), bundleCount,
             " bundle groups for ", m->mesh.bundleCount(), " bundles");
    needArray(names, nameCount, "hmSetMeshGroups: names");
    needArray(bundleGroups, bundleCount, "hmSetMeshGroups: bundleGroups");
    std::vector<std::string> n;
    for (std::size_t i = 0; i < nameCount; ++i) {
        if (!names[i])
            fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmSetMeshGroups: name "), i, " is NULL");
        n.emplace_back(names[i]);
    }
    std::vector<int32_t> ids(bundleGroups, bundleGroups + bundleCount);
    m->mesh.setGroups(std::move(n), std::move(ids));
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API const char* hmGetMeshViolation(HMMesh mesh, size_t index)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGetMeshViolation: mesh");
    HM_SET_CONTEXT(m->context);
    if (index >= m->violations.size())
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmGetMeshViolation: index "), index, " of ",
             m->violations.size(), " (call hmValidateMesh first)");
    return m->violations[index].c_str();
    HM_CATCH_END
    return nullptr;
}

HM_API HMError hmClassifyMeshVertices(HMMesh mesh, uint8_t* classes, size_t capacity)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmClassifyMeshVertices: mesh");
    HM_SET_CONTEXT(m->context);
    const std::size_t n = m->mesh.vertexCount();
    if (capacity < n)
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmClassifyMeshVertices: capacity "), capacity,
             " for ", n, " vertices");
    if (n && !classes) fail(HM_ERROR_INVALID_ARGUMENT, "hmClassifyMeshVertices: classes is NULL");
    auto c = m->mesh.classifyVertices();
    for (std::size_t i = 0; i < n; ++i)
        classes[i] = uint8_t(c[i]);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmRetainEditResult(HMEditResult result)
{
    HM_CATCH_BEGIN
    retain(result, Kind::EditResult, "hmRetainEditResult: result");
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmReleaseEditResult(HMEditResult result)
{
    HM_CATCH_BEGIN
    release(result, Kind::EditResult, "hmReleaseEditResult: result");
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetEditResultBuffer(HMEditResult result, HMEditBuffer buffer, const int32_t** data,
                                     size_t* count)
{
    HM_CATCH_BEGIN
    Use<HMEditResultTy> r(result, "hmGetEditResultBuffer: result");
    HM_SET_CONTEXT(r->context);
    needPointer(data, "hmGetEditResultBuffer: data");
    needPointer(count, "hmGetEditResultBuffer: count");
    const std::vector<int32_t>* v = nullptr;
    switch (enumValue(buffer)) {
    case HM_EDIT_BUFFER_VERTEX_MAP:
        v = &r->result.vertexMap;
        break;
    case HM_EDIT_BUFFER_FACE_MAP:
        v = &r->result.faceMap;
        break;
    case HM_EDIT_BUFFER_NEW_VERTICES:
        v = &r->result.newVertices;
        break;
    case HM_EDIT_BUFFER_NEW_FACES:
        v = &r->result.newFaces;
        break;
    case HM_EDIT_BUFFER_VERTEX_ORIGIN:
        v = &r->result.vertexOrigin;
        break;
    case HM_EDIT_BUFFER_FACE_ORIGIN:
        v = &r->result.faceOrigin;
        break;
    case HM_EDIT_BUFFER_BUNDLE_OFFSETS:
        v = &r->bundleOffsets;
        break;
    default:
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmGetEditResultBuffer: unknown buffer "),
             enumValue(buffer));
    }
    *data = v->empty() ? nullptr : v->data();
    *count = v->size();
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetEditResultRevision(HMEditResult result, uint64_t* topologyRevision)
{
    HM_CATCH_BEGIN
    Use<HMEditResultTy> r(result, "hmGetEditResultRevision: result");
    HM_SET_CONTEXT(r->context);
    needPointer(topologyRevision, "hmGetEditResultRevision: topologyRevision");
    *topologyRevision = r->result.topologyRevision;
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmExtrudeMeshFaces(HMMesh mesh, const int32_t* faces, size_t faceCount,
                                  const HMExtrudeArguments* args, HMEditResult* result)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmExtrudeMeshFaces: mesh");
    HM_SET_CONTEXT(m->context);
    needArray(faces, faceCount, "hmExtrudeMeshFaces: faces");
    if (result) *result = nullptr;
    ExtrudeOptions o = extrudeOptions(args);
    publishEdit(m->context, faceExtrude(m->mesh, {faces, faceCount}, o), result);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmExtrudeMeshTips(HMMesh mesh, const HMExtrudeArguments* args, HMEditResult* result)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmExtrudeMeshTips: mesh");
    HM_SET_CONTEXT(m->context);
    if (result) *result = nullptr;
    ExtrudeOptions o = extrudeOptions(args);
    std::vector<int32_t> tips = m->mesh.tipFaces();
    publishEdit(m->context, faceExtrude(m->mesh, {tips.data(), tips.size()}, o), result);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

} // extern "C"

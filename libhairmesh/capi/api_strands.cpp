// SPDX-License-Identifier: Apache-2.0
// C API: growing, re-synthesising, reading and viewing strands.
#include "capi/handles.hpp"

using namespace hairmesh;
using namespace hairmesh::capi;

namespace {

HMStrands wrapStrands(HMContextTy* c, Strands s)
{
    return publish(std::make_unique<HMStrandsTy>(c, std::move(s)));
}

template <typename T>
void setBuffer(const void** data, size_t* count, size_t* stride, const Buffer<T>& v,
               std::size_t n, std::size_t s)
{
    *data = n ? static_cast<const void*>(v.data()) : nullptr;
    *count = n;
    if (stride) *stride = s;
}

} // namespace

namespace hairmesh {
namespace capi {

GrowOptions growOptions(const HMGrowArguments* args, const char* what)
{
    needArguments(args, sizeof(HMGrowArguments), what);
    GrowOptions g;
    if (args->count < 0) fail(HM_ERROR_INVALID_ARGUMENT, std::string(what) + ": count is negative");
    if (!std::isfinite(args->density) || args->density < 0.0)
        fail(HM_ERROR_INVALID_ARGUMENT, std::string(what) + ": density must be finite and >= 0");
    if (!std::isfinite(args->poissonRadius) || args->poissonRadius < 0.0)
        fail(HM_ERROR_INVALID_ARGUMENT,
             std::string(what) + ": poissonRadius must be finite and >= 0");
    g.count = args->count;
    g.density = args->density;
    g.seed = args->seed;
    g.poisson = args->poisson != 0;
    g.poissonRadius = args->poissonRadius;
    switch (enumValue(args->spline)) {
    case HM_SPLINE_CENTRIPETAL:
        g.synthesis.spline = SplineType::Centripetal;
        break;
    case HM_SPLINE_UNIFORM:
        g.synthesis.spline = SplineType::Uniform;
        break;
    case HM_SPLINE_CHORDAL:
        g.synthesis.spline = SplineType::Chordal;
        break;
    default:
        fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), ": unknown spline type ",
             enumValue(args->spline));
    }
    g.synthesis.samplesPerSegment = args->samplesPerSegment;
    g.synthesis.pointsPerStrand = args->pointsPerStrand;
    g.synthesis.rootWidth = args->rootWidth;
    g.synthesis.tipWidth = args->tipWidth;
    g.progress = progressFn(args->progress, args->progressUserData);
    return g;
}

} // namespace capi
} // namespace hairmesh

extern "C" {

HM_API HMStrands hmGrowStrands(HMMesh mesh, const HMGrowArguments* args)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGrowStrands: mesh");
    HM_SET_CONTEXT(m->context);
    GrowOptions g = growOptions(args, "hmGrowStrands: args");
    return wrapStrands(m->context, grow(m->mesh, g));
    HM_CATCH_END
    return nullptr;
}

HM_API HMError hmResynthesizeStrands(HMStrands strands, HMMesh mesh, HMProgressFunction progress,
                                     void* progressUserData)
{
    HM_CATCH_BEGIN
    Use<HMStrandsTy> s(strands, "hmResynthesizeStrands: strands");
    HM_SET_CONTEXT(s->context);
    Use<HMMeshTy> m(mesh, "hmResynthesizeStrands: mesh");
    resynthesize(s->strands, m->mesh, progressFn(progress, progressUserData));
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmResynthesizeStrandsInPlace(HMStrands strands, HMMesh mesh,
                                            HMProgressFunction progress, void* progressUserData)
{
    HM_CATCH_BEGIN
    Use<HMStrandsTy> s(strands, "hmResynthesizeStrandsInPlace: strands");
    HM_SET_CONTEXT(s->context);
    Use<HMMeshTy> m(mesh, "hmResynthesizeStrandsInPlace: mesh");
    ResynthesisOptions o;
    o.commit = Commit::InPlace;
    o.progress = progressFn(progress, progressUserData);
    resynthesize(s->strands, m->mesh, o);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGrowStrandsInto(HMStrands into, HMMesh mesh, const HMGrowArguments* args)
{
    HM_CATCH_BEGIN
    Use<HMStrandsTy> s(into, "hmGrowStrandsInto: into");
    HM_SET_CONTEXT(s->context);
    Use<HMMeshTy> m(mesh, "hmGrowStrandsInto: mesh");
    GrowOptions g = growOptions(args, "hmGrowStrandsInto: args");
    growInto(s->strands, m->mesh, g);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetStrandsValid(HMStrands strands, int* valid)
{
    HM_CATCH_BEGIN
    Use<HMStrandsTy> s(strands, "hmGetStrandsValid: strands");
    HM_SET_CONTEXT(s->context);
    needPointer(valid, "hmGetStrandsValid: valid");
    *valid = s->strands.valid() ? 1 : 0;
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMStrands hmGetStrandsLevelOfDetail(HMStrands strands, HMMesh mesh, int level,
                                           double strandFraction, double pointFraction)
{
    HM_CATCH_BEGIN
    Use<HMStrandsTy> s(strands, "hmGetStrandsLevelOfDetail: strands");
    HM_SET_CONTEXT(s->context);
    Use<HMMeshTy> m(mesh, "hmGetStrandsLevelOfDetail: mesh");
    LodOptions o;
    o.strandFraction = strandFraction;
    o.pointFraction = pointFraction;
    return wrapStrands(s->context, lodLevel(s->strands, m->mesh, level, o));
    HM_CATCH_END
    return nullptr;
}

HM_API HMError hmSetStrandsBufferStorage(HMStrands strands, HMStrandsBuffer buffer, void* data,
                                         size_t capacity)
{
    HM_CATCH_BEGIN
    Use<HMStrandsTy> s(strands, "hmSetStrandsBufferStorage: strands");
    HM_SET_CONTEXT(s->context);
    needPointer(data, "hmSetStrandsBufferStorage: data");
    Strands& t = s->strands;
    auto place = [&](auto& b, auto* typed, std::size_t per) {
        if (capacity > std::size_t(-1) / per / 8)
            fail(HM_ERROR_INVALID_ARGUMENT, "hmSetStrandsBufferStorage: capacity ", capacity,
                 " is too large");
        if (b.size() > capacity * per)
            fail(HM_ERROR_INVALID_ARGUMENT, "hmSetStrandsBufferStorage: ", b.size() / per,
                 " elements do not fit a capacity of ", capacity);
        const std::size_t n = b.size();
        std::memmove(static_cast<void*>(typed), b.data(), n * sizeof(*typed));
        b.wrap(typed, n, capacity * per);
    };
    switch (enumValue(buffer)) {
    case HM_STRANDS_BUFFER_OFFSETS:
        place(t.offsets, static_cast<int64_t*>(data), 1);
        break;
    case HM_STRANDS_BUFFER_POINTS:
        place(t.points, static_cast<float*>(data), 3);
        break;
    case HM_STRANDS_BUFFER_WIDTHS:
        place(t.widths, static_cast<float*>(data), 1);
        break;
    default:
        fail(HM_ERROR_INVALID_ARGUMENT,
             std::string("hmSetStrandsBufferStorage: only offsets, points and widths take "
                         "caller storage, not buffer "),
             enumValue(buffer));
    }
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMStrands hmReadHair(HMContext context, const char* path)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmReadHair: context");
    HM_SET_CONTEXT(c.get());
    needString(path, "hmReadHair: path");
    return wrapStrands(c.get(), readHair(path, c->readLimits()));
    HM_CATCH_END
    return nullptr;
}

HM_API HMStrands hmCopyStrands(HMStrands strands)
{
    HM_CATCH_BEGIN
    Use<HMStrandsTy> s(strands, "hmCopyStrands: strands");
    HM_SET_CONTEXT(s->context);
    return wrapStrands(s->context, s->strands);
    HM_CATCH_END
    return nullptr;
}

HM_API HMError hmRetainStrands(HMStrands strands)
{
    HM_CATCH_BEGIN
    retain(strands, Kind::Strands, "hmRetainStrands: strands");
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmReleaseStrands(HMStrands strands)
{
    HM_CATCH_BEGIN
    release(strands, Kind::Strands, "hmReleaseStrands: strands");
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetStrandsInfo(HMStrands strands, HMStrandsInfo* info)
{
    HM_CATCH_BEGIN
    Use<HMStrandsTy> s(strands, "hmGetStrandsInfo: strands");
    HM_SET_CONTEXT(s->context);
    needArguments(info, sizeof(HMStrandsInfo), "hmGetStrandsInfo: info");
    info->strandCount = s->strands.strandCount();
    info->pointCount = s->strands.pointCount();
    info->hasEmbedding = s->strands.hasEmbedding() ? 1 : 0;
    info->topologyHash = s->strands.topologyHash;
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetStrandsRevision(HMStrands strands, uint64_t* revision)
{
    HM_CATCH_BEGIN
    Use<HMStrandsTy> s(strands, "hmGetStrandsRevision: strands");
    HM_SET_CONTEXT(s->context);
    needPointer(revision, "hmGetStrandsRevision: revision");
    *revision = s->strands.revision();
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmTagStrandsChanged(HMStrands strands)
{
    HM_CATCH_BEGIN
    Use<HMStrandsTy> s(strands, "hmTagStrandsChanged: strands");
    HM_SET_CONTEXT(s->context);
    s->strands.tagChanged();
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetStrandsBuffer(HMStrands strands, HMStrandsBuffer buffer, const void** data,
                                  size_t* count, size_t* stride)
{
    HM_CATCH_BEGIN
    Use<HMStrandsTy> s(strands, "hmGetStrandsBuffer: strands");
    HM_SET_CONTEXT(s->context);
    needPointer(data, "hmGetStrandsBuffer: data");
    needPointer(count, "hmGetStrandsBuffer: count");
    const Strands& t = s->strands;
    if (!t.valid())
        fail(HM_ERROR_INVALID_OPERATION,
             "hmGetStrandsBuffer: the strands are invalid (an in-place re-synthesis was "
             "cancelled or failed part way): re-synthesise them first");
    switch (enumValue(buffer)) {
    case HM_STRANDS_BUFFER_OFFSETS:
        setBuffer(data, count, stride, t.offsets, t.offsets.size(), sizeof(int64_t));
        break;
    case HM_STRANDS_BUFFER_POINTS:
        setBuffer(data, count, stride, t.points, t.points.size() / 3, 3 * sizeof(float));
        break;
    case HM_STRANDS_BUFFER_WIDTHS:
        setBuffer(data, count, stride, t.widths, t.widths.size(), sizeof(float));
        break;
    case HM_STRANDS_BUFFER_BUNDLE_IDS:
        setBuffer(data, count, stride, t.bundleIds, t.bundleIds.size(), sizeof(int32_t));
        break;
    case HM_STRANDS_BUFFER_GROUP_IDS:
        setBuffer(data, count, stride, t.groupIds, t.groupIds.size(), sizeof(int32_t));
        break;
    case HM_STRANDS_BUFFER_ROOT_POINTS:
        setBuffer(data, count, stride, t.rootPoints, t.rootPoints.size() / 3, 3 * sizeof(double));
        break;
    case HM_STRANDS_BUFFER_WEIGHT_OFFSETS:
        setBuffer(data, count, stride, t.weightOffsets, t.weightOffsets.size(), sizeof(int64_t));
        break;
    case HM_STRANDS_BUFFER_WEIGHTS:
        setBuffer(data, count, stride, t.weights, t.weights.size(), sizeof(double));
        break;
    case HM_STRANDS_BUFFER_LOD_ORDER:
        setBuffer(data, count, stride, t.lodOrder, t.lodOrder.size(), sizeof(int32_t));
        break;
    default:
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmGetStrandsBuffer: unknown buffer "),
             enumValue(buffer));
    }
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetStrandsLayerPoints(HMStrands strands, size_t strand, HMMesh mesh, double* xyz,
                                       size_t capacity, size_t* count)
{
    HM_CATCH_BEGIN
    Use<HMStrandsTy> s(strands, "hmGetStrandsLayerPoints: strands");
    HM_SET_CONTEXT(s->context);
    Use<HMMeshTy> m(mesh, "hmGetStrandsLayerPoints: mesh");
    needOutBuffer(xyz, capacity, count, "hmGetStrandsLayerPoints", "xyz");
    if (strand >= s->strands.strandCount())
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmGetStrandsLayerPoints: strand "), strand,
             " of ", s->strands.strandCount());
    copyOut(layerPoints(s->strands, strand, m->mesh), xyz, capacity, count);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

} // extern "C"

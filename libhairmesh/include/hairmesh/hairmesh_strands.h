/* SPDX-License-Identifier: Apache-2.0 */
/* libhairmesh C API (C99): strands (growth, resynthesis, buffers).
 * Included by hairmesh.h, whose opening comment states the conventions; reference:
 * docs/c-api.md. */
#ifndef HAIRMESH_STRANDS_H
#define HAIRMESH_STRANDS_H

#include <hairmesh/hairmesh_core.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Strands ------------------------------------------------------------------------------ */

typedef enum HMSplineType {
    HM_SPLINE_CENTRIPETAL = 0,
    HM_SPLINE_UNIFORM = 1,
    HM_SPLINE_CHORDAL = 2
} HMSplineType;

typedef struct HMGrowArguments {
    size_t byteSize;
    int64_t count;            /* strands in all; wins over density when > 0 */
    double density;           /* strands per unit of root area */
    uint64_t seed;
    int poisson;              /* Poisson-disk root spacing */
    double poissonRadius;     /* 0: from count and area */
    HMSplineType spline;
    int32_t samplesPerSegment;
    int32_t pointsPerStrand;  /* > 0: exactly that many points a strand */
    float rootWidth;          /* diameters, mesh units */
    float tipWidth;
    HMProgressFunction progress;
    void* progressUserData;
} HMGrowArguments;

HM_INLINE void hmInitGrowArguments(HMGrowArguments* a)
{
    a->byteSize = sizeof(HMGrowArguments);
    a->count = 0;
    a->density = 0.0;
    a->seed = 0;
    a->poisson = 0;
    a->poissonRadius = 0.0;
    a->spline = HM_SPLINE_CENTRIPETAL;
    a->samplesPerSegment = 4;
    a->pointsPerStrand = 0;
    a->rootWidth = 0.008f;
    a->tipWidth = 0.002f;
    a->progress = NULL;
    a->progressUserData = NULL;
}

/* Samples roots and traces strands (deterministic for a seed, any thread count). */
HM_API HMStrands hmGrowStrands(HMMesh mesh, const HMGrowArguments* args);
/* Re-traces strands from their embedding after positions changed (same topology). */
HM_API HMError hmResynthesizeStrands(HMStrands strands, HMMesh mesh, HMProgressFunction progress,
                                     void* progressUserData);
/* Real-time re-synthesis (docs/strands.md): re-traces in the strands' own storage even with a
 * progress function, so nothing is allocated once the buffers are large enough and the views of
 * hmGetStrandsBuffer (and storage given with hmSetStrandsBufferStorage) stay valid frame after
 * frame while the layout is unchanged. A cancel or a failure once writing started leaves the
 * strands invalid (hmGetStrandsValid) until the next successful re-synthesis; until then every
 * call that reads them (buffers, styling, layer points, levels of detail) fails with
 * HM_ERROR_INVALID_OPERATION. A refused call (another topology) changes nothing. */
HM_API HMError hmResynthesizeStrandsInPlace(HMStrands strands, HMMesh mesh,
                                            HMProgressFunction progress, void* progressUserData);
/* Grows into existing strands (hmGrowStrands' values), their storage reused where it is large
 * enough; always in place: a cancel once writing started leaves them invalid. */
HM_API HMError hmGrowStrandsInto(HMStrands into, HMMesh mesh, const HMGrowArguments* args);
/* 1 when the strands hold consistent values, 0 after a cancelled or failed in-place call. */
HM_API HMError hmGetStrandsValid(HMStrands strands, int* valid);
/* Levels of detail: level `level` as new strands (level 0: a copy). Level k keeps the first
 * ceil(N strandFraction^k) strands of the LOD order grow fixes (levels nest), their widths
 * scaled by N / kept, and max(1, round(s0 pointFraction^k)) samples a span (layer points kept).
 * Fractions in (0, 1]; 0.5 and 0.5 are the C++ defaults. */
HM_API HMStrands hmGetStrandsLevelOfDetail(HMStrands strands, HMMesh mesh, int level,
                                           double strandFraction, double pointFraction);
/* Reads a .hair file (strands without an embedding). */
HM_API HMStrands hmReadHair(HMContext context, const char* path);
HM_API HMStrands hmCopyStrands(HMStrands strands);
HM_API HMError hmRetainStrands(HMStrands strands);
HM_API HMError hmReleaseStrands(HMStrands strands);

typedef struct HMStrandsInfo {
    size_t byteSize;          /* set by the caller: sizeof(HMStrandsInfo) */
    size_t strandCount;
    size_t pointCount;
    int hasEmbedding;         /* can be re-synthesised / styled */
    uint64_t topologyHash;    /* of the mesh the embedding belongs to */
} HMStrandsInfo;

HM_INLINE void hmInitStrandsInfo(HMStrandsInfo* i)
{
    i->byteSize = sizeof(HMStrandsInfo);
}

HM_API HMError hmGetStrandsInfo(HMStrands strands, HMStrandsInfo* info);
/* Revisions for caches: a value unique in the process that every change of the strands by the
 * library replaces (grow, re-synthesis, styling); after writing through a buffer the host calls
 * hmTagStrandsChanged. The mesh's counterpart is hmGetMeshPositionsRevision. */
HM_API HMError hmGetStrandsRevision(HMStrands strands, uint64_t* revision);
HM_API HMError hmTagStrandsChanged(HMStrands strands);

typedef enum HMStrandsBuffer {
    HM_STRANDS_BUFFER_OFFSETS = 0,         /* int64 per strand + 1 (CSR) */
    HM_STRANDS_BUFFER_POINTS = 1,          /* float x, y, z per point */
    HM_STRANDS_BUFFER_WIDTHS = 2,          /* float diameter per point */
    HM_STRANDS_BUFFER_BUNDLE_IDS = 3,      /* int32 per strand */
    HM_STRANDS_BUFFER_GROUP_IDS = 4,       /* int32 per strand */
    HM_STRANDS_BUFFER_ROOT_POINTS = 5,     /* double x, y, z per strand */
    HM_STRANDS_BUFFER_WEIGHT_OFFSETS = 6,  /* int64 per strand + 1 */
    HM_STRANDS_BUFFER_WEIGHTS = 7,         /* double */
    HM_STRANDS_BUFFER_LOD_ORDER = 8        /* int32 per strand: most important first, or none */
} HMStrandsBuffer;

/* A read-only view without copy (as hmGetMeshBuffer), valid until the strands are changed through
 * the API (resynthesis, styling) or released. */
HM_API HMError hmGetStrandsBuffer(HMStrands strands, HMStrandsBuffer buffer, const void** data,
                                  size_t* count, size_t* stride);
/* Makes OFFSETS, POINTS or WIDTHS live in caller-owned storage (a host's attribute array) of
 * capacity elements, counted as hmGetStrandsBuffer counts them (points: xyz triples): the
 * current values are copied in, and from then on re-synthesis and styling write there, never
 * elsewhere (an operation whose output would not fit fails with HM_ERROR_INVALID_ARGUMENT
 * before writing). The storage must outlive the strands; copies own their memory. */
HM_API HMError hmSetStrandsBufferStorage(HMStrands strands, HMStrandsBuffer buffer, void* data,
                                         size_t capacity);
/* The points of one strand on the layers of its bundle, packed xyz into xyz (capacity in points);
 * *count receives how many there are (xyz may be NULL with capacity 0 to ask). */
HM_API HMError hmGetStrandsLayerPoints(HMStrands strands, size_t strand, HMMesh mesh, double* xyz,
                                       size_t capacity, size_t* count);

#ifdef __cplusplus
}
#endif

#endif /* HAIRMESH_STRANDS_H */

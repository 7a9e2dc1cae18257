/* SPDX-License-Identifier: Apache-2.0 */
/* libhairmesh C API (C99): edit results and Face Extrude.
 * Included by hairmesh.h, whose opening comment states the conventions; reference:
 * docs/c-api.md. */
#ifndef HAIRMESH_EDIT_H
#define HAIRMESH_EDIT_H

#include <hairmesh/hairmesh_core.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Edits -------------------------------------------------------------------------------- */

/* What an edit did: index maps and new elements, read with hmGetEditResultBuffer. */
typedef enum HMEditBuffer {
    HM_EDIT_BUFFER_VERTEX_MAP = 0,    /* old vertex id -> new id, -1 when removed (may be empty) */
    HM_EDIT_BUFFER_FACE_MAP = 1,      /* old face id -> new id, -1 when removed (may be empty) */
    HM_EDIT_BUFFER_NEW_VERTICES = 2,
    HM_EDIT_BUFFER_NEW_FACES = 3,
    HM_EDIT_BUFFER_VERTEX_ORIGIN = 4, /* new vertex id -> old id it came from, -1 if from several */
    HM_EDIT_BUFFER_FACE_ORIGIN = 5,   /* new face id -> old id it came from, -1 if from several */
    HM_EDIT_BUFFER_BUNDLE_OFFSETS = 6 /* subdivision: old bundle b -> new [off[b], off[b+1]) */
} HMEditBuffer;

HM_API HMError hmRetainEditResult(HMEditResult result);
HM_API HMError hmReleaseEditResult(HMEditResult result);
HM_API HMError hmGetEditResultBuffer(HMEditResult result, HMEditBuffer buffer, const int32_t** data,
                                     size_t* count);
HM_API HMError hmGetEditResultRevision(HMEditResult result, uint64_t* topologyRevision);

typedef enum HMExtrudeMode {
    HM_EXTRUDE_MODE_NORMAL = 0,     /* along the area-weighted vertex normal by distance */
    HM_EXTRUDE_MODE_TRANSLATE = 1,  /* every new vertex offset by translation */
    HM_EXTRUDE_MODE_EXPLICIT = 2    /* positions given, one per new vertex */
} HMExtrudeMode;

typedef struct HMExtrudeArguments {
    size_t byteSize;
    HMExtrudeMode mode;
    double distance;
    double translation[3];
    const double* positions;  /* EXPLICIT: packed xyz, positionCount of them */
    size_t positionCount;
    int connectToExisting;    /* reuse a tip vertex's single child (default 1) */
} HMExtrudeArguments;

HM_INLINE void hmInitExtrudeArguments(HMExtrudeArguments* a)
{
    a->byteSize = sizeof(HMExtrudeArguments);
    a->mode = HM_EXTRUDE_MODE_NORMAL;
    a->distance = 1.0;
    a->translation[0] = a->translation[1] = a->translation[2] = 0.0;
    a->positions = NULL;
    a->positionCount = 0;
    a->connectToExisting = 1;
}

/* Face Extrude (paper 3.2) of tip faces; transactional. args may be NULL (defaults); result may
 * be NULL, else it receives a new edit result (maps, new elements, origins). */
HM_API HMError hmExtrudeMeshFaces(HMMesh mesh, const int32_t* faces, size_t faceCount,
                                  const HMExtrudeArguments* args, HMEditResult* result);
/* The same for every tip face. */
HM_API HMError hmExtrudeMeshTips(HMMesh mesh, const HMExtrudeArguments* args, HMEditResult* result);

/* Composes two edits (first, then second) into a new result, as one edit. */
HM_API HMEditResult hmComposeEditResults(HMEditResult first, HMEditResult second);
/* ids mapped through an edit's VERTEX_MAP or FACE_MAP: removed ids dropped, merged ids kept once,
 * first-seen order. Writes up to capacity; *count receives how many there are. */
HM_API HMError hmRemapIds(HMEditResult result, HMEditBuffer map, const int32_t* ids, size_t idCount,
                          int32_t* out, size_t capacity, size_t* count);

#ifdef __cplusplus
}
#endif

#endif /* HAIRMESH_EDIT_H */

/* SPDX-License-Identifier: Apache-2.0 */
/* libhairmesh C API (C99): the modeler's tools (selections, soft transforms with the internal
 * vertices re-solved, mirror modeling, keep-out, extrude along a path) and the scalp checks.
 * Included by hairmesh.h, whose opening comment states the conventions; reference:
 * docs/modeling.md. Every edit is transactional: on error the mesh is unchanged. */
#ifndef HAIRMESH_MODELING_H
#define HAIRMESH_MODELING_H

#include <hairmesh/hairmesh_edit.h>
#include <hairmesh/hairmesh_mesh.h>
#include <hairmesh/hairmesh_sim.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Selections (select.hpp) ---------------------------------------------------------------- */

typedef enum HMSelectClassFlags {
    HM_SELECT_ROOT = 1 << 0,     /* layer 0 */
    HM_SELECT_EXTERNAL = 1 << 1, /* on the volume's outer surface (paper 3.3) */
    HM_SELECT_INTERNAL = 1 << 2,
    HM_SELECT_TIP = 1 << 3       /* a corner of a tip face above the root layer */
} HMSelectClassFlags;

/* Criteria, all of which must hold; each use* flag 0 leaves its criterion out. */
typedef struct HMSelectArguments {
    size_t byteSize;
    int useIds;
    const int32_t* ids;
    size_t idCount;
    int useLayers;
    const int32_t* layers;
    size_t layerCount;
    const char* const* groups; /* NULL or 0: any group */
    size_t groupCount;
    int useSphere;
    double sphereCentre[3];
    double sphereRadius;
    int useBox;
    double boxLo[3];
    double boxHi[3];
    uint32_t classes; /* HMSelectClassFlags, one must match; 0: any */
} HMSelectArguments;

HM_INLINE void hmInitSelectArguments(HMSelectArguments* a)
{
    int i;
    a->byteSize = sizeof(HMSelectArguments);
    a->useIds = 0;
    a->ids = NULL;
    a->idCount = 0;
    a->useLayers = 0;
    a->layers = NULL;
    a->layerCount = 0;
    a->groups = NULL;
    a->groupCount = 0;
    a->useSphere = 0;
    a->useBox = 0;
    for (i = 0; i < 3; ++i) a->sphereCentre[i] = a->boxLo[i] = a->boxHi[i] = 0.0;
    a->sphereRadius = 0.0;
    a->classes = 0;
}

/* Ascending ids matching args (NULL: every element), up to capacity; *count gets the total. */
HM_API HMError hmSelectMeshVertices(HMMesh mesh, const HMSelectArguments* args, int32_t* out,
                                    size_t capacity, size_t* count);
HM_API HMError hmSelectMeshFaces(HMMesh mesh, const HMSelectArguments* args, int32_t* out,
                                 size_t capacity, size_t* count);
/* steps > 0 grows by that many rings of neighbours, steps < 0 shrinks. */
HM_API HMError hmGrowMeshVertexSelection(HMMesh mesh, const int32_t* ids, size_t idCount,
                                         int32_t steps, int32_t* out, size_t capacity,
                                         size_t* count);
HM_API HMError hmGrowMeshFaceSelection(HMMesh mesh, const int32_t* ids, size_t idCount,
                                       int32_t steps, int32_t* out, size_t capacity,
                                       size_t* count);

/* ---- Soft transforms, mirror, keep-out (modeling.hpp) -------------------------------------- */

typedef enum HMFalloff {
    HM_FALLOFF_SMOOTH = 0,  /* (1 - x^2)^2, x = d / r */
    HM_FALLOFF_BLENDER = 1, /* 3 t^2 - 2 t^3, t = 1 - x */
    HM_FALLOFF_LINEAR = 2,  /* 1 - x */
    HM_FALLOFF_SHARP = 3,   /* (1 - x)^2 */
    HM_FALLOFF_CONSTANT = 4 /* 1 */
} HMFalloff;

/* The keep-out callbacks are HMSignedDistanceFunction (hairmesh_sim.h): the signed distance,
 * negative inside the body the hair must keep out of, and its gradient. */

typedef struct HMTransformArguments {
    size_t byteSize;
    /* p -> pivot + R(axis, angle) (scale * (p - pivot)) + translation, weighted (modeling.hpp) */
    double translation[3];
    double pivot[3];
    double axis[3];
    double angle; /* radians */
    double scale[3];
    double softRadius; /* 0: only the selection moves */
    HMFalloff falloff;
    int affectRoot;    /* let the falloff move root vertices too */
    int mirror;        /* apply the edit mirrored across the plane as well */
    double mirrorPoint[3];
    double mirrorNormal[3];
    double mirrorTolerance; /* relative to the bounding-box diagonal (1e-9) */
    int relax;              /* place the internal vertices again (1) */
    double solveTolerance;  /* 1e-8 */
    int32_t solveMaxIterations; /* 5000 */
    HMSignedDistanceFunction keepOut; /* NULL: none */
    void* keepOutUserData;
    double keepOutMargin;
    double keepOutTolerance; /* 1e-6 */
    int connected;           /* measure the falloff distance along the mesh's edges (0) */
} HMTransformArguments;

HM_INLINE void hmInitTransformArguments(HMTransformArguments* a)
{
    int i;
    a->byteSize = sizeof(HMTransformArguments);
    for (i = 0; i < 3; ++i) {
        a->translation[i] = a->pivot[i] = a->axis[i] = a->mirrorPoint[i] = 0.0;
        a->scale[i] = 1.0;
        a->mirrorNormal[i] = 0.0;
    }
    a->axis[2] = 1.0;
    a->mirrorNormal[0] = 1.0;
    a->angle = 0.0;
    a->softRadius = 0.0;
    a->falloff = HM_FALLOFF_SMOOTH;
    a->affectRoot = 0;
    a->mirror = 0;
    a->mirrorTolerance = 1e-9;
    a->relax = 1;
    a->solveTolerance = 1e-8;
    a->solveMaxIterations = 5000;
    a->keepOut = NULL;
    a->keepOutUserData = NULL;
    a->keepOutMargin = 0.0;
    a->keepOutTolerance = 1e-6;
    a->connected = 0;
}

/* Transforms the selected vertices (args may not be NULL); movedCount / pushedCount (may be
 * NULL) get how many vertices the transform and the keep-out moved. */
HM_API HMError hmTransformMeshVertices(HMMesh mesh, const int32_t* ids, size_t idCount,
                                       const HMTransformArguments* args, size_t* movedCount,
                                       size_t* pushedCount);
/* Pushes every non-root vertex out of the signed distance (gradient by central differences). */
HM_API HMError hmKeepMeshOut(HMMesh mesh, HMSignedDistanceFunction distance, void* userData,
                             double margin, double tolerance, size_t* pushedCount);
/* The soft-selection weight of every vertex (vertexCount of them into weights). */
HM_API HMError hmGetMeshSoftWeights(HMMesh mesh, const int32_t* ids, size_t idCount,
                                    double radius, HMFalloff falloff, double* weights,
                                    size_t capacity);

typedef struct HMPathExtrudeArguments {
    size_t byteSize;
    const double* path; /* pointCount points, xyz packed, >= 2 */
    size_t pointCount;
    int32_t layers;     /* 0: one per path segment */
    int smooth;         /* centripetal Catmull-Rom through the points (1) or the polyline */
    int anchor;         /* move the path to start at the faces' centroid (1) */
    double twist;       /* radians, start to end */
    double scaleEnd;    /* 1 */
    double taper;       /* exponent of the scale ramp (1: linear) */
    int relax;          /* 1 */
    HMSignedDistanceFunction keepOut; /* NULL: none; else vertices are pushed out afterwards */
    void* keepOutUserData;
    double keepOutMargin;
} HMPathExtrudeArguments;

HM_INLINE void hmInitPathExtrudeArguments(HMPathExtrudeArguments* a)
{
    a->byteSize = sizeof(HMPathExtrudeArguments);
    a->path = NULL;
    a->pointCount = 0;
    a->layers = 0;
    a->smooth = 1;
    a->anchor = 1;
    a->twist = 0.0;
    a->scaleEnd = 1.0;
    a->taper = 1.0;
    a->relax = 1;
    a->keepOut = NULL;
    a->keepOutUserData = NULL;
    a->keepOutMargin = 0.0;
}

/* Extrudes the tip faces along the path with a rotation-minimising frame (result may be NULL). */
HM_API HMError hmExtrudeMeshAlongPath(HMMesh mesh, const int32_t* tipFaces, size_t faceCount,
                                      const HMPathExtrudeArguments* args, HMEditResult* result);

/* ---- Scalp checks (scalp.hpp) -------------------------------------------------------------- */

typedef enum HMOrientMode {
    HM_ORIENT_OUTWARD = 0, /* flip components whose normals point inward */
    HM_ORIENT_KEEP = 1     /* leave them (reported in inwardComponents) */
} HMOrientMode;

typedef struct HMOrientReport {
    size_t byteSize; /* set by the caller: sizeof(HMOrientReport) */
    size_t components;
    size_t flippedWinding;  /* root faces flipped to agree with their neighbours */
    size_t flippedOutward;  /* root faces flipped to face outward */
    size_t inwardComponents;
    size_t flatComponents;
    int orientable;
} HMOrientReport;

HM_INLINE void hmInitOrientReport(HMOrientReport* r) { r->byteSize = sizeof(HMOrientReport); }

/* Fixes mixed winding and (HM_ORIENT_OUTWARD) inward normals; fix 0 only reports. */
HM_API HMError hmOrientMeshScalp(HMMesh mesh, HMOrientMode mode, int fix, HMOrientReport* report);
/* A length given in centimetres in the units (HM_UNITS_NONE reads as centimetres). */
HM_API HMError hmGetDefaultLength(HMUnits units, double centimetres, double* length);
/* The root layer's bounding-box diagonal in centimetres. */
HM_API HMError hmGetMeshScalpSize(HMMesh mesh, double* centimetres);

#ifdef __cplusplus
}
#endif

#endif /* HAIRMESH_MODELING_H */

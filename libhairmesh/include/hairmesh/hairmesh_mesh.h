/* SPDX-License-Identifier: Apache-2.0 */
/* libhairmesh C API (C99): hair meshes (construction, files, buffers, validation).
 * Included by hairmesh.h, whose opening comment states the conventions; reference:
 * docs/c-api.md. */
#ifndef HAIRMESH_MESH_H
#define HAIRMESH_MESH_H

#include <hairmesh/hairmesh_core.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Meshes ------------------------------------------------------------------------------- */

/* A whole hair mesh as arrays (see mesh.hpp): vertex positions and parents (-1 on the root
 * layer), per bundle the face arity and tip layer, and corners bundle by bundle, layer by
 * layer. Positions are read at (const char*)positions + i * positionStride (0: packed). */
typedef struct HMMeshDescriptor {
    size_t byteSize;
    size_t vertexCount;
    const double* positions;
    size_t positionStride;
    const int32_t* parents;
    size_t bundleCount;
    const int32_t* bundleArity;
    const int32_t* bundleTip;
    size_t cornerCount;
    const int32_t* corners;
} HMMeshDescriptor;

HM_INLINE void hmInitMeshDescriptor(HMMeshDescriptor* d)
{
    d->byteSize = sizeof(HMMeshDescriptor);
    d->vertexCount = 0;
    d->positions = NULL;
    d->positionStride = 0;
    d->parents = NULL;
    d->bundleCount = 0;
    d->bundleArity = NULL;
    d->bundleTip = NULL;
    d->cornerCount = 0;
    d->corners = NULL;
}

/* A mesh from a descriptor (NULL: an empty mesh). HM_ERROR_INVALID_MESH lists violations. */
HM_API HMMesh hmNewMesh(HMContext context, const HMMeshDescriptor* descriptor);
/* A root-layer mesh from polygons: faceSizes[i] corners each, faceIndices concatenated,
 * positions packed xyz. Unused vertices are dropped. */
HM_API HMMesh hmNewMeshFromPolygons(HMContext context, const double* positions, size_t vertexCount,
                                    const int32_t* faceSizes, size_t faceCount,
                                    const int32_t* faceIndices, size_t indexCount);

/* The length unit of a mesh's positions: metadata, never applied (mesh.hpp). */
typedef enum HMUnits {
    HM_UNITS_NONE = 0,
    HM_UNITS_MILLIMETRES = 1,
    HM_UNITS_CENTIMETRES = 2,
    HM_UNITS_METRES = 3,
    HM_UNITS_INCHES = 4
} HMUnits;

typedef struct HMObjArguments {
    size_t byteSize;
    const char* const* groups; /* faces of these 'g'/'o' groups only; NULL or 0: all */
    size_t groupCount;
    /* Appended in 0.1 after groupCount (a caller's byteSize without it reads HM_UNITS_NONE):
     * the unit of the file's coordinates, recorded on the mesh. */
    HMUnits units;
} HMObjArguments;

HM_INLINE void hmInitObjArguments(HMObjArguments* a)
{
    a->byteSize = sizeof(HMObjArguments);
    a->groups = NULL;
    a->groupCount = 0;
    a->units = HM_UNITS_NONE;
}

/* A root-layer mesh from a polygon OBJ file (args may be NULL). */
HM_API HMMesh hmReadMeshObj(HMContext context, const char* path, const HMObjArguments* args);
/* Native .hmesh in and out (exact round trip). Saving is atomic. */
HM_API HMMesh hmLoadMesh(HMContext context, const char* path);
HM_API HMError hmSaveMesh(HMMesh mesh, const char* path);
/* The whole hair mesh as a layered OBJ cage, for editing in a modeler (docs/exchange.md): one
 * group per layer ("g layer_K", faces in bundle order), coordinates with round-trip precision,
 * '#hm' comments with tips, units and groups. HM_LAYERED_OBJ_FLAG_OUTER writes only the
 * volume's outer surface (for viewing; it does not read back). Atomic; progress may be NULL
 * and cancels (HM_ERROR_CANCELLED, the file untouched) by returning 0. */
typedef enum HMLayeredObjFlags {
    HM_LAYERED_OBJ_FLAG_NONE = 0,
    HM_LAYERED_OBJ_FLAG_OUTER = 1 << 0
} HMLayeredObjFlags;
HM_API HMError hmWriteMeshLayeredObj(HMMesh mesh, const char* path, uint32_t flags,
                                     HMProgressFunction progress, void* progressUserData);
/* A mesh from a layered OBJ cage, equal to the one written (validated; HM_ERROR_PARSE with
 * file:line for a malformed file). */
HM_API HMMesh hmReadMeshLayeredObj(HMContext context, const char* path);
/* A deep copy (a snapshot for undo), in the same context. */
HM_API HMMesh hmCopyMesh(HMMesh mesh);

HM_API HMError hmRetainMesh(HMMesh mesh);
HM_API HMError hmReleaseMesh(HMMesh mesh);

typedef struct HMMeshInfo {
    size_t byteSize;            /* set by the caller: sizeof(HMMeshInfo) */
    size_t vertexCount;
    size_t bundleCount;
    size_t faceCount;
    size_t cornerCount;
    int32_t layerCount;         /* 1 + the highest tip layer; 0 for an empty mesh */
    uint64_t topologyRevision;  /* changes whenever topology changes */
    uint64_t topologyHash;      /* of topology only */
    uint64_t hash;              /* of topology and exact positions */
} HMMeshInfo;

HM_INLINE void hmInitMeshInfo(HMMeshInfo* i)
{
    i->byteSize = sizeof(HMMeshInfo);
}

HM_API HMError hmGetMeshInfo(HMMesh mesh, HMMeshInfo* info);

typedef enum HMMeshBuffer {
    HM_MESH_BUFFER_POSITIONS = 0,      /* double x, y, z per vertex */
    HM_MESH_BUFFER_PARENTS = 1,        /* int32 per vertex */
    HM_MESH_BUFFER_LAYERS = 2,         /* int32 per vertex */
    HM_MESH_BUFFER_BUNDLE_ARITY = 3,   /* int32 per bundle */
    HM_MESH_BUFFER_BUNDLE_TIP = 4,     /* int32 per bundle */
    HM_MESH_BUFFER_CORNERS = 5,        /* int32, bundle by bundle, layer by layer */
    HM_MESH_BUFFER_FACE_OFFSETS = 6,   /* int32 per bundle + 1: face id = offset[b] + layer */
    HM_MESH_BUFFER_CORNER_OFFSETS = 7, /* int64 per bundle + 1 */
    HM_MESH_BUFFER_BUNDLE_GROUPS =
        8 /* int32 per bundle: group index or -1; count 0 without groups */
} HMMeshBuffer;

/* A read-only view without copy: element i is at (const char*)*data + i * *stride; count is the
 * number of elements (vertices, bundles, ...). Valid until the mesh's topology or positions are
 * changed through the API, or it is released. *data may be NULL when *count is 0. */
HM_API HMError hmGetMeshBuffer(HMMesh mesh, HMMeshBuffer buffer, const void** data, size_t* count,
                               size_t* stride);
/* Moves vertices first .. first + count - 1 to packed xyz values read at stride bytes (0:
 * packed). All or nothing: a NaN or infinity refuses the whole call. */
HM_API HMError hmSetMeshPositions(HMMesh mesh, size_t first, size_t count, const double* xyz,
                                  size_t stride);

/* Changes whenever positions may have changed (hmSetMeshPositions, a solve, any edit); after
 * writing through memory the library cannot watch the host calls hmTagMeshPositionsChanged. */
HM_API HMError hmGetMeshPositionsRevision(HMMesh mesh, uint64_t* revision);
HM_API HMError hmTagMeshPositionsChanged(HMMesh mesh);

/* Units and groups (mesh.hpp): kept by every operation, stored by hmSaveMesh. */
HM_API HMError hmGetMeshUnits(HMMesh mesh, HMUnits* units);
HM_API HMError hmSetMeshUnits(HMMesh mesh, HMUnits units);
HM_API HMError hmGetMeshGroupCount(HMMesh mesh, size_t* count);
/* The name of group index (valid until the groups change or the mesh is released); NULL on
 * error. */
HM_API const char* hmGetMeshGroupName(HMMesh mesh, size_t index);
/* Replaces the groups: nameCount unique non-empty names, and bundleCount (= the mesh's bundle
 * count) group indices or -1; nameCount and bundleCount both 0 remove them. All or nothing. */
HM_API HMError hmSetMeshGroups(HMMesh mesh, const char* const* names, size_t nameCount,
                               const int32_t* bundleGroups, size_t bundleCount);

HM_API HMError hmGetMeshFace(HMMesh mesh, int32_t faceId, int32_t* bundle, int32_t* layer);
HM_API HMError hmGetMeshFaceId(HMMesh mesh, int32_t bundle, int32_t layer, int32_t* faceId);
/* The corners of a face (pointer into the mesh, valid as for hmGetMeshBuffer). */
HM_API HMError hmGetMeshFaceCorners(HMMesh mesh, int32_t faceId, const int32_t** corners,
                                    size_t* count);
HM_API HMError hmIsMeshTipFace(HMMesh mesh, int32_t faceId, int* isTip);
HM_API HMError hmGetMeshRootVertex(HMMesh mesh, int32_t vertex, int32_t* root);
/* Writes up to capacity tip face ids; *count receives how many there are in all (faces may be
 * NULL with capacity 0 to ask for the count). */
HM_API HMError hmGetMeshTipFaces(HMMesh mesh, int32_t* faces, size_t capacity, size_t* count);

/* Checks the paper's constraints; *violationCount receives how many (0: valid). The messages are
 * then read with hmGetMeshViolation until the next hmValidateMesh or release. */
HM_API HMError hmValidateMesh(HMMesh mesh, size_t* violationCount);
HM_API const char* hmGetMeshViolation(HMMesh mesh, size_t index);

typedef enum HMVertexClass {
    HM_VERTEX_CLASS_ROOT = 0,
    HM_VERTEX_CLASS_EXTERNAL = 1,  /* on the outer surface of the hair volume (paper 3.3) */
    HM_VERTEX_CLASS_INTERNAL = 2
} HMVertexClass;

/* One HMVertexClass value per vertex into classes (capacity >= the vertex count). */
HM_API HMError hmClassifyMeshVertices(HMMesh mesh, uint8_t* classes, size_t capacity);

#ifdef __cplusplus
}
#endif

#endif /* HAIRMESH_MESH_H */

/* SPDX-License-Identifier: Apache-2.0 */
/* libhairmesh C API (C99): topology operations.
 * Included by hairmesh.h, whose opening comment states the conventions; reference:
 * docs/c-api.md. */
#ifndef HAIRMESH_TOPOLOGY_H
#define HAIRMESH_TOPOLOGY_H

#include <hairmesh/hairmesh_edit.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Topology operations (paper 3.2; docs/topology.md) ------------------------------------- */
/* All transactional: on error the mesh is unchanged. result may be NULL, else it receives a new
 * edit result. Edges are pairs of vertex ids (a0, b0, a1, b1, ...), edgeCount pairs. */

HM_API HMError hmDeleteMeshFaces(HMMesh mesh, const int32_t* tipFaces, size_t faceCount,
                                 HMEditResult* result);
/* Faces of the selection's layer connected to it (what layer insert/remove act on). */
HM_API HMError hmGetMeshConnectedLayerFaces(HMMesh mesh, const int32_t* faces, size_t faceCount,
                                            int32_t* out, size_t capacity, size_t* count);
/* A new layer below the selected layer k >= 1, at lerp(layer k - 1, layer k, t), 0 < t < 1. */
HM_API HMError hmInsertMeshLayer(HMMesh mesh, const int32_t* faces, size_t faceCount, double t,
                                 HMEditResult* result);
HM_API HMError hmRemoveMeshLayer(HMMesh mesh, const int32_t* faces, size_t faceCount,
                                 HMEditResult* result);
/* faces NULL / 0: every face using the vertex gets its own copy. */
HM_API HMError hmSeparateMeshVertex(HMMesh mesh, int32_t vertex, const int32_t* faces,
                                    size_t faceCount, HMEditResult* result);
HM_API HMError hmSeparateMeshEdges(HMMesh mesh, const int32_t* edges, size_t edgeCount,
                                   HMEditResult* result);

typedef enum HMWeldPosition {
    HM_WELD_POSITION_MEAN = 0,  /* the mean of the merged vertices */
    HM_WELD_POSITION_FIRST = 1  /* the first listed vertex's position */
} HMWeldPosition;

HM_API HMError hmWeldMeshVertices(HMMesh mesh, const int32_t* vertices, size_t vertexCount,
                                  HMWeldPosition position, HMEditResult* result);
/* Several vertex welds in one edit: set i is vertices[setOffsets[i] .. setOffsets[i+1])
 * (setCount + 1 offsets, the first 0); sets may lie on different layers. */
HM_API HMError hmWeldMeshVertexSets(HMMesh mesh, const int32_t* vertices, const size_t* setOffsets,
                                    size_t setCount, HMWeldPosition position,
                                    HMEditResult* result);
HM_API HMError hmWeldMeshEdges(HMMesh mesh, const int32_t* edges, size_t edgeCount,
                               HMWeldPosition position, HMEditResult* result);
/* A chord between two non-neighbouring corners of a face splits its bundle in two. */
HM_API HMError hmDivideMeshFace(HMMesh mesh, int32_t face, int32_t cornerA, int32_t cornerB,
                                HMEditResult* result);
/* A new vertex at lerp(a, b, t), 0 < t < 1, on the edge (a, b), propagated through bundles. */
HM_API HMError hmDivideMeshEdge(HMMesh mesh, int32_t a, int32_t b, double t, HMEditResult* result);

#ifdef __cplusplus
}
#endif

#endif /* HAIRMESH_TOPOLOGY_H */

// SPDX-License-Identifier: Apache-2.0
// C API: the topology operations of paper 3.2 (topology.hpp), edit composition and remapping.
#include "capi/handles.hpp"

using namespace hairmesh;
using namespace hairmesh::capi;

namespace {

std::vector<Edge> readEdges(const int32_t* edges, std::size_t edgeCount, const char* what)
{
    if (edgeCount > std::size_t(INT32_MAX) / 2)
        fail(HM_ERROR_INVALID_ARGUMENT, std::string(what) + ": edgeCount is too large");
    needIds(edges, 2 * edgeCount, what);
    std::vector<Edge> out(edgeCount);
    for (std::size_t i = 0; i < edgeCount; ++i)
        out[i] = {edges[2 * i], edges[2 * i + 1]};
    return out;
}

WeldPosition weldPosition(int p, const char* what)
{
    switch (p) {
    case HM_WELD_POSITION_MEAN:
        return WeldPosition::Mean;
    case HM_WELD_POSITION_FIRST:
        return WeldPosition::First;
    }
    fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), ": unknown weld position ", p);
}

// The shared shape of every edit entry point: check the mesh, clear *result, run, publish.
template <typename F> HMError edit(HMMesh mesh, HMEditResult* result, const char* what, F&& op)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, what);
    HM_SET_CONTEXT(m->context);
    if (result) *result = nullptr;
    EditResult r = op(m->mesh);
    publishEdit(m->context, std::move(r), result);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

} // namespace

extern "C" {

HM_API HMEditResult hmComposeEditResults(HMEditResult first, HMEditResult second)
{
    HM_CATCH_BEGIN
    Use<HMEditResultTy> a(first, "hmComposeEditResults: first");
    HM_SET_CONTEXT(a->context);
    Use<HMEditResultTy> b(second, "hmComposeEditResults: second");
    HMEditResult out = nullptr;
    publishEdit(a->context, composeEdits(a->result, b->result), &out);
    return out;
    HM_CATCH_END
    return nullptr;
}

HM_API HMError hmRemapIds(HMEditResult result, HMEditBuffer map, const int32_t* ids, size_t idCount,
                          int32_t* out, size_t capacity, size_t* count)
{
    HM_CATCH_BEGIN
    Use<HMEditResultTy> r(result, "hmRemapIds: result");
    HM_SET_CONTEXT(r->context);
    needIds(ids, idCount, "hmRemapIds: ids");
    needOutBuffer(out, capacity, count, "hmRemapIds", "out");
    const std::vector<int32_t>* m = nullptr;
    if (enumValue(map) == HM_EDIT_BUFFER_VERTEX_MAP)
        m = &r->result.vertexMap;
    else if (enumValue(map) == HM_EDIT_BUFFER_FACE_MAP)
        m = &r->result.faceMap;
    else
        fail(HM_ERROR_INVALID_ARGUMENT,
             "hmRemapIds: map must be HM_EDIT_BUFFER_VERTEX_MAP or HM_EDIT_BUFFER_FACE_MAP");
    copyOut(remapIds({ids, idCount}, *m), out, capacity, count);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmDeleteMeshFaces(HMMesh mesh, const int32_t* tipFaces, size_t faceCount,
                                 HMEditResult* result)
{
    return edit(mesh, result, "hmDeleteMeshFaces: mesh", [&](HairMesh& m) {
        needIds(tipFaces, faceCount, "hmDeleteMeshFaces: tipFaces");
        return faceDelete(m, {tipFaces, faceCount});
    });
}

HM_API HMError hmGetMeshConnectedLayerFaces(HMMesh mesh, const int32_t* faces, size_t faceCount,
                                            int32_t* out, size_t capacity, size_t* count)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGetMeshConnectedLayerFaces: mesh");
    HM_SET_CONTEXT(m->context);
    needIds(faces, faceCount, "hmGetMeshConnectedLayerFaces: faces");
    needOutBuffer(out, capacity, count, "hmGetMeshConnectedLayerFaces", "out");
    copyOut(connectedLayerFaces(m->mesh, {faces, faceCount}), out, capacity, count);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmInsertMeshLayer(HMMesh mesh, const int32_t* faces, size_t faceCount, double t,
                                 HMEditResult* result)
{
    return edit(mesh, result, "hmInsertMeshLayer: mesh", [&](HairMesh& m) {
        needIds(faces, faceCount, "hmInsertMeshLayer: faces");
        if (!std::isfinite(t))
            fail(HM_ERROR_INVALID_ARGUMENT, "hmInsertMeshLayer: t is not finite");
        LayerInsertOptions o;
        o.t = t;
        return layerInsert(m, {faces, faceCount}, o);
    });
}

HM_API HMError hmRemoveMeshLayer(HMMesh mesh, const int32_t* faces, size_t faceCount,
                                 HMEditResult* result)
{
    return edit(mesh, result, "hmRemoveMeshLayer: mesh", [&](HairMesh& m) {
        needIds(faces, faceCount, "hmRemoveMeshLayer: faces");
        return layerRemove(m, {faces, faceCount});
    });
}

HM_API HMError hmSeparateMeshVertex(HMMesh mesh, int32_t vertex, const int32_t* faces,
                                    size_t faceCount, HMEditResult* result)
{
    return edit(mesh, result, "hmSeparateMeshVertex: mesh", [&](HairMesh& m) {
        needIds(faces, faceCount, "hmSeparateMeshVertex: faces");
        return vertexSeparate(m, vertex, {faces, faceCount});
    });
}

HM_API HMError hmSeparateMeshEdges(HMMesh mesh, const int32_t* edges, size_t edgeCount,
                                   HMEditResult* result)
{
    return edit(mesh, result, "hmSeparateMeshEdges: mesh", [&](HairMesh& m) {
        auto e = readEdges(edges, edgeCount, "hmSeparateMeshEdges: edges");
        return edgeSeparate(m, {e.data(), e.size()});
    });
}

HM_API HMError hmWeldMeshVertices(HMMesh mesh, const int32_t* vertices, size_t vertexCount,
                                  HMWeldPosition position, HMEditResult* result)
{
    return edit(mesh, result, "hmWeldMeshVertices: mesh", [&](HairMesh& m) {
        needIds(vertices, vertexCount, "hmWeldMeshVertices: vertices");
        return vertexWeld(m, {vertices, vertexCount},
                          weldPosition(enumValue(position), "hmWeldMeshVertices"));
    });
}

HM_API HMError hmWeldMeshVertexSets(HMMesh mesh, const int32_t* vertices, const size_t* setOffsets,
                                    size_t setCount, HMWeldPosition position, HMEditResult* result)
{
    return edit(mesh, result, "hmWeldMeshVertexSets: mesh", [&](HairMesh& m) {
        needIds(setOffsets, setCount + (setCount < SIZE_MAX ? 1 : 0),
                "hmWeldMeshVertexSets: setOffsets");
        if (setCount == SIZE_MAX || !setOffsets || setOffsets[0] != 0)
            fail(HM_ERROR_INVALID_ARGUMENT, "hmWeldMeshVertexSets: setOffsets must start at 0");
        // Every offset checked before the sets are allocated (a bad setCount asked for 48 GB);
        // a weld set has at least two vertices, so the sets are at most half the vertices.
        for (std::size_t i = 0; i < setCount; ++i) {
            if (setOffsets[i + 1] < setOffsets[i] + 2 || setOffsets[i + 1] > std::size_t(INT32_MAX))
                fail(HM_ERROR_INVALID_ARGUMENT,
                     std::string("hmWeldMeshVertexSets: setOffsets must grow by at least 2 (a "
                                 "set welds two or more vertices) and stay below 2^31 at set "),
                     i);
        }
        needIds(vertices, setOffsets[setCount], "hmWeldMeshVertexSets: vertices");
        std::vector<std::vector<int32_t>> sets(setCount);
        for (std::size_t i = 0; i < setCount; ++i)
            sets[i].assign(vertices + setOffsets[i], vertices + setOffsets[i + 1]);
        return vertexWeldSets(m, sets, weldPosition(enumValue(position), "hmWeldMeshVertexSets"));
    });
}

HM_API HMError hmWeldMeshEdges(HMMesh mesh, const int32_t* edges, size_t edgeCount,
                               HMWeldPosition position, HMEditResult* result)
{
    return edit(mesh, result, "hmWeldMeshEdges: mesh", [&](HairMesh& m) {
        auto e = readEdges(edges, edgeCount, "hmWeldMeshEdges: edges");
        return edgeWeld(m, {e.data(), e.size()},
                        weldPosition(enumValue(position), "hmWeldMeshEdges"));
    });
}

HM_API HMError hmDivideMeshFace(HMMesh mesh, int32_t face, int32_t cornerA, int32_t cornerB,
                                HMEditResult* result)
{
    return edit(mesh, result, "hmDivideMeshFace: mesh",
                [&](HairMesh& m) { return faceDivide(m, face, cornerA, cornerB); });
}

HM_API HMError hmDivideMeshEdge(HMMesh mesh, int32_t a, int32_t b, double t, HMEditResult* result)
{
    return edit(mesh, result, "hmDivideMeshEdge: mesh", [&](HairMesh& m) {
        if (!std::isfinite(t)) fail(HM_ERROR_INVALID_ARGUMENT, "hmDivideMeshEdge: t is not finite");
        return edgeDivide(m, Edge{a, b}, t);
    });
}

} // extern "C"

// SPDX-License-Identifier: Apache-2.0
// A run's OpenSubdiv refiner (refiner.hpp).
#include "subdiv/refiner.hpp"

#include "subdiv/base_topology.hpp"

#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <string>

namespace hairmesh {
namespace internal {
namespace subdiv {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

namespace {

// OpenSubdiv completes the topology from the face-vertices itself.
Far::TopologyRefiner* fromFaceVertices(const Run& run, Sdc::SchemeType scheme,
                                       Sdc::Options options)
{
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    Far::TopologyDescriptor desc;
    desc.numVertices = int(run.localVertex.size());
    desc.numFaces = int(run.vertsPerFace.size());
    desc.numVertsPerFace = run.vertsPerFace.data();
    desc.vertIndicesPerFace = run.faceVerts.data();
    return Factory::Create(desc, Factory::Options(scheme, options));
}

} // namespace

void buildRefiner(Run& run, bool loop)
{
    Sdc::Options options;
    options.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    const Sdc::SchemeType scheme = loop ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK;
    {
        BaseTopology t;
        if (buildBaseTopology(t, int32_t(run.localVertex.size()), int32_t(run.vertsPerFace.size()),
                              run.faceStart.data(), run.faceVerts.data()))
            run.refiner.reset(createRefiner(t, scheme, options));
    }
    if (!run.refiner) run.refiner.reset(fromFaceVertices(run, scheme, options));
    if (!run.refiner)
        throw Error(ErrorCode::InvalidOperation,
                    "subdivide: OpenSubdiv refused the topology of layer " +
                        std::to_string(run.k0));
    run.refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(1));
}

void assignSlots(Run& run, const MeshData& m, const std::vector<int32_t>& descFace)
{
    const Far::TopologyLevel& base = run.refiner->GetLevel(0);
    run.slots.assign(run.refiner->GetLevel(1).GetNumVertices(), ChildSlot());
    for (int32_t l = 0; l < int32_t(run.localVertex.size()); ++l) {
        const int32_t c = base.GetVertexChildVertex(l);
        if (c >= 0) run.slots[c] = {l, Slot::Old};
    }
    for (int32_t j = 0; j < int32_t(run.entryBundle.size()); ++j) {
        const int32_t df = descFace[m.faceOffset[run.entryBundle[j]] + run.k0];
        const int32_t i = run.entryEdge[j];
        const int32_t c =
            i < 0 ? base.GetFaceChildVertex(df) : base.GetEdgeChildVertex(base.GetFaceEdges(df)[i]);
        if (c >= 0) run.slots[c] = {j, Slot::New};
    }
    for (ChildSlot& s : run.slots)
        if (s.kind == Slot::Scratch) s.index = run.scratchCount++;
}

} // namespace subdiv
} // namespace internal
} // namespace hairmesh

// SPDX-License-Identifier: Apache-2.0
// One level of subdivision (level.hpp): the stages and their task graph.
//
// The faces of a layer that the stencils need go into an OpenSubdiv topology, refined
// uniformly once; positions come from Far::PrimvarRefiner. Consecutive layers that are
// relabelled copies of the layer below (a run) share one refiner, and one Interpolate call
// computes up to 8 layers of the run at once, each with the arithmetic Interpolate performs on
// it alone (so bitwise its result).
//
// The child topology is built here, without waiting for OpenSubdiv (so the two overlap): corner
// i of a bundle descends from corner i on the layer below, so edge i of the bundle's face on
// layer k+1 descends from edge i on layer k, and the new vertex of that edge gets the new vertex
// of the lower edge as its parent. Face points descend from face points of the same bundle and
// vertex points keep the old vertex id, so the parent relation stays one-to-many and child face
// c corresponds across layers. Edges are identified by their two end vertices, as OpenSubdiv
// identifies them.
#include "subdiv/level.hpp"

#include "subdiv/assemble.hpp"
#include "subdiv/numbering.hpp"
#include "subdiv/positions.hpp"
#include "subdiv/refiner.hpp"
#include "subdiv/runs.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>

namespace hairmesh {
namespace internal {
namespace subdiv {

namespace {

// The state of one level, stage by stage. Each stage reads the members filled by the stages
// before it in refine() and fills its own; the task graph is refine().
class Level {
public:
    Level(const MeshData& m, const std::vector<uint8_t>& sel, SubdivScheme scheme)
        : mMesh(m), mSel(sel), mLoop(scheme == SubdivScheme::Loop),
          mLocal(m.positions.size(), -1), mDescFace(m.faceOffset.back(), -1)
    {
    }

    LevelResult refine(const Alongside& alongside);

private:
    // Stage: the edges to split and the faces OpenSubdiv sees (Loop: only triangles there).
    void select()
    {
        mSelection = chooseFaces(mMesh, mSel);
        if (mLoop) checkLoopTriangles(mMesh, mSel, mSelection);
    }
    // Stage: the first run (from the root layer), its OpenSubdiv input.
    void prepareRootRun()
    {
        const LayerIndex root = rootLayer(mMesh);
        mRuns.emplace_back();
        prepareRun(mRuns[0], mMesh, mSelection, root.vertices.data(),
                   root.vertices.data() + root.vertices.size(), mLocal, mDescFace);
    }
    // Stage: vertices by layer, the other runs and their OpenSubdiv input.
    void prepareUpperRuns()
    {
        int32_t maxTip = 0;
        for (int32_t t : mMesh.tip)
            maxTip = std::max(maxTip, t);
        mLayers = sortByLayer(mMesh, maxTip + 1);
        findRuns(mMesh, mSelection, mLayers, mRuns, mRunOf);
        const int32_t* byLayer = mLayers.vertices.data();
        for (std::size_t ri = 1; ri < mRuns.size(); ++ri) {
            const int32_t k0 = mRuns[ri].k0;
            prepareRun(mRuns[ri], mMesh, mSelection, byLayer + mLayers.start[k0],
                       byLayer + mLayers.start[k0 + 1], mLocal, mDescFace);
        }
    }
    // Stage: OpenSubdiv refines the runs (the first one apart: it starts earlier).
    void refineRun(std::size_t ri)
    {
        if (mRuns[ri].refined()) buildRefiner(mRuns[ri], mLoop);
    }
    void refineUpperRuns()
    {
        tbb::parallel_for(std::size_t(1), mRuns.size(), [&](std::size_t ri) { refineRun(ri); });
    }
    // Stage: the upper layers' local numbering, then the new vertices' ids and the result's
    // size.
    void numberVertices()
    {
        followUpperLayers(mMesh, mLayers, mRuns, mLocal);
        for (std::size_t ri = 0; ri < mRuns.size(); ++ri)
            if (mRuns[ri].refined())
                numberEntries(mRuns[ri], ri > 0 ? &mRuns[ri - 1] : nullptr, mMesh, mSel,
                              mSelection, mDescFace, mLoop);
        mNumbering = numberLayers(mMesh, mSel, mSelection, mRuns, mRunOf, mLoop);
        mResult.vertexCount = mNumbering.vertexCount;
    }
    // Stage: the new mesh's large arrays, reserved together; the position array sized (the
    // positions wait for it).
    void reserveOutputs()
    {
        mResult.data = std::make_unique<MeshData>();
        reserveVertexAndCornerArrays(mNumbering, *mResult.data);
    }
    void allocatePositions() { mResult.data->positions.resize(mNumbering.vertexCount); }
    // Stages that fill the new topology; each writes its own arrays.
    void fillParents() { subdiv::fillParents(context(), *mResult.data); }
    void fillLayers() { subdiv::fillLayers(context(), *mResult.data); }
    void fillBundles()
    {
        subdiv::fillBundles(context(), *mResult.data, mResult.bundleOffsets, mResult.faceMap);
    }
    // Stage: the positions, once the refiners, the numbering and the position array exist
    // (each of the three arrives when done).
    void computePositions() { subdiv::computePositions(context(), mRuns, *mResult.data); }
    void arrive(tbb::task_group& tasks)
    {
        if (--mPositionsWaitFor == 0) tasks.run([this] { computePositions(); });
    }

    LevelContext context() const
    {
        return {mMesh, mSel, mLoop, mSelection, mLayers, mRuns, mRunOf, mLocal, mDescFace,
                mNumbering};
    }

    const MeshData& mMesh;
    const std::vector<uint8_t>& mSel;
    const bool mLoop;
    Selection mSelection;
    LayerIndex mLayers;
    Runs mRuns;
    std::vector<int32_t> mRunOf;    // per layer: its run
    std::vector<int32_t> mLocal;    // per vertex: local index in its run, or -1
    std::vector<int32_t> mDescFace; // per face of a run's first layer: its OpenSubdiv face
    Numbering mNumbering;
    LevelResult mResult;
    std::atomic<int> mPositionsWaitFor{3};
};

// The task graph. OpenSubdiv refines the root layer's run while the layers are sorted and the
// other runs found, and the other runs while the new vertices are numbered; then the topology
// is assembled, and the positions computed as soon as the refiners, the numbering and the
// position array are there. The group waits for its tasks if anything throws.
LevelResult Level::refine(const Alongside& alongside)
{
    select();
    prepareRootRun();
    tbb::task_group tasks;
    tasks.run([&] {
        refineRun(0);
        arrive(tasks);
    });
    prepareUpperRuns();
    tasks.run([&] {
        refineUpperRuns();
        arrive(tasks);
    });
    tasks.run([&] {
        numberVertices();
        reserveOutputs();
        tasks.run([&] { fillParents(); });
        tasks.run([&] { fillLayers(); });
        tasks.run([&] {
            fillBundles();
            if (alongside) alongside(mResult);
        });
        allocatePositions();
        arrive(tasks);
    });
    tasks.wait();
    return std::move(mResult);
}

} // namespace

LevelResult refineLevel(const MeshData& m, const std::vector<uint8_t>& sel, SubdivScheme scheme,
                        const Alongside& alongside)
{
    Level level(m, sel, scheme);
    return level.refine(alongside);
}

} // namespace subdiv
} // namespace internal
} // namespace hairmesh

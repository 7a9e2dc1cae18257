// SPDX-License-Identifier: Apache-2.0
// The new positions of one level (positions.hpp).
#include "subdiv/positions.hpp"

#include "subdiv/refiner.hpp"

#include <hairmesh/threads.hpp>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <vector>

namespace hairmesh {
namespace internal {
namespace subdiv {

namespace {

// Layers c0..c1 of one run.
struct Block {
    int32_t run, c0, c1;
};

// A run's layers in blocks of up to kBlockLayers (one block when nothing is refined). With
// several threads, at least two blocks a thread where there are layers enough: each block pays
// for OpenSubdiv's weights once, but smaller ones share out better among threads that finish
// other stages at different times. The results do not depend on the blocks.
std::vector<Block> splitIntoBlocks(const Runs& runs)
{
    const int32_t threads = maxThreads();
    const int32_t least = threads > 1 ? 2 * threads : 1;
    std::vector<Block> blocks;
    for (int32_t ri = 0; ri < int32_t(runs.size()); ++ri) {
        const Run& run = runs[ri];
        const int32_t n = run.k1 - run.k0 + 1;
        const int32_t g = run.refined()
                              ? std::max((n + kBlockLayers - 1) / kBlockLayers, std::min(n, least))
                              : 1;
        for (int32_t q = 0; q < g; ++q)
            blocks.push_back({ri, run.k0 + n * q / g, run.k0 + n * (q + 1) / g - 1});
    }
    return blocks;
}

// Gathered copies of a block's base and old vertices, for blocks not read in place.
struct Gathered {
    std::vector<int32_t> ids0, ids1; // local index -> id on layers c0, c0 + 1 (in place)
    std::vector<Vec3> source, old;
};

// Whether ids step uniformly from the block's second layer on (then it is read in place).
bool inPlace(const Run& run, const Block& block)
{
    bool uniform = true;
    for (int32_t k = block.c0 + 2; k <= block.c1; ++k)
        uniform = uniform && run.stepUniform[k - run.k0] &&
                  run.step[k - run.k0] == run.step[block.c0 + 2 - run.k0];
    return uniform;
}

// Where the block's values lie: in place, or in the gathered buffers.
BlockPlaces placesOf(const LevelContext& c, const Run& run, const Block& block, bool uniform,
                     Gathered& g, MeshData& d)
{
    const int32_t n = block.c1 - block.c0 + 1;
    const std::size_t locals = run.localVertex.size();
    const std::vector<int32_t>& byLayer = c.layers.vertices;
    BlockPlaces p;
    p.n = n;
    if (uniform) {
        auto idsOn = [&](int32_t k, std::vector<int32_t>& ids) {
            ids.resize(locals);
            for (int32_t j = c.layers.start[k]; j < c.layers.start[k + 1]; ++j) {
                const int32_t v = byLayer[j];
                if (c.local[v] >= 0) ids[c.local[v]] = v;
            }
        };
        if (block.c0 > run.k0) idsOn(block.c0, g.ids0);
        p.ids0 = block.c0 > run.k0 ? g.ids0.data() : run.localVertex.data();
        if (n > 1) idsOn(block.c0 + 1, g.ids1);
        p.ids1 = n > 1 ? g.ids1.data() : p.ids0;
        p.stride = n > 2 ? run.step[block.c0 + 2 - run.k0] : 1;
        p.source = c.m.positions.data();
        p.old = d.positions.data();
    } else {
        g.source.resize(locals * n);
        g.old.resize(locals * n);
        for (int32_t k = block.c0; k <= block.c1; ++k)
            for (int32_t j = c.layers.start[k]; j < c.layers.start[k + 1]; ++j) {
                const int32_t v = byLayer[j];
                if (c.local[v] >= 0)
                    g.source[std::size_t(c.local[v]) * n + (k - block.c0)] = c.m.positions[v];
            }
        p.source = g.source.data();
        p.old = g.old.data();
    }
    p.slots = run.slots.data();
    p.fresh = d.positions.data() + c.numbering.newStart[block.c0];
    p.freshStride = std::ptrdiff_t(run.entryBundle.size());
    return p;
}

// The old vertices the refinement did not move (outside it, or outside the selection) keep
// their positions, gathered ones go back, and split edges no selected face uses get their
// midpoints.
void finishBlock(const LevelContext& c, const Run& run, const Block& block, bool uniform,
                 const Gathered& g, MeshData& d)
{
    const MeshData& m = c.m;
    const int32_t n = block.c1 - block.c0 + 1;
    for (int32_t k = block.c0; k <= block.c1; ++k) {
        for (int32_t j = c.layers.start[k]; j < c.layers.start[k + 1]; ++j) {
            const int32_t v = c.layers.vertices[j];
            if (!run.refined() || c.local[v] < 0 || (!c.s.all && !c.s.touched[v]))
                d.positions[v] = m.positions[v];
            else if (!uniform)
                d.positions[v] = g.old[std::size_t(c.local[v]) * n + (k - block.c0)];
        }
        if (c.s.all) continue;
        for (std::size_t j = 0; j < run.entryBundle.size(); ++j) {
            if (run.entryEdge[j] < 0 || run.entrySmooth[j]) continue;
            const int32_t b = run.entryBundle[j], i = run.entryEdge[j], a = m.arity[b];
            const int32_t* f = m.face(b, k);
            d.positions[c.numbering.newStart[k] + j] =
                0.5 * (m.positions[f[i]] + m.positions[f[(i + 1) % a]]);
        }
    }
}

void blockPositions(const LevelContext& c, const Run& run, const Block& block, MeshData& d)
{
    const bool uniform = inPlace(run, block);
    Gathered g;
    if (run.refined()) {
        BlockPlaces p = placesOf(c, run, block, uniform, g, d);
        std::vector<Vec3> scratch(std::size_t(run.scratchCount) * p.n);
        p.scratch = scratch.data();
        interpolateBlock(*run.refiner, p);
    }
    finishBlock(c, run, block, uniform, g, d);
}

} // namespace

void computePositions(const LevelContext& c, Runs& runs, MeshData& d)
{
    tbb::parallel_for(std::size_t(0), runs.size(), [&](std::size_t ri) {
        if (runs[ri].refiner) assignSlots(runs[ri], c.m, c.descFace);
    });
    const std::vector<Block> blocks = splitIntoBlocks(runs);
    tbb::parallel_for(std::size_t(0), blocks.size(), [&](std::size_t q) {
        blockPositions(c, runs[blocks[q].run], blocks[q], d);
    });
    // Release the large temporaries here, in parallel, rather than at the end.
    tbb::parallel_for(std::size_t(0), runs.size(), [&](std::size_t ri) {
        runs[ri].refiner.reset();
        std::vector<ChildSlot>().swap(runs[ri].slots);
    });
}

} // namespace subdiv
} // namespace internal
} // namespace hairmesh

// SPDX-License-Identifier: Apache-2.0
// Topology edits (issue 3) on a 10-layer mesh with 20,000 root faces (a 200 x 100 grid of
// quads): layer insert, vertex/edge separate and weld. Each edit is transactional, so it costs
// at least one copy of the mesh core; the peer measured in the same run is that floor, a
// snapshot (HairMesh copy), plus validate() for scale. Median and fastest of repeated runs, each
// on a fresh copy (the copy is not timed), plus steady-state rows on one mesh edited back and
// forth.
#include <fixtures/grid.hpp>
#include <hairmesh/hairmesh.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

using namespace hairmesh;
using Clock = std::chrono::steady_clock;

namespace {

const int NX = 200, NY = 100, LAYERS = 10;

int32_t vertexAt(int i, int j, int layer) { return fixtures::gridVertex(NX, NY, i, j, layer); }

// Built from a descriptor so that vertex (i, j) of layer l is vertexAt(i, j, l).
HairMesh makeMesh() { return HairMesh::fromDescriptor(fixtures::gridDescriptor(NX, NY, LAYERS)); }

// Median and fastest milliseconds of fn over runs, each on a fresh copy of base. The fastest
// is the better estimate of the cost itself on a shared, loaded machine.
struct Ms {
    double median, best;
};
Ms summary(std::vector<double> ms)
{
    std::sort(ms.begin(), ms.end());
    return {ms[ms.size() / 2], ms[0]};
}

Ms timeEdit(const HairMesh& base, const std::function<void(HairMesh&)>& fn, int runs = 21)
{
    std::vector<double> ms;
    for (int r = 0; r < runs; ++r) {
        HairMesh m = base;
        auto t0 = Clock::now();
        fn(m);
        ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (!m.validate().empty()) { std::fprintf(stderr, "edit broke the mesh\n"); std::exit(1); }
    }
    return summary(ms);
}

Ms timeIt(const std::function<void()>& fn, int runs = 21)
{
    std::vector<double> ms;
    for (int r = 0; r < runs; ++r) {
        auto t0 = Clock::now();
        fn();
        ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    return summary(ms);
}

} // namespace

int main()
{
    const HairMesh base = makeMesh();
    std::printf("mesh: %zu root faces, %d layers, %zu vertices, %zu faces, %zu corners\n\n",
                base.bundleCount(), base.layerCount() - 1, base.vertexCount(), base.faceCount(),
                base.cornerCount());

    volatile std::size_t sink = 0;
    const Ms copy = timeIt([&] { HairMesh c = base; sink = sink + c.vertexCount(); });
    const Ms validate = timeIt([&] { sink = sink + base.validate().size(); }, 5);

    // The cut: the column of edges at x = 100 on layer 1, boundary to boundary (100 edges).
    std::vector<Edge> cut;
    for (int j = 0; j < NY; ++j)
        cut.push_back({vertexAt(NX / 2, j, 1), vertexAt(NX / 2, j + 1, 1)});
    const int32_t centre = vertexAt(NX / 2, NY / 2, 1);

    HairMesh separated = base;
    EditResult sv = vertexSeparate(separated, centre);  // 3 copies a layer, layers 1..10
    HairMesh cutMesh = base;
    EditResult se = edgeSeparate(cutMesh, {cut.data(), cut.size()});
    // Weld sets that undo them from the tip: the copies on layer 10 with their originals.
    std::vector<int32_t> tipSet;
    for (int32_t c : sv.newVertices)
        if (separated.vertexLayers()[c] == LAYERS) tipSet.push_back(c);
    tipSet.push_back(vertexAt(NX / 2, NY / 2, LAYERS));
    std::vector<std::vector<int32_t>> cutSets;
    for (int32_t c : se.newVertices)
        if (cutMesh.vertexLayers()[c] == LAYERS) cutSets.push_back({se.vertexOrigin[c], c});
    // One edge pair of the cut on the tip layer, for edge weld.
    std::vector<Edge> pair;
    {
        const int32_t a = vertexAt(NX / 2, NY / 2, LAYERS),
                      b = vertexAt(NX / 2, NY / 2 + 1, LAYERS);
        pair.push_back({a, b});
        int32_t ca = -1, cb = -1;
        for (int32_t c : se.newVertices) {
            if (se.vertexOrigin[c] == a) ca = c;
            if (se.vertexOrigin[c] == b) cb = c;
        }
        pair.push_back({ca, cb});
    }
    std::vector<int32_t> layer5{base.faceId(0, 5)};

    struct Row {
        const char* what;
        Ms ms;
    };
    std::vector<Row> rows = {
        {"layer insert below layer 5 (all 20,000 faces connected)",
         timeEdit(base, [&](HairMesh& m) { layerInsert(m, {layer5.data(), 1}); })},
        {"layer remove of layer 5 (all 20,000 faces)",
         timeEdit(base, [&](HairMesh& m) { layerRemove(m, {layer5.data(), 1}); })},
        {"vertex separate, interior vertex on layer 1 (4 faces, 10 layers)",
         timeEdit(base, [&](HairMesh& m) { vertexSeparate(m, centre); })},
        {"edge separate, a 100-edge cut across layer 1 (10 layers)",
         timeEdit(base, [&](HairMesh& m) { edgeSeparate(m, {cut.data(), cut.size()}); })},
        {"vertex weld at the tip, undoing the vertex separate",
         timeEdit(separated, [&](HairMesh& m) { vertexWeld(m, {tipSet.data(), tipSet.size()}); })},
        {"edge weld, one edge pair of the cut at the tip",
         timeEdit(cutMesh, [&](HairMesh& m) { edgeWeld(m, {pair.data(), pair.size()}); })},
        {"vertex weld sets at the tip, undoing the whole cut (101 pairs)",
         timeEdit(cutMesh, [&](HairMesh& m) { vertexWeldSets(m, cutSets); })},
    };
    // Steady state: the same mesh edited back and forth, so its arrays have grown once (a host
    // editing its mesh and keeping snapshots for undo does this); ms per edit.
    auto repeated = [&](const HairMesh& start, const std::function<void(HairMesh&)>& there,
                        const std::function<void(HairMesh&)>& back) {
        HairMesh m = start;
        there(m);
        back(m);  // warm-up: grow the arrays
        Ms t = timeIt([&] { there(m); back(m); });
        return Ms{t.median / 2.0, t.best / 2.0};
    };
    rows.push_back({"steady state: vertex separate + vertex weld back, per edit",
                    repeated(base, [&](HairMesh& m) { vertexSeparate(m, centre); },
                             [&](HairMesh& m) { vertexWeld(m, {tipSet.data(), tipSet.size()}); })});
    rows.push_back({"steady state: 100-edge cut + weld sets back, per edit",
                    repeated(base, [&](HairMesh& m) { edgeSeparate(m, {cut.data(), cut.size()}); },
                             [&](HairMesh& m) { vertexWeldSets(m, cutSets); })});
    rows.push_back({"steady state: layer insert + layer remove, per edit",
                    repeated(
                        base,
                        [&](HairMesh& m) {
                            layerInsert(m, {layer5.data(), 1});
                        },
                        [&](HairMesh& m) {
                            std::vector<int32_t> f{m.faceId(0, 5)};
                            layerRemove(m, {f.data(), 1});
                        })});
    // The undo really restores the mesh.
    HairMesh undone = separated;
    vertexWeld(undone, {tipSet.data(), tipSet.size()});
    HairMesh uncut = cutMesh;
    vertexWeldSets(uncut, cutSets);
    std::printf(
        "undo checks: vertex weld restores the mesh: %s; cut weld restores the mesh: %s\n\n",
        undone == base ? "yes" : "NO", uncut == base ? "yes" : "NO");

    std::printf("(rows without 'steady state': the first edit on a fresh snapshot copy, which also "
                "grows its arrays)\n\n");
    std::printf("| operation | median ms | fastest ms | fastest vs snapshot copy "
                "|\n|---|---:|---:|---:|\n");
    for (const Row& r : rows)
        std::printf("| %s | %.2f | %.2f | %.1fx |\n", r.what, r.ms.median, r.ms.best,
                    r.ms.best / copy.best);
    std::printf("| peer: snapshot (HairMesh copy) | %.2f | %.2f | 1.0x |\n", copy.median,
                copy.best);
    std::printf("| for scale: validate() | %.2f | %.2f | %.1fx |\n", validate.median, validate.best,
                validate.best / copy.best);
    return 0;
}

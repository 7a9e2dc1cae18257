// SPDX-License-Identifier: Apache-2.0
// Seeded random sequences mixing subdivision (full and partial, Catmull-Clark and Loop) with
// extrusion, vertex separate, layer insert and position edits. After every step: validate(); after
// a partial subdivision the selected bundles' children equal those of subdividing everything, and
// bundles sharing no root vertex with the selection are unchanged; after a refusal the mesh is
// unchanged. Each sequence ends with a save/load round trip. HAIRMESH_SUBDIV_RANDOM_SEQUENCES=N
// runs more sequences.
#include <catch2/catch.hpp>

#include <fixtures/grid.hpp>
#include <hairmesh/hairmesh.hpp>
#include <hairmesh/subdiv.hpp>
#include <hairmesh/topology.hpp>

#include <cmath>
#include <cstdlib>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace hairmesh;

namespace {

HairMesh startMesh(std::mt19937& rng)
{
    // The same numbers on every standard library (distributions are implementation-defined).
    auto j = [](std::mt19937& r) { return 0.3 * (double(r()) / 4294967296.0 - 0.5); };
    switch (rng() % 3) {
    case 0: { // a grid of quads
        const int nx = 2 + int(rng() % 3), ny = 2 + int(rng() % 2);
        return fixtures::gridMesh(
            nx, ny, [&](int x, int y) { return Vec3(x + j(rng), y + j(rng), j(rng)); });
    }
    case 1: { // a triangulated grid
        const int nx = 2 + int(rng() % 2), ny = 2;
        return fixtures::gridMesh(
            nx, ny, [&](int x, int y) { return Vec3(x + j(rng), y + j(rng), j(rng)); },
            fixtures::GridFaces::Triangles);
    }
    default: { // a strip mixing a pentagon, quads and triangles
        std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0},     {0, 1, 0},
                               {1, 1, 0}, {2, 1, 0}, {3, 1, 0}, {-0.7, 0.5, 0}};
        for (auto& q : p)
            q += Vec3(j(rng), j(rng), j(rng));
        std::vector<int32_t> idx = {0, 1, 5, 4, 8, 1, 2, 6, 5, 2, 3, 7, 2, 7, 6};
        std::vector<int32_t> sizes = {5, 4, 3, 3};
        return HairMesh::fromPolygons(p, sizes, idx);
    }
    }
}

std::string failure(uint64_t seed, int step, const std::string& what)
{
    std::ostringstream s;
    s << "seed " << seed << ", step " << step << ": " << what;
    return s.str();
}

bool shareRootVertex(const HairMesh& m, int32_t a, int32_t b)
{
    for (int32_t u : m.bundleFace(a, 0))
        for (int32_t v : m.bundleFace(b, 0))
            if (u == v) return true;
    return false;
}

// Checks the partial-subdivision rules of subdiv.hpp; returns an empty string when they hold.
std::string checkPartial(const HairMesh& before, const HairMesh& after,
                         const std::vector<int32_t>& sel, const SubdivBundleMap& map,
                         SubdivScheme scheme)
{
    bool allTriangles = true;
    for (int32_t b = 0; b < int32_t(before.bundleCount()); ++b)
        allTriangles = allTriangles && before.bundleArity(b) == 3;
    if (scheme == SubdivScheme::CatmullClark || allTriangles) {
        HairMesh full = before;
        SubdivBundleMap fullMap;
        subdivideAll(full, scheme, 1, &fullMap);
        for (int32_t b : sel)
            for (int32_t c = 0; c < map.offsets[b + 1] - map.offsets[b]; ++c)
                for (int32_t k = 0; k <= before.bundleTip(b); ++k) {
                    auto x = after.bundleFace(map.offsets[b] + c, k);
                    auto y = full.bundleFace(fullMap.offsets[b] + c, k);
                    for (std::size_t i = 0; i < x.size(); ++i) {
                        Vec3 d = after.positions()[x[i]] - full.positions()[y[i]];
                        if (std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z) > 1e-9)
                            return "a child of bundle " + std::to_string(b) +
                                   " differs from full subdivision";
                    }
                }
    }
    std::set<int32_t> selected(sel.begin(), sel.end());
    for (int32_t b = 0; b < int32_t(before.bundleCount()); ++b) {
        if (selected.count(b)) continue;
        bool near = false;
        for (int32_t s : sel)
            near = near || shareRootVertex(before, b, s);
        if (near) continue;
        if (map.offsets[b + 1] - map.offsets[b] != 1) return "an untouched bundle was split";
        const int32_t nb = map.offsets[b];
        if (after.bundleArity(nb) != before.bundleArity(b) ||
            after.bundleTip(nb) != before.bundleTip(b))
            return "untouched bundle " + std::to_string(b) + " changed shape";
        for (int32_t k = 0; k <= before.bundleTip(b); ++k) {
            auto x = before.bundleFace(b, k);
            auto y = after.bundleFace(nb, k);
            for (std::size_t i = 0; i < x.size(); ++i)
                if (x[i] != y[i] || before.positions()[x[i]] != after.positions()[y[i]])
                    return "untouched bundle " + std::to_string(b) + " changed";
        }
    }
    return {};
}

} // namespace

TEST_CASE("random sequences of subdivision and extrusion keep the hair mesh valid")
{
    int sequences = 120;
    if (const char* e = std::getenv("HAIRMESH_SUBDIV_RANDOM_SEQUENCES"))
        sequences = std::max(1, std::atoi(e));
    const int maxSteps = 8;
    int subdivisions = 0, refusals = 0, otherEdits = 0;
    for (int seq = 0; seq < sequences; ++seq) {
        const uint64_t seed = 0x5eed0000u + uint64_t(seq);
        std::mt19937 rng{uint32_t(seed)};
        HairMesh m = startMesh(rng);
        for (int step = 0; step < maxSteps; ++step) {
            const int op = int(rng() % 7);
            const int32_t B = int32_t(m.bundleCount());
            if (op <= 1 || m.faceCount() > 1500) {
                // Extrude a random non-empty subset of tip faces.
                auto tips = m.tipFaces();
                std::vector<int32_t> pick;
                for (int32_t f : tips)
                    if (rng() % 3 != 0) pick.push_back(f);
                if (pick.empty()) pick.push_back(tips[rng() % tips.size()]);
                ExtrudeOptions o;
                o.mode = ExtrudeOptions::Mode::Translate;
                o.translation =
                    Vec3(0.1 * double(int(rng() % 5) - 2), 0.05 * double(rng() % 3), 1.0);
                m.extrude(pick, o);
            } else if (op >= 5) {
                // Separate a vertex above the root (bundles then part on higher layers) or
                // insert a layer; these may refuse, and must then change nothing.
                const HairMesh before = m;
                try {
                    if (op == 5) {
                        const int32_t v = int32_t(rng() % m.vertexCount());
                        if (m.vertexLayers()[v] == 0) continue;
                        vertexSeparate(m, v);
                    } else {
                        const int32_t f = int32_t(rng() % m.faceCount());
                        if (m.face(f).layer == 0) continue;
                        std::vector<int32_t> one = {f};
                        layerInsert(m, one);
                    }
                    ++otherEdits;
                } catch (const Error& e) {
                    INFO(failure(seed, step, e.what()));
                    REQUIRE(m.hash() == before.hash());
                }
            } else if (op == 2) {
                // Move the vertices of one layer a little.
                auto pos = m.positions();
                for (std::size_t v = 0; v < pos.size(); ++v)
                    if (m.vertexLayers()[v] > 0) pos[v] += Vec3(0.0, 0.0, 0.01 * double(rng() % 7));
            } else if (m.faceCount() <= 1500) {
                const SubdivScheme scheme =
                    op == 3 ? SubdivScheme::CatmullClark : SubdivScheme::Loop;
                std::vector<int32_t> sel;
                const bool all = rng() % 3 == 0;
                for (int32_t b = 0; b < B; ++b)
                    if (all || rng() % 4 == 0) sel.push_back(b);
                if (sel.empty()) sel.push_back(int32_t(rng() % B));
                const HairMesh before = m;
                SubdivBundleMap map;
                try {
                    subdivide(m, scheme, sel, 1, &map);
                    ++subdivisions;
                } catch (const Error& e) {
                    ++refusals;
                    INFO(failure(seed, step, e.what()));
                    REQUIRE(scheme == SubdivScheme::Loop); // Catmull-Clark takes any bundles
                    REQUIRE(e.code() == ErrorCode::InvalidOperation);
                    REQUIRE(m.hash() == before.hash());
                    continue;
                }
                const std::string bad = checkPartial(before, m, sel, map, scheme);
                INFO(failure(seed, step, bad));
                REQUIRE(bad.empty());
            }
            auto problems = m.validate();
            INFO(failure(seed, step, problems.empty() ? std::string() : problems.front()));
            REQUIRE(problems.empty());
        }
        const std::string path = std::string(HAIRMESH_TEST_TMP) + "/subdiv_random.hmesh";
        saveMesh(m, path);
        HairMesh back = loadMesh(path);
        INFO(failure(seed, maxSteps, "save/load round trip differs"));
        REQUIRE(back == m);
    }
    CHECK(subdivisions > sequences);
    CHECK(refusals > 0);
    CHECK(otherEdits > sequences / 4);
}

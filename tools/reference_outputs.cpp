// SPDX-License-Identifier: Apache-2.0
// Prints one line per output of the library's main jobs on the bundled examples: every example
// mesh grown, styled with every bundled style, subdivided (Catmull-Clark, Loop) and solved, with
// 1 and 2 threads. Run it under HAIRMESH_SIMD=sse2 and avx2 and before/after a change: equal
// lines mean bit-for-bit equal outputs (scripts/reference-outputs.sh does that).
#include <hairmesh/hairmesh.hpp>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

using namespace hairmesh;

namespace {

uint64_t fnv(uint64_t h, const void* p, std::size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
    return h;
}
template <class T> uint64_t fnv(uint64_t h, const std::vector<T>& v) {
    return fnv(h, v.data(), v.size() * sizeof(T));
}
template <class T> uint64_t fnv(uint64_t h, const Buffer<T>& v) {
    return fnv(h, v.data(), v.size() * sizeof(T));
}

uint64_t strandsHash(const Strands& s) {
    uint64_t h = 1469598103934665603ull;
    h = fnv(h, s.offsets);
    h = fnv(h, s.points);
    h = fnv(h, s.widths);
    h = fnv(h, s.bundleIds);
    h = fnv(h, s.groupIds);
    h = fnv(h, s.weightOffsets);
    h = fnv(h, s.weights);
    h = fnv(h, s.rootPoints);
    return h;
}

void line(const std::string& what, uint64_t h) {
    std::printf("%-60s %016llx\n", what.c_str(), (unsigned long long)h);
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: reference_outputs REPO_ROOT\n");
        return 2;
    }
    const std::string root = argv[1];
    const char* meshes[] = {"short_cut", "ponytail", "two_locks", "tri_grid"};
    const char* styles[] = {"curly", "cylinders", "frizz_groups", "wavy_clumped", "wisps"};
    try {
        // A triangulated 12 x 12 grid, 4 layers: the Loop case (the examples are quads).
        std::vector<Vec3> gp;
        std::vector<int32_t> gs, gi;
        for (int j = 0; j <= 12; ++j)
            for (int i = 0; i <= 12; ++i) gp.push_back(Vec3(i, 0.1 * ((i * 7 + j * 3) % 5), j));
        for (int j = 0; j < 12; ++j)
            for (int i = 0; i < 12; ++i) {
                const int32_t a = j * 13 + i, b = a + 1, c = a + 14, d = a + 13;
                gs.insert(gs.end(), {3, 3});
                gi.insert(gi.end(), {a, b, c, a, c, d});
            }
        HairMesh tri = HairMesh::fromPolygons({gp.data(), gp.size()}, {gs.data(), gs.size()},
                                              {gi.data(), gi.size()});
        for (int k = 0; k < 4; ++k) tri.extrudeAll();
        for (int threads : {1, 2}) {
            setMaxThreads(threads);
            const std::string t = "/t" + std::to_string(threads);
            for (const char* name : meshes) {
                const HairMesh mesh = std::string(name) == "tri_grid"
                                          ? tri
                                          : loadMesh(root + "/examples/data/" + name + ".hmesh");
                const std::string m = std::string(name) + t;
                GrowOptions g;
                g.count = 20000;
                g.seed = 7;
                line(m + "/grow", strandsHash(grow(mesh, g)));
                GrowOptions p = g;
                p.count = 0;
                p.density = 400;
                p.poisson = true;
                line(m + "/grow-poisson", strandsHash(grow(mesh, p)));
                for (const char* style : styles) {
                    const StyleDocument doc =
                        readStyleDocument(root + "/examples/styles/" + style + ".json");
                    line(m + "/style/" + style, strandsHash(growWithDocument(mesh, doc, g)));
                }
                for (SubdivScheme scheme : {SubdivScheme::CatmullClark, SubdivScheme::Loop}) {
                    const std::string what = m + "/subdiv/" + std::to_string(int(scheme));
                    try {
                        HairMesh s = mesh;
                        SubdivBundleMap map;
                        EditResult r = subdivideAll(s, scheme, 2, &map);
                        uint64_t h = fnv(s.hash(), map.offsets);
                        h = fnv(fnv(fnv(fnv(h, r.vertexMap), r.faceMap), r.vertexOrigin),
                                r.faceOrigin);
                        line(what, h);
                    } catch (const Error& e) {
                        line(what + " refused: " + e.what(), 0);
                    }
                }
                {
                    HairMesh s = mesh;
                    SolveOptions o;
                    o.warmStart = false;
                    SolveResult r = relaxInternal(s, o);
                    line(m + "/solve-cold/" + std::to_string(r.state.iterations), s.hash());
                    for (Preconditioner pc : {Preconditioner::Jacobi, Preconditioner::Strand}) {
                        HairMesh q = mesh;
                        SolveOptions o2 = o;
                        o2.preconditioner = pc;
                        SolveResult r2 = relaxInternal(q, o2);
                        line(m + "/solve-pc" + std::to_string(int(pc)) + "/" +
                                 std::to_string(r2.state.iterations),
                             q.hash());
                    }
                    HairMesh e = mesh;
                    e.extrudeAll();
                    SolveResult r3 = relaxInternal(e, {});
                    line(m + "/extrude-solve/" + std::to_string(r3.state.iterations), e.hash());
                    Strands st = grow(e, g);
                    line(m + "/extrude-grow", strandsHash(st));
                }
            }
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "reference_outputs: %s\n", e.what());
        return 1;
    }
    return 0;
}

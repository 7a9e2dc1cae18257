// SPDX-License-Identifier: Apache-2.0
// Styling (issue 7): 1,000,000 strands of 32 points (pointsPerStrand = 32) styled with curl,
// frizz, clump and length, against growing the same strands unstyled, measured in the same run
// on the same mesh (the head of bench_grow: 10 layers). The target is style <= 3x grow.
// Extra rows: each operation alone, and the full eight-operation stack.
#include <hairmesh/hairmesh.hpp>
#include <hairmesh/style.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <ctime>
#include <vector>

using namespace hairmesh;
using Clock = std::chrono::steady_clock;

static HairMesh makeMesh()
{
    HairMesh m = readObj(std::string(HAIRMESH_BENCH_DATA) + "/head.obj", ObjOptions{{"scalp"}});
    ExtrudeOptions ex;
    ex.distance = 1.0;
    for (int i = 0; i < 9; ++i) m.extrudeAll(ex);
    return m;
}

static double ms(Clock::time_point a, Clock::time_point b)
{
    return std::chrono::duration<double, std::milli>(b - a).count();
}

// Process CPU time (all threads): on a shared, oversubscribed machine the work done is steadier
// than the wall clock.
static double cpuMs()
{
    timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

static double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

static Style stack4()
{
    Style s;
    s.seed = 1;
    StyleOp curl = makeStyleOp(StyleOpType::Curl);
    curl.radius = 0.2;
    curl.variation = 0.2;
    StyleOp frizz = makeStyleOp(StyleOpType::Frizz);
    StyleOp clump = makeStyleOp(StyleOpType::Clump);
    clump.clumps = 4;
    StyleOp length = makeStyleOp(StyleOpType::Length);
    length.fraction = 0.9;
    length.variation = 0.2;
    s.operations = {clump, curl, frizz, length};
    return s;
}

int main(int argc, char** argv)
{
    const std::size_t N = argc > 1 ? std::size_t(std::atoll(argv[1])) : 1000000;
    const int reps = 3;
    HairMesh mesh = makeMesh();
    GrowOptions o;
    o.count = int64_t(N);
    o.seed = 1;
    o.synthesis.pointsPerStrand = 32;
    const char* isa = std::getenv("HAIRMESH_SIMD");
    std::printf("mesh: %zu bundles, %d layers; %zu strands of 32 points; %d threads; median of %d; "
                "style code: %s\n\n",
                mesh.bundleCount(), mesh.layerCount(), N, maxThreads(), reps,
                isa && *isa ? isa : "the widest the CPU has (HAIRMESH_SIMD unset)");

    struct Row {
        const char* name;
        Style style;
    };
    std::vector<Row> rows;
    rows.push_back({"clump (4 leaders a bundle) + curl + frizz + length", stack4()});
    for (StyleOpType t :
         {StyleOpType::Curl, StyleOpType::Frizz, StyleOpType::Clump, StyleOpType::Length}) {
        Style s;
        StyleOp op = makeStyleOp(t);
        if (t == StyleOpType::Clump) op.clumps = 4;
        if (t == StyleOpType::Length) op.fraction = 0.9;
        s.operations = {op};
        static const char* names[] = {"curl alone", "wave",        "frizz alone",
                                      "noise",      "clump alone", "length alone"};
        rows.push_back({names[int(t)], s});
    }
    {
        Style s = stack4();
        for (StyleOpType t :
             {StyleOpType::Wave, StyleOpType::Noise, StyleOpType::Twist, StyleOpType::Strays})
            s.operations.insert(s.operations.end() - 1, makeStyleOp(t));
        rows.push_back({"all eight operations", s});
    }

    if (argc > 2) rows.resize(1);  // `bench_style N 1`: the four-operation stack only
    std::printf("| style | grow unstyled (ms) | apply style (ms) | style / grow | grow CPU (ms) | "
                "style CPU (ms) | CPU style / grow |\n"
                "|---|---:|---:|---:|---:|---:|---:|\n");
    for (const Row& r : rows) {
        std::vector<double> g, st, gc, sc;
        for (int k = 0; k < reps; ++k) {
            const double c0 = cpuMs();
            auto t0 = Clock::now();
            Strands s = grow(mesh, o);
            auto t1 = Clock::now();
            const double c1 = cpuMs();
            applyStyle(s, mesh, r.style);
            auto t2 = Clock::now();
            const double c2 = cpuMs();
            if (s.strandCount() != N) std::abort();
            g.push_back(ms(t0, t1));
            st.push_back(ms(t1, t2));
            gc.push_back(c1 - c0);
            sc.push_back(c2 - c1);
        }
        std::printf("| %s | %.0f | %.0f | %.2f | %.0f | %.0f | %.2f |\n", r.name, median(g),
                    median(st), median(st) / median(g), median(gc), median(sc),
                    median(sc) / median(gc));
        std::fflush(stdout);
    }
    return 0;
}

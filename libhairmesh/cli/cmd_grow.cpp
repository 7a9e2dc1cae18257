#include "cli/cli.hpp"

#include <hairmesh/style.hpp>

#include <glm/common.hpp>

#include <chrono>

using namespace hairmesh;
using namespace hairmesh::cli;

namespace {

int cmdGrow(int argc, char** argv)
{
    Args a = parse(argc, argv, 2, {"poisson"},
                   {"count", "density", "seed", "samples-per-segment", "points-per-strand", "spline", "root-width",
                    "tip-width", "threads", "output", "poisson-radius", "style"});
    if (a.has("help")) {
        std::printf(
            "usage: hairmesh grow MESH (--count N | --density D) [options] -o OUT.hair\n"
            "  --count N                 strands in all, spread over the root faces by area\n"
            "  --density D               strands per unit of root area (mesh units squared)\n"
            "  --seed S                  random seed (default 0); same seed, same output\n"
            "  --poisson                 Poisson-disk spacing of the roots\n"
            "  --poisson-radius R        spacing (default from count and area)\n"
            "  --samples-per-segment M   points per layer span (default 4)\n"
            "  --points-per-strand P     exactly P points a strand instead\n"
            "  --spline TYPE             centripetal (default), uniform or chordal\n"
            "  --root-width W, --tip-width W   diameters in mesh units (0.008, 0.002)\n"
            "  --threads T               worker threads (default: all cores)\n"
            "  --style FILE.json         style, hair groups, wisps or cylinders (docs/styling.md)\n");
        return 0;
    }
    if (a.positional.size() != 1 || !a.has("output")) throw Usage("grow needs MESH and -o OUT.hair");
    if (!a.has("count") && !a.has("density") && !a.has("style")) throw Usage("grow needs --count or --density");
    GrowOptions g;
    g.count = a.integer("count", 0);
    g.density = a.num("density", 0.0);
    long long seed = a.integer("seed", 0);
    g.seed = uint64_t(seed);
    g.poisson = a.has("poisson");
    g.poissonRadius = a.num("poisson-radius", 0.0);
    g.synthesis.samplesPerSegment = int32_t(a.integer("samples-per-segment", 4));
    g.synthesis.pointsPerStrand = int32_t(a.integer("points-per-strand", 0));
    g.synthesis.rootWidth = float(a.num("root-width", 0.008));
    g.synthesis.tipWidth = float(a.num("tip-width", 0.002));
    std::string sp = a.str("spline", "centripetal");
    if (sp == "centripetal") g.synthesis.spline = SplineType::Centripetal;
    else if (sp == "uniform") g.synthesis.spline = SplineType::Uniform;
    else if (sp == "chordal") g.synthesis.spline = SplineType::Chordal;
    else throw Usage("--spline must be centripetal, uniform or chordal");
    long long threads = a.integer("threads", 0);
    if (threads < 0) throw Usage("--threads must be >= 0");
    if (threads > 0) setMaxThreads(int(threads));
    g.progress = terminalProgress("grow");

    HairMesh m = openMesh(a.positional[0]);
    auto t0 = std::chrono::steady_clock::now();
    // Read the style before growing, so a bad file fails fast.
    StyleDocument doc;
    if (a.has("style")) doc = readStyleDocument(a.str("style"));
    Strands s = a.has("style") ? growWithDocument(m, doc, g) : grow(m, g);
    auto t1 = std::chrono::steady_clock::now();
    if (s.strandCount() == 0) throw std::runtime_error("no strands grown (does the mesh have layers above the root?)");
    std::string out = a.str("output");
    if (!endsWith(out, ".hair")) throw Usage("the output must be a .hair file");
    writeHair(s, out);
    std::printf("wrote %s: %zu strands, %zu points (grown in %.1f ms)\n", out.c_str(), s.strandCount(), s.pointCount(),
                std::chrono::duration<double, std::milli>(t1 - t0).count());
    return 0;
}

Command registration("grow", "sample roots and trace strands, write .hair", cmdGrow);

} // namespace

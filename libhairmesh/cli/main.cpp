// hairmesh: the command-line front end. Every command takes --help; errors print one line and
// exit non-zero (1: the operation failed, 2: bad usage).
#include <hairmesh/hairmesh.hpp>

#include <glm/common.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

using namespace hairmesh;

namespace {

struct Usage : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Parsed "--name value" / "--flag" arguments plus positionals.
struct Args {
    std::vector<std::string> positional;
    std::map<std::string, std::string> opts;
    bool has(const std::string& k) const { return opts.count(k) != 0; }
    std::string str(const std::string& k, const std::string& def = "") const
    {
        auto it = opts.find(k);
        return it == opts.end() ? def : it->second;
    }
    double num(const std::string& k, double def) const
    {
        if (!has(k)) return def;
        const std::string& s = opts.at(k);
        char* end = nullptr;
        double v = std::strtod(s.c_str(), &end);
        if (s.empty() || *end != '\0') throw Usage("--" + k + " expects a number, not '" + s + "'");
        return v;
    }
    long long integer(const std::string& k, long long def) const
    {
        if (!has(k)) return def;
        const std::string& s = opts.at(k);
        char* end = nullptr;
        long long v = std::strtoll(s.c_str(), &end, 10);
        if (s.empty() || *end != '\0') throw Usage("--" + k + " expects an integer, not '" + s + "'");
        return v;
    }
};

Args parse(int argc, char** argv, int first, const std::vector<std::string>& flags, const std::vector<std::string>& valued)
{
    Args a;
    for (int i = first; i < argc; ++i) {
        std::string s = argv[i];
        if (s == "-o") s = "--output";
        if (s == "-h") s = "--help";
        if (s.rfind("--", 0) == 0 && s.size() > 2) {
            std::string k = s.substr(2), v;
            auto eq = k.find('=');
            if (eq != std::string::npos) { v = k.substr(eq + 1); k = k.substr(0, eq); }
            bool isFlag = k == "help";
            for (auto& f : flags) isFlag = isFlag || f == k;
            bool isValued = false;
            for (auto& f : valued) isValued = isValued || f == k;
            if (!isFlag && !isValued) throw Usage("unknown option --" + k);
            if (isValued && eq == std::string::npos) {
                if (i + 1 >= argc) throw Usage("--" + k + " needs a value");
                v = argv[++i];
            }
            a.opts[k] = v;
        } else {
            a.positional.push_back(s);
        }
    }
    return a;
}

bool endsWith(const std::string& s, const std::string& e)
{
    return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

HairMesh openMesh(const std::string& path, const std::vector<std::string>& groups = {})
{
    if (endsWith(path, ".obj") || endsWith(path, ".OBJ")) {
        ObjOptions o;
        o.groups = groups;
        return readObj(path, o);
    }
    return loadMesh(path);
}

ProgressFn terminalProgress(const char* what)
{
    if (!isatty(STDERR_FILENO)) return {};
    return [what, last = -1](double f) mutable {
        int pct = int(f * 100.0);
        if (pct != last) {
            std::fprintf(stderr, "\r%s: %3d%%", what, pct);
            if (pct >= 100) std::fprintf(stderr, "\n");
            last = pct;
        }
        return true;
    };
}

const char* kMainHelp =
    "usage: hairmesh <command> [options]\n"
    "\n"
    "commands:\n"
    "  info MESH          counts, layers, bounds and vertex classes of a hair mesh\n"
    "  validate MESH      list every violation of the hair-mesh constraints (exit 1 if any)\n"
    "  new SCALP.obj      make a hair mesh from a scalp OBJ, optionally extruded\n"
    "  grow MESH          sample roots and trace strands, write .hair\n"
    "\n"
    "MESH is a native .hmesh file or a scalp .obj. 'hairmesh <command> --help' for details.\n";

int cmdInfo(int argc, char** argv)
{
    Args a = parse(argc, argv, 2, {}, {"group"});
    if (a.has("help") ) {
        std::printf("usage: hairmesh info MESH [--group NAME]\n  Prints counts, layers, bounds and vertex classes.\n");
        return 0;
    }
    if (a.positional.size() != 1) throw Usage("info needs one MESH");
    HairMesh m = openMesh(a.positional[0], a.has("group") ? std::vector<std::string>{a.str("group")} : std::vector<std::string>{});
    auto cls = m.classifyVertices();
    std::size_t root = 0, ext = 0, in = 0;
    for (auto c : cls) (c == VertexClass::Root ? root : c == VertexClass::External ? ext : in)++;
    Vec3 lo(1e300), hi(-1e300);
    for (const Vec3& p : m.positions()) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    std::printf("file:      %s\n", a.positional[0].c_str());
    std::printf("vertices:  %zu (root %zu, external %zu, internal %zu)\n", m.vertexCount(), root, ext, in);
    std::printf("bundles:   %zu\n", m.bundleCount());
    std::printf("faces:     %zu\n", m.faceCount());
    std::printf("layers:    %d\n", m.layerCount());
    if (m.vertexCount())
        std::printf("bounds:    (%g, %g, %g) - (%g, %g, %g)\n", lo.x, lo.y, lo.z, hi.x, hi.y, hi.z);
    std::printf("valid:     %s\n", m.validate().empty() ? "yes" : "no");
    return 0;
}

int cmdValidate(int argc, char** argv)
{
    Args a = parse(argc, argv, 2, {}, {});
    if (a.has("help")) {
        std::printf("usage: hairmesh validate MESH\n  Lists every violation of the paper's constraints; exit status 1 if any.\n");
        return 0;
    }
    if (a.positional.size() != 1) throw Usage("validate needs one MESH");
    // The loaders validate and refuse an invalid mesh with its violations listed.
    std::vector<std::string> errs;
    try {
        HairMesh m = openMesh(a.positional[0]);
        errs = m.validate();
    } catch (const Error& e) {
        if (e.code() != ErrorCode::InvalidMesh && e.code() != ErrorCode::Parse) throw;
        errs.push_back(e.what());
    }
    for (auto& e : errs) std::printf("%s\n", e.c_str());
    if (errs.empty()) std::printf("%s: valid\n", a.positional[0].c_str());
    return errs.empty() ? 0 : 1;
}

int cmdNew(int argc, char** argv)
{
    Args a = parse(argc, argv, 2, {}, {"group", "extrude", "distance", "output"});
    if (a.has("help")) {
        std::printf("usage: hairmesh new SCALP.obj [--group NAME] [--extrude LAYERS] [--distance D] -o OUT.hmesh\n"
                    "  Root layer from the OBJ's faces (in group NAME only, if given), then LAYERS extrusions\n"
                    "  of every tip face by D (default 1) along the vertex normals.\n");
        return 0;
    }
    if (a.positional.size() != 1 || !a.has("output")) throw Usage("new needs SCALP.obj and -o OUT");
    ObjOptions o;
    if (a.has("group")) o.groups.push_back(a.str("group"));
    HairMesh m = readObj(a.positional[0], o);
    long long layers = a.integer("extrude", 0);
    if (layers < 0 || layers > 10000) throw Usage("--extrude must be in [0, 10000]");
    ExtrudeOptions ex;
    ex.distance = a.num("distance", 1.0);
    for (long long i = 0; i < layers; ++i) m.extrudeAll(ex);
    saveMesh(m, a.str("output"));
    std::printf("wrote %s: %zu vertices, %zu bundles, %d layers\n", a.str("output").c_str(), m.vertexCount(), m.bundleCount(), m.layerCount());
    return 0;
}

int cmdGrow(int argc, char** argv)
{
    Args a = parse(argc, argv, 2, {"poisson"},
                   {"count", "density", "seed", "samples-per-segment", "points-per-strand", "spline", "root-width",
                    "tip-width", "threads", "output", "poisson-radius"});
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
            "  --threads T               worker threads (default: all cores)\n");
        return 0;
    }
    if (a.positional.size() != 1 || !a.has("output")) throw Usage("grow needs MESH and -o OUT.hair");
    if (!a.has("count") && !a.has("density")) throw Usage("grow needs --count or --density");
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
    Strands s = grow(m, g);
    auto t1 = std::chrono::steady_clock::now();
    if (s.strandCount() == 0) throw std::runtime_error("no strands grown (does the mesh have layers above the root?)");
    std::string out = a.str("output");
    if (!endsWith(out, ".hair")) throw Usage("the output must be a .hair file");
    writeHair(s, out);
    std::printf("wrote %s: %zu strands, %zu points (grown in %.1f ms)\n", out.c_str(), s.strandCount(), s.pointCount(),
                std::chrono::duration<double, std::milli>(t1 - t0).count());
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    if (argc < 2) { std::fputs(kMainHelp, stderr); return 2; }
    std::string cmd = argv[1];
    try {
        if (cmd == "--help" || cmd == "-h" || cmd == "help") { std::fputs(kMainHelp, stdout); return 0; }
        if (cmd == "--version") { std::printf("hairmesh %s\n", HM_VERSION_STRING); return 0; }
        if (cmd == "info") return cmdInfo(argc, argv);
        if (cmd == "validate") return cmdValidate(argc, argv);
        if (cmd == "new") return cmdNew(argc, argv);
        if (cmd == "grow") return cmdGrow(argc, argv);
        throw Usage("unknown command '" + cmd + "' (try hairmesh --help)");
    } catch (const Usage& e) {
        std::fprintf(stderr, "hairmesh: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        // One line: the first line of the message.
        std::string msg = e.what();
        auto nl = msg.find('\n');
        if (nl != std::string::npos) msg = msg.substr(0, nl);
        std::fprintf(stderr, "hairmesh: error: %s\n", msg.c_str());
        return 1;
    }
}

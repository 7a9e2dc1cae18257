// SPDX-License-Identifier: Apache-2.0
// The POV-Ray exporter plugin, checked by rendering its output with the real POV-Ray 3.7 (Debian's
// povray, headless, 160x120) and comparing the image with the strands projected here through
// POV-Ray's documented perspective camera: horizontal field of view 'angle', image aspect from
// |right| / |up|, 'look_at' with 'sky', and 'right -x*aspect' for a right-handed view.
#include <catch2/catch.hpp>

#include <hairmesh/hairmesh.hpp>
#include <hairmesh/plugins.hpp>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

using namespace hairmesh;

namespace {

const int kW = 160, kH = 120;

struct Image {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;
    const unsigned char* at(int x, int y) const { return &rgb[3 * (std::size_t(y) * width + x)]; }
};

// Binary PPM (P6, maxval 255) with '#' comments, as POV-Ray writes with +FP.
Image readPpm(const std::string& path)
{
    std::ifstream f(path, std::ios::binary);
    REQUIRE(f.good());
    std::string magic;
    f >> magic;
    REQUIRE(magic == "P6");
    auto next = [&]() {
        int v = -1;
        while (f >> std::ws && f.peek() == '#') {
            std::string line;
            std::getline(f, line);
        }
        f >> v;
        return v;
    };
    Image im;
    im.width = next();
    im.height = next();
    int maxval = next();
    REQUIRE(maxval == 255);
    f.get(); // the single whitespace before the raster
    im.rgb.resize(std::size_t(im.width) * im.height * 3);
    f.read(reinterpret_cast<char*>(im.rgb.data()), std::streamsize(im.rgb.size()));
    REQUIRE(f.gcount() == std::streamsize(im.rgb.size()));
    return im;
}

struct Camera {
    Vec3 location{0.0}, lookAt{0.0}, sky{0, 1, 0};
    double aspect = 0, angle = 0;
};

Vec3 parseVec(const std::string& s)
{
    Vec3 v;
    REQUIRE(std::sscanf(s.c_str(), "<%lf,%lf,%lf>", &v.x, &v.y, &v.z) == 3);
    return v;
}

// The camera block as written in the scene (the test does not recompute the plugin's framing).
Camera parseCamera(const std::string& path)
{
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    std::string text = ss.str();
    std::smatch m;
    Camera c;
    REQUIRE(std::regex_search(text, m, std::regex("location (<[^>]*>)")));
    c.location = parseVec(m[1]);
    REQUIRE(std::regex_search(text, m, std::regex("look_at (<[^>]*>)")));
    c.lookAt = parseVec(m[1]);
    REQUIRE(std::regex_search(text, m, std::regex("sky (<[^>]*>)")));
    c.sky = parseVec(m[1]);
    REQUIRE(std::regex_search(text, m, std::regex("right -x\\*([0-9.eE+-]+)")));
    c.aspect = std::stod(m[1]);
    REQUIRE(std::regex_search(text, m, std::regex("angle ([0-9.eE+-]+)")));
    c.angle = std::stod(m[1]);
    return c;
}

// Pixel coordinates (x right, y down, pixel centres at +0.5) of a world point; mirror flips the
// handedness (what a left-handed camera would show).
bool project(const Camera& c, const Vec3& p, double& px, double& py, bool mirror = false)
{
    Vec3 fwd = glm::normalize(c.lookAt - c.location);
    Vec3 right = glm::normalize(glm::cross(fwd, c.sky));
    if (mirror) right = -right;
    Vec3 up = glm::cross(right, fwd);
    Vec3 d = p - c.location;
    double z = glm::dot(d, fwd);
    if (z <= 0) return false;
    double t = std::tan(0.5 * c.angle * M_PI / 180.0);
    double nx = glm::dot(d, right) / (z * t);
    double ny = glm::dot(d, up) / (z * t / c.aspect);
    px = 0.5 * (nx + 1.0) * kW;
    py = 0.5 * (1.0 - ny) * kH;
    return true;
}

bool isHair(const Image& im, int x, int y)
{
    // The background is white; hair is a dark brown however it is lit.
    const unsigned char* p = im.at(x, y);
    return p[0] < 200 || p[1] < 200 || p[2] < 200;
}

std::string readText(const std::string& path)
{
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

std::string tmp(const std::string& name)
{
    return std::string(HAIRMESH_TEST_TMP) + "/" + name;
}

int render(const std::string& pov, const std::string& ppm)
{
    std::string cmd = std::string(HM_POVRAY) + " +I" + pov + " +O" + ppm + " +FP +W" +
                      std::to_string(kW) + " +H" + std::to_string(kH) + " -D +WT2 -V > " + ppm +
                      ".log 2>&1";
    return std::system(cmd.c_str());
}

struct Projection {
    std::vector<std::pair<double, double>> samples; // along every projected segment
    std::vector<unsigned char> near;                // pixels within 2 px of a segment
    int outside = 0;                                // strand points outside the frame
};

Projection projectStrands(const Camera& cam, const Strands& s, bool mirror)
{
    Projection pr;
    pr.near.assign(std::size_t(kW) * kH, 0);
    for (std::size_t i = 0; i < s.strandCount(); ++i) {
        for (int64_t k = s.offsets[i]; k + 1 < s.offsets[i + 1]; ++k) {
            Vec3 a(s.points[3 * k], s.points[3 * k + 1], s.points[3 * k + 2]);
            Vec3 b(s.points[3 * k + 3], s.points[3 * k + 4], s.points[3 * k + 5]);
            double ax, ay, bx, by;
            REQUIRE(project(cam, a, ax, ay, mirror));
            REQUIRE(project(cam, b, bx, by, mirror));
            if (ax < 0 || ax >= kW || ay < 0 || ay >= kH) ++pr.outside;
            int n = 1 + int(std::hypot(bx - ax, by - ay) * 2);
            for (int j = 0; j <= n; ++j) {
                double t = double(j) / n, x = ax + t * (bx - ax), y = ay + t * (by - ay);
                pr.samples.emplace_back(x, y);
                for (int dy = -2; dy <= 2; ++dy)
                    for (int dx = -2; dx <= 2; ++dx) {
                        int X = int(std::floor(x)) + dx, Y = int(std::floor(y)) + dy;
                        if (X >= 0 && X < kW && Y >= 0 && Y < kH)
                            pr.near[std::size_t(Y) * kW + X] = 1;
                    }
            }
        }
    }
    return pr;
}

// Fraction of projected samples that land on (or next to) a hair pixel.
double hitFraction(const Image& im, const Projection& pr)
{
    std::size_t hit = 0, total = 0;
    for (auto& [x, y] : pr.samples) {
        int X = int(std::floor(x)), Y = int(std::floor(y));
        if (X < 1 || X >= kW - 1 || Y < 1 || Y >= kH - 1) continue;
        ++total;
        bool any = false;
        for (int dy = -1; dy <= 1 && !any; ++dy)
            for (int dx = -1; dx <= 1 && !any; ++dx)
                any = isHair(im, X + dx, Y + dy);
        hit += any;
    }
    return total ? double(hit) / double(total) : 0.0;
}

// Fraction of hair pixels that lie within 2 px of a projected strand.
double explainedFraction(const Image& im, const Projection& pr, std::size_t* hairPixels)
{
    std::size_t hair = 0, explained = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
            if (isHair(im, x, y)) {
                ++hair;
                explained += pr.near[std::size_t(y) * kW + x];
            }
    *hairPixels = hair;
    return hair ? double(explained) / double(hair) : 0.0;
}

struct Groom {
    HairMesh mesh;
    Strands strands;
};

Groom ponytail(int64_t count)
{
    Groom g;
    g.mesh = loadMesh(std::string(HAIRMESH_TEST_DATA) + "/ponytail.hmesh");
    GrowOptions o;
    o.count = count;
    o.seed = 3;
    g.strands = grow(g.mesh, o);
    return g;
}

PluginRef loadPovray(PluginRegistry& reg)
{
    return reg.load(std::string(HM_PLUGIN_DIR) + "/povray.so");
}

} // namespace

TEST_CASE("povray: a rendered scene shows hair exactly where the strands project", "[povray]")
{
    Groom g = ponytail(300);
    PluginRegistry reg;
    loadPovray(reg);
    ExportOptions o;
    // Seen from the side, the ponytail is far from mirror-symmetric; widths raised to ~2 pixels.
    o.options = {{"scalp", "0"}, {"azimuth", "70"}, {"min-radius", "0.12"}};
    const std::string pov = tmp("povray_ponytail.pov"), ppm = tmp("povray_ponytail.ppm");
    std::remove(ppm.c_str());
    reg.exportFile(pov, &g.strands, &g.mesh, o);
    REQUIRE(render(pov, ppm) == 0);
    Image im = readPpm(ppm);
    REQUIRE(im.width == kW);
    REQUIRE(im.height == kH);

    Camera cam = parseCamera(pov);
    Projection pr = projectStrands(cam, g.strands, false);
    std::size_t hair = 0;
    double explained = explainedFraction(im, pr, &hair);
    double hits = hitFraction(im, pr);
    INFO("hair pixels " << hair << ", hits " << hits << ", explained " << explained);
    std::printf("povray render check: %zu hair pixels, %.3f of projected samples on hair, %.3f of "
                "hair pixels "
                "within 2 px of a strand\n",
                hair, hits, explained);
    // Not blank, and the camera frames every strand point.
    CHECK(hair > 300);
    CHECK(hair < std::size_t(kW * kH) / 2);
    CHECK(pr.outside == 0);
    CHECK(hits > 0.95);
    CHECK(explained > 0.97);

    // The same check with the handedness flipped fails: the test can tell a mirrored scene.
    Projection mirrored = projectStrands(cam, g.strands, true);
    std::size_t hairM = 0;
    double mirroredExplained = explainedFraction(im, mirrored, &hairM);
    std::printf("povray render check, mirrored projection: %.3f of hair pixels explained\n",
                mirroredExplained);
    CHECK(mirroredExplained < 0.8);
}

TEST_CASE("povray: sphere sweeps, subsets and the scalp render", "[povray]")
{
    Groom g = ponytail(400);
    PluginRegistry reg;
    loadPovray(reg);
    const std::string pov = tmp("povray_sweep.pov"), ppm = tmp("povray_sweep.ppm");
    ExportOptions o;
    o.options = {{"primitive", "sweep"}, {"max-strands", "40"},  {"point-step", "2"},
                 {"scalp", "0"},         {"min-radius", "0.12"}, {"azimuth", "70"}};
    reg.exportFile(pov, &g.strands, &g.mesh, o);
    std::ifstream f(pov);
    std::stringstream ss;
    ss << f.rdbuf();
    std::string text = ss.str();
    // 400 strands, at most 40 exported: every 10th.
    std::size_t sweeps = 0;
    for (std::size_t p = text.find("sphere_sweep"); p != std::string::npos;
         p = text.find("sphere_sweep", p + 1))
        ++sweeps;
    CHECK(sweeps == 40);
    CHECK(text.find("cone {") == std::string::npos);
    REQUIRE(render(pov, ppm) == 0);
    Image im = readPpm(ppm);
    Strands subset;
    for (std::size_t i = 0; i < g.strands.strandCount(); i += 10) {
        for (int64_t k = g.strands.offsets[i]; k < g.strands.offsets[i + 1]; ++k)
            for (int c = 0; c < 3; ++c)
                subset.points.push_back(g.strands.points[3 * k + c]);
        subset.offsets.push_back(int64_t(subset.points.size() / 3));
    }
    Projection pr = projectStrands(parseCamera(pov), subset, false);
    CHECK(hitFraction(im, pr) > 0.9);

    // With the scalp (mesh2 of the root layer).
    const std::string pov2 = tmp("povray_scalp.pov"), ppm2 = tmp("povray_scalp.ppm");
    o.options = {
        {"max-strands", "40"}, {"min-radius", "0.12"}, {"azimuth", "70"}, {"elevation", "30"}};
    reg.exportFile(pov2, &g.strands, &g.mesh, o);
    CHECK(readText(pov2).find("#declare HM_Scalp = mesh2") != std::string::npos);
    REQUIRE(render(pov2, ppm2) == 0);
    Image im2 = readPpm(ppm2);
    Camera cam2 = parseCamera(pov2);
    // The centre of every root face that faces the camera shows the scalp (or hair in front of it).
    std::size_t seen = 0, covered = 0;
    for (std::size_t b = 0; b < g.mesh.bundleCount(); ++b) {
        auto f = g.mesh.bundleFace(int32_t(b), 0);
        Vec3 c(0.0);
        for (int32_t v : f)
            c += g.mesh.positions()[v];
        c /= double(f.size());
        double x, y;
        REQUIRE(project(cam2, c, x, y));
        if (x < 0 || x >= kW || y < 0 || y >= kH) continue;
        ++seen;
        const unsigned char* p = im2.at(int(x), int(y));
        covered += p[0] != 255 || p[1] != 255 || p[2] != 255;
    }
    INFO("root face centres in view: " << seen << ", covered: " << covered);
    CHECK(seen >= g.mesh.bundleCount() / 2);
    CHECK(covered >= seen * 9 / 10);
    std::size_t white = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const unsigned char* p = im2.at(x, y);
            white += p[0] == 255 && p[1] == 255 && p[2] == 255;
        }
    CHECK(white > std::size_t(kW * kH) / 2);
}

TEST_CASE("povray: an include file works in a user's own scene", "[povray]")
{
    Groom g = ponytail(100);
    PluginRegistry reg;
    loadPovray(reg);
    const std::string inc = tmp("povray_groom.inc");
    ExportOptions io;
    io.options = {{"min-radius", "0.15"}};
    reg.exportFile(inc, &g.strands, &g.mesh, io);
    std::ifstream f(inc);
    std::stringstream ss;
    ss << f.rdbuf();
    // Declarations only: no camera, no #version.
    CHECK(ss.str().find("camera") == std::string::npos);
    CHECK(ss.str().find("#declare HM_Hair = union") != std::string::npos);
    CHECK(ss.str().find("#declare HM_Scalp = mesh2") != std::string::npos);
    const std::string scene = tmp("povray_user.pov"), ppm = tmp("povray_user.ppm");
    {
        std::ofstream s(scene);
        s << "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n"
          << "#declare HM_Hair_Texture = texture { pigment { color rgb <0.9,0.1,0.1> } }\n"
          << "#include \"" << inc << "\"\n"
          << "camera { location <0,-5,60> look_at <0,-5,0> right -x*4/3 angle 40 }\n"
          << "light_source { <20,20,60> color rgb 1 }\nbackground { color rgb 1 }\n"
          << "object { HM_Hair }\n";
    }
    REQUIRE(render(scene, ppm) == 0);
    Image im = readPpm(ppm);
    // The user's texture wins (#ifndef in the include): red pixels.
    std::size_t red = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const unsigned char* p = im.at(x, y);
            red += p[0] > 2 * p[1] + 20 && p[0] > 2 * p[2] + 20;
        }
    CHECK(red > 50);
}

TEST_CASE("povray: bad options are refused with a message and no file", "[povray]")
{
    Groom g = ponytail(10);
    PluginRegistry reg;
    loadPovray(reg);
    const std::string pov = tmp("povray_bad.pov");
    std::remove(pov.c_str());
    for (auto opt : std::vector<std::pair<std::string, std::string>>{{"mode", "movie"},
                                                                     {"strand-step", "0"},
                                                                     {"point-step", "x"},
                                                                     {"color", "1,2"},
                                                                     {"angle", "nan"},
                                                                     {"width-scale", "-1"},
                                                                     {"colour", "1,1,1"}}) {
        ExportOptions o;
        o.options = {opt};
        try {
            reg.exportFile(pov, &g.strands, &g.mesh, o);
            FAIL("accepted " << opt.first << "=" << opt.second);
        } catch (const Error& e) {
            CHECK(e.code() == ErrorCode::InvalidArgument);
            CHECK(std::string(e.what()).find(opt.first) != std::string::npos);
        }
        std::ifstream f(pov);
        CHECK_FALSE(f.good());
    }
    // Strands are required; an unwritable folder is an I/O error.
    CHECK_THROWS_AS(reg.exportFile(pov, nullptr, &g.mesh, {}), Error);
    try {
        reg.exportFile("/nonexistent-folder/x.pov", &g.strands, nullptr, {});
        FAIL("wrote into a missing folder");
    } catch (const Error& e) {
        CHECK(e.code() == ErrorCode::Io);
    }
}

TEST_CASE("povray: a FIFO at the output path is refused and left as it was", "[povray]")
{
    Groom g = ponytail(10);
    PluginRegistry reg;
    loadPovray(reg);
    // A folder of this test's own, so that nothing else is in it.
    std::string dir = tmp("povray_fifo.XXXXXX");
    REQUIRE(mkdtemp(&dir[0]) != nullptr);
    const std::string fifo = dir + "/groom.pov";
    REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
    try {
        reg.exportFile(fifo, &g.strands, &g.mesh, {});
        FAIL("replaced a FIFO");
    } catch (const Error& e) {
        CHECK(e.code() == ErrorCode::Io);
        CHECK(std::string(e.what()).find(fifo + ": refusing to replace it: it is a FIFO") !=
              std::string::npos);
    }
    struct stat st;
    REQUIRE(lstat(fifo.c_str(), &st) == 0);
    CHECK(S_ISFIFO(st.st_mode));
    std::size_t others = 0;
    if (DIR* d = opendir(dir.c_str())) {
        while (dirent* e = readdir(d))
            others += std::string(e->d_name) != "." && std::string(e->d_name) != ".." &&
                      std::string(e->d_name) != "groom.pov";
        closedir(d);
    }
    CHECK(others == 0); // no temporary left behind
}

TEST_CASE("povray: hairmesh grow -o out.pov writes a scene POV-Ray renders", "[povray][cli]")
{
    const std::string pov = tmp("povray_cli.pov"), ppm = tmp("povray_cli.ppm");
    std::remove(pov.c_str());
    std::string cmd = std::string(HAIRMESH_CLI) + " grow " + HAIRMESH_TEST_DATA +
                      "/two_locks.hmesh --count 200 -o " + pov + " --options min-radius=0.1 > " +
                      pov + ".log 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    REQUIRE(render(pov, ppm) == 0);
    Image im = readPpm(ppm);
    std::size_t hair = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
            hair += isHair(im, x, y);
    CHECK(hair > 200);
}

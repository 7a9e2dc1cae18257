// SPDX-License-Identifier: Apache-2.0
// The usd and mitsuba exporter plugins from C++, without a USD library or Mitsuba: the .usda
// text read back by a small independent parser here (the cage's double primvar gives back the
// exact mesh; curve counts add up to the points), refused options, FIFOs, and cancellation
// leaving every file as it was. usd-core and Mitsuba themselves read the files in pytest
// (python/tests/test_usd.py, test_mitsuba.py).
#include <catch2/catch.hpp>

#include <hairmesh/hairmesh.hpp>
#include <hairmesh/plugins.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

using namespace hairmesh;

namespace {

std::string tmp(const std::string& name)
{
    return std::string(HAIRMESH_TEST_TMP) + "/exchange_" + name;
}

std::string slurp(const std::string& path)
{
    std::ifstream f(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
}

// The numbers of the array value `name = [...]` after position `from` (each '(' ... ')' tuple
// flattened), read with strtod: an independent reading of the .usda text.
std::vector<double> usdArray(const std::string& text, const std::string& name, std::size_t from = 0)
{
    std::size_t at = text.find(name + " = [", from);
    REQUIRE(at != std::string::npos);
    at += name.size() + 4;
    const std::size_t end = text.find(']', at);
    std::vector<double> out;
    const char* p = text.c_str() + at;
    const char* stop = text.c_str() + end;
    while (p < stop) {
        if (*p == '(' || *p == ')' || *p == ',' || *p == ' ') {
            ++p;
            continue;
        }
        char* e = nullptr;
        out.push_back(std::strtod(p, &e));
        if (e == p) FAIL(name << ": not a number at '" << std::string(p, 10) << "'");
        p = e;
    }
    return out;
}

std::size_t count(const std::string& text, const std::string& what)
{
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
        ++n;
    return n;
}

struct Groom {
    HairMesh mesh;
    Strands strands;
};

Groom grouped()
{
    Groom g;
    g.mesh = loadMesh(std::string(HAIRMESH_TEST_DATA) + "/short_cut.hmesh");
    g.mesh.setUnits(Units::Millimetres);
    std::vector<int32_t> groups(g.mesh.bundleCount());
    for (std::size_t b = 0; b < groups.size(); ++b)
        groups[b] = int32_t(b % 3) - 1;
    g.mesh.setGroups({"fringe", "crown"}, groups);
    GrowOptions o;
    o.count = 300;
    o.seed = 2;
    o.synthesis.pointsPerStrand = 6;
    g.strands = grow(g.mesh, o);
    return g;
}

PluginRef load(PluginRegistry& reg, const char* name)
{
    return reg.load(std::string(HM_PLUGIN_DIR) + "/" + name + ".so");
}

int tempFilesIn(const std::string& dir)
{
    int n = 0;
    if (DIR* d = opendir(dir.c_str())) {
        while (dirent* e = readdir(d))
            if (std::strstr(e->d_name, ".tmp.")) ++n;
        closedir(d);
    }
    return n;
}

} // namespace

TEST_CASE("usd plugin: groups as prims, counts, units, and the cage's exact positions",
          "[exchange][usd]")
{
    Groom g = grouped();
    PluginRegistry reg;
    load(reg, "usd");
    const std::string path = tmp("groom.usda");
    reg.exportFile(path, &g.strands, &g.mesh, {});
    const std::string text = slurp(path);
    CHECK(text.rfind("#usda 1.0\n", 0) == 0);
    CHECK(text.find("metersPerUnit = 0.001") != std::string::npos);
    CHECK(text.find("upAxis = \"Y\"") != std::string::npos);
    // Three prims: the two groups and the bundles in none.
    CHECK(count(text, "def BasisCurves") == 3);
    for (const char* prim : {"\"fringe\"", "\"crown\"", "\"ungrouped\""})
        CHECK(text.find(std::string("def BasisCurves ") + prim) != std::string::npos);
    // Over all prims the curve counts add up to the strands' points, and the points too.
    double curves = 0, points = 0;
    for (std::size_t at = text.find("def BasisCurves"); at != std::string::npos;
         at = text.find("def BasisCurves", at + 1)) {
        const auto counts = usdArray(text, "int[] curveVertexCounts", at);
        double here = 0;
        for (double c : counts)
            here += c;
        CHECK(usdArray(text, "point3f[] points", at).size() == 3 * std::size_t(here));
        CHECK(usdArray(text, "float[] widths", at).size() == std::size_t(here));
        curves += double(counts.size());
        points += here;
    }
    CHECK(curves == double(g.strands.strandCount()));
    CHECK(points == double(g.strands.pointCount()));
    // The cage: the double primvar reads back to the exact positions, the corners to corners.
    const std::size_t cage = text.find("def Mesh \"Cage\"");
    REQUIRE(cage != std::string::npos);
    const auto exact = usdArray(text, "double3[] primvars:hairmesh:positions", cage);
    REQUIRE(exact.size() == 3 * g.mesh.vertexCount());
    bool same = true;
    for (std::size_t v = 0; v < g.mesh.vertexCount(); ++v) {
        const Vec3 p = g.mesh.positions()[v];
        same = same && exact[3 * v] == p.x && exact[3 * v + 1] == p.y && exact[3 * v + 2] == p.z;
    }
    CHECK(same);
    const auto corners = usdArray(text, "int[] faceVertexIndices", cage);
    REQUIRE(corners.size() == g.mesh.cornerCount());
    for (std::size_t c = 0; c < corners.size(); ++c)
        if (corners[c] != g.mesh.corners()[c]) FAIL("corner " << c);
    CHECK(count(text, "def GeomSubset \"layer_") == std::size_t(g.mesh.layerCount()));
}

TEST_CASE("usd and mitsuba plugins: bad options are refused and nothing is written", "[exchange]")
{
    Groom g = grouped();
    PluginRegistry reg;
    load(reg, "usd");
    load(reg, "mitsuba");
    const std::vector<std::pair<std::string, std::pair<std::string, std::string>>> cases = {
        {"bad.usda", {"up", "x"}},           {"bad.usda", {"curves", "bezier"}},
        {"bad.usda", {"width-scale", "-2"}}, {"bad.usda", {"root", "9lives"}},
        {"bad.usda", {"colour", "red"}},     {"bad.xml", {"spp", "0"}},
        {"bad.xml", {"eumelanin", "nan"}},   {"bad.xml", {"curves", "bezier"}},
        {"bad.xml", {"width", "1.5"}},       {"bad.xml", {"shine", "1"}}};
    for (const auto& c : cases) {
        const std::string path = tmp(c.first);
        std::remove(path.c_str());
        ExportOptions o;
        o.options = {c.second};
        try {
            reg.exportFile(path, &g.strands, &g.mesh, o);
            FAIL("accepted " << c.second.first << "=" << c.second.second);
        } catch (const Error& e) {
            CHECK(e.code() == ErrorCode::InvalidArgument);
            CHECK(std::string(e.what()).find(c.second.first) != std::string::npos);
        }
        CHECK_FALSE(std::ifstream(path).good());
    }
    // Catmull-Rom needs 4 points a strand: 3-point strands are refused by name.
    GrowOptions few;
    few.count = 10;
    few.synthesis.pointsPerStrand = 3;
    Strands s3 = grow(g.mesh, few);
    ExportOptions cubic;
    cubic.options = {{"curves", "catmull-rom"}};
    CHECK_THROWS_WITH(reg.exportFile(tmp("cubic.usda"), &s3, &g.mesh, cubic),
                      Catch::Contains("needs at least 4"));
}

TEST_CASE("usd and mitsuba plugins: cancel and FIFOs leave every file as it was", "[exchange]")
{
    Groom g = grouped();
    PluginRegistry reg;
    load(reg, "usd");
    load(reg, "mitsuba");
    std::string dir = tmp("cancel.XXXXXX");
    REQUIRE(mkdtemp(&dir[0]) != nullptr);
    for (const char* name : {"/g.usda", "/scene.xml"}) {
        const std::string path = dir + name;
        reg.exportFile(path, &g.strands, &g.mesh, {});
        const std::string before = slurp(path);
        const std::string stem = path.substr(0, path.rfind('.'));
        const std::string hairBefore = slurp(stem + "_hair.txt");
        ExportOptions o;
        o.options = {{"width-scale", "2"}};
        o.progress = [](double f) { return f < 0.5; };
        try {
            reg.exportFile(path, &g.strands, &g.mesh, o);
            FAIL("not cancelled: " << name);
        } catch (const Error& e) {
            CHECK(e.code() == ErrorCode::Cancelled);
        }
        CHECK(slurp(path) == before);
        CHECK(slurp(stem + "_hair.txt") == hairBefore); // the mitsuba side files too
        CHECK(tempFilesIn(dir) == 0);
        const std::string fifo = dir + "/fifo" + (name + 1);
        REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
        CHECK_THROWS_WITH(reg.exportFile(fifo, &g.strands, &g.mesh, {}),
                          Catch::Contains("it is a FIFO"));
        struct stat st;
        REQUIRE(lstat(fifo.c_str(), &st) == 0);
        CHECK(S_ISFIFO(st.st_mode));
        CHECK(tempFilesIn(dir) == 0);
    }
    // Mitsuba writes its three files; the scene names the other two.
    const std::string scene = slurp(dir + "/scene.xml");
    CHECK(scene.find("value=\"scene_hair.txt\"") != std::string::npos);
    CHECK(scene.find("value=\"scene_scalp.ply\"") != std::string::npos);
    CHECK(slurp(dir + "/scene_scalp.ply").rfind("ply\nformat ascii 1.0\n", 0) == 0);
}

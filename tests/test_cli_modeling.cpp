// SPDX-License-Identifier: Apache-2.0
// The modeler's tools from the command line (docs/modeling.md): hairmesh info's listings read
// back against the library, edit's move/mirror/extrude-path, new's scalp checks and units.
#include <hairmesh/hairmesh.hpp>
#include <hairmesh/scalp.hpp>
#include <hairmesh/select.hpp>

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

using namespace hairmesh;

namespace {

struct Run {
    int status;
    std::string out, err;
};

Run run(const std::string& args)
{
    static int counter = 0;
    const std::string errFile = std::string(HAIRMESH_TEST_TMP) + "/clim_stderr_" +
                                std::to_string(getpid()) + "_" + std::to_string(counter++);
    const std::string cmd = std::string(HAIRMESH_CLI) + " " + args + " 2>" + errFile;
    Run r;
    FILE* p = popen(cmd.c_str(), "r");
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
    const int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    std::ifstream e(errFile);
    r.err.assign(std::istreambuf_iterator<char>(e), {});
    std::remove(errFile.c_str());
    return r;
}

std::string tmp(const std::string& n)
{
    return std::string(HAIRMESH_TEST_TMP) + "/clim_" + std::to_string(getpid()) + "_" + n;
}
std::string head() { return std::string(HAIRMESH_TEST_DATA) + "/head.obj"; }

// A dome OBJ (an n x n grid, z = 2 - 0.05 r^2, in [-n/2, n/2]^2 times scale); faces listed in
// `reversed` wind clockwise (inward), the others counter-clockwise about +z (outward).
std::string domeObj(const std::string& name, int n, const std::vector<int>& reversed,
                    double scale = 1.0)
{
    const std::string path = tmp(name);
    std::ofstream f(path);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double x = i - 0.5 * n, y = j - 0.5 * n;
            f << "v " << scale * x << " " << scale * y << " "
              << scale * (2.0 - 0.05 * (x * x + y * y)) << "\n";
        }
    for (int j = 0, face = 0; j < n; ++j)
        for (int i = 0; i < n; ++i, ++face) {
            int c[4] = {j * (n + 1) + i + 1, j * (n + 1) + i + 2, (j + 1) * (n + 1) + i + 2,
                        (j + 1) * (n + 1) + i + 1};
            if (std::find(reversed.begin(), reversed.end(), face) != reversed.end())
                std::swap(c[1], c[3]);
            f << "f " << c[0] << " " << c[1] << " " << c[2] << " " << c[3] << "\n";
        }
    return path;
}

} // namespace

TEST_CASE("cli modeling: info lists a selection's vertices exactly", "[cli][modeling]")
{
    const std::string mesh = tmp("info.hmesh");
    REQUIRE(run("new " + head() + " --extrude 2 -o " + mesh).status == 0);
    const Run r = run("info " + mesh + " --vertices --select \"layer=2 sphere=0,12,0,4\" --json");
    REQUIRE(r.status == 0);
    const HairMesh m = loadMesh(mesh);
    SelectQuery q;
    q.layers = std::vector<int32_t>{2};
    q.sphere = SelectSphere{Vec3(0, 12, 0), 4};
    const auto want = selectVertices(m, q);
    REQUIRE(want.size() > 3);
    // One object a line: id, layer, class, parent, position (17 digits: exact).
    std::vector<int32_t> got;
    std::istringstream lines(r.out);
    std::string line;
    const auto cls = m.classifyVertices();
    while (std::getline(lines, line)) {
        int id, layer, parent;
        char klass[16];
        double x, y, z;
        if (std::sscanf(line.c_str(),
                        " {\"id\": %d, \"layer\": %d, \"class\": \"%15[a-z]\", \"parent\": %d, "
                        "\"position\": [%lf, %lf, %lf]}",
                        &id, &layer, klass, &parent, &x, &y, &z) != 7)
            continue;
        got.push_back(id);
        CHECK(layer == 2);
        CHECK(parent == m.vertexParents()[std::size_t(id)]);
        CHECK(std::string(klass) ==
              (cls[std::size_t(id)] == VertexClass::External ? "external" : "internal"));
        CHECK(Vec3(x, y, z) == m.positions()[std::size_t(id)]);
    }
    CHECK(got == want);

    const Run faces = run("info " + mesh + " --faces --select \"class=tip faces=0:tip,5:tip,7:1\"");
    REQUIRE(faces.status == 0);
    CHECK(faces.out.find("face " + std::to_string(m.faceId(5, 2)) + " bundle 5 layer 2 tip") !=
          std::string::npos);
    CHECK(faces.out.find("bundle 7") == std::string::npos);
    CHECK(run("info " + mesh + " --faces --select \"class=internal\"").status != 0);
    CHECK(run("info " + mesh + " --json").status != 0);
}

TEST_CASE("cli modeling: edit move with mirror, extrude-path, refusals", "[cli][modeling]")
{
    // The head is symmetric about x = 0: a mirrored move keeps it so.
    const std::string a = tmp("a.hmesh"), b = tmp("b.hmesh");
    REQUIRE(run("new " + head() + " --extrude 2 -o " + a).status == 0);
    Run r = run("edit " + a +
                " --move \"class=tip box=2,5,-20,20,20,20 offset=1,0.5,0 radius=3 mirror=x\" -o " +
                b);
    INFO(r.err);
    REQUIRE(r.status == 0);
    const HairMesh before = loadMesh(a), after = loadMesh(b);
    const auto cls = after.classifyVertices();
    std::size_t moved = 0;
    for (std::size_t v = 0; v < after.vertexCount(); ++v) {
        if (cls[v] == VertexClass::Internal) continue;
        moved += after.positions()[v] != before.positions()[v];
        // Its image: the vertex of the same layer nearest to the reflection, before the edit.
        Vec3 rf = before.positions()[v];
        rf.x = -rf.x;
        std::size_t best = 0;
        double bd = 1e300;
        for (std::size_t u = 0; u < before.vertexCount(); ++u) {
            if (before.vertexLayers()[u] != before.vertexLayers()[v]) continue;
            const double d = glm::distance(before.positions()[u], rf);
            if (d < bd) { bd = d; best = u; }
        }
        if (bd > 1e-9) continue;  // the bundled head is symmetric to rounding only
        Vec3 img = after.positions()[best];
        img.x = -img.x;
        CHECK(glm::distance(after.positions()[v], img) < 1e-9);
    }
    CHECK(moved > 20);

    // Extrude two tip faces along a path: six new layers on their bundles.
    r = run("edit " + a + " --extrude-path \"0:tip,1:tip path=0,0,0,0,3,0,3,6,0 layers=6 " +
            "twist=90 scale=0.5\" -o " + b);
    INFO(r.err);
    REQUIRE(r.status == 0);
    const HairMesh p = loadMesh(b);
    CHECK(p.validate().empty());
    CHECK(p.bundleTip(0) == 8);
    CHECK(p.bundleTip(1) == 8);
    CHECK(p.bundleTip(2) == 2);

    // Refusals write nothing and name the operation.
    std::remove(b.c_str());
    r = run("edit " + a + " --move \"layer=2 offset=1,0,0 mirror=0,0,0,1,0.3,0\" -o " + b);
    CHECK(r.status != 0);
    CHECK(r.err.find("mirror") != std::string::npos);
    CHECK(access(b.c_str(), F_OK) != 0);
    r = run("edit " + a + " --move \"offset=1,0,0\" -o " + b);
    CHECK(r.status != 0);
    CHECK(r.err.find("needs a selection") != std::string::npos);
    r = run("edit " + a + " --move \"layer=1 offset=1,0,0 falloff=bumpy\" -o " + b);
    CHECK(r.err.find("falloff=") != std::string::npos);
}

TEST_CASE("cli modeling: new fixes winding, orients outward, scales defaults", "[cli][modeling]")
{
    const std::string out = tmp("dome.hmesh");
    const std::string mixed = domeObj("mixed.obj", 6, {2, 7, 30});
    Run r = run("new " + mixed + " --extrude 1 -o " + out);
    REQUIRE(r.status == 0);
    CHECK(r.err.find("3 of 36 root faces were wound against their neighbours") !=
          std::string::npos);
    HairMesh m = loadMesh(out);
    CHECK(checkScalpOrientation(m).flippedWinding.empty());
    // Hair grew outward (up, away from the dome's centre of curvature).
    for (std::size_t v = 0; v < m.vertexCount(); ++v)
        if (m.vertexLayers()[v] == 1)
            CHECK(m.positions()[v].z > m.positions()[std::size_t(m.vertexParents()[v])].z);

    std::vector<int> all;
    for (int i = 0; i < 36; ++i) all.push_back(i);
    const std::string inward = domeObj("inward.obj", 6, all);
    r = run("new " + inward + " --orient keep -o " + out);
    REQUIRE(r.status == 0);
    CHECK(r.err.find("point inward") != std::string::npos);
    r = run("new " + inward + " -o " + out);
    CHECK(r.err.find("flipped to point outward") != std::string::npos);
    CHECK(checkScalpOrientation(loadMesh(out)).flippedOutward.empty());
    CHECK(run("new " + inward + " --orient sideways -o " + out).status != 0);
    // info reports the checks: a kept inward scalp says so, a fixed one does not.
    REQUIRE(run("new " + inward + " --orient keep -o " + out).status == 0);
    CHECK(run("info " + out).out.find("normals:   inward") != std::string::npos);
    REQUIRE(run("new " + mixed + " -o " + out).status == 0);
    r = run("info " + out);
    CHECK(r.out.find("winding:   consistent") != std::string::npos);
    CHECK(r.out.find("normals:   outward") != std::string::npos);
    CHECK(run("info " + out + " --faces --select vertices=1").status != 0);
    // edit on the OBJ itself warns, and its orient op fixes it.
    r = run("edit " + mixed + " --extrude all -o " + out);
    CHECK(r.err.find("wound against their neighbours") != std::string::npos);
    r = run("edit " + mixed + " --orient outward --extrude all -o " + out);
    REQUIRE(r.status == 0);
    CHECK(checkScalpOrientation(loadMesh(out)).flippedWinding.empty());

    // A 25 cm dome in metres: 1 cm default extrusion is 0.01 m, and the size is fine.
    const std::string metres = domeObj("metres.obj", 6, {}, 0.03);
    r = run("new " + metres + " --units m --extrude 1 -o " + out);
    REQUIRE(r.status == 0);
    CHECK(r.err.find("warning") == std::string::npos);
    m = loadMesh(out);
    for (std::size_t v = 0; v < m.vertexCount(); ++v)
        if (m.vertexLayers()[v] == 1)
            CHECK(glm::distance(m.positions()[v],
                                m.positions()[std::size_t(m.vertexParents()[v])]) ==
                  Approx(0.01));
    // The same numbers read as metres when they are centimetres: a warning.
    r = run("new " + domeObj("cm.obj", 6, {}, 3.0) + " --units m -o " + out);
    CHECK(r.err.find("are the coordinates in cm?") != std::string::npos);
}

// SPDX-License-Identifier: Apache-2.0
// The hairmesh command and the example generator, run as a user runs them.
#include <catch2/catch.hpp>

#include <hairmesh/io.hpp>

#include <glm/geometric.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <sys/stat.h>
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
    // ctest runs the cases of this file as parallel processes: one stderr file per process.
    static int counter = 0;
    std::string errFile = std::string(HAIRMESH_TEST_TMP) + "/cli_stderr_" +
                          std::to_string(getpid()) + "_" + std::to_string(counter++) + ".txt";
    std::string cmd = std::string(HAIRMESH_CLI) + " " + args + " 2>" + errFile;
    Run r;
    FILE* p = popen(cmd.c_str(), "r");
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
    int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    std::ifstream e(errFile);
    r.err.assign(std::istreambuf_iterator<char>(e), {});
    std::remove(errFile.c_str());
    return r;
}

std::string data(const std::string& n) { return std::string(HAIRMESH_TEST_DATA) + "/" + n; }
std::string tmp(const std::string& n) { return std::string(HAIRMESH_TEST_TMP) + "/cli_" + n; }

int lines(const std::string& s)
{
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

} // namespace

TEST_CASE("cli: help on every command", "[cli]")
{
    Run r = run("--help");
    CHECK(r.status == 0);
    for (const char* cmd : {"info", "validate", "new", "grow", "cage"}) {
        CHECK(r.out.find(std::string("  ") + cmd) != std::string::npos);
        Run h = run(std::string(cmd) + " --help");
        CHECK(h.status == 0);
        CHECK(h.out.find("usage: hairmesh " + std::string(cmd)) == 0);
    }
    CHECK(run("").status == 2);
    CHECK(run("--version").out.find("hairmesh 0.") == 0);
}

TEST_CASE("cli: grow writes the strands it says", "[cli]")
{
    Run r = run("grow " + data("short_cut.hmesh") +
                " --count 2500 --seed 7 --samples-per-segment 3 -o " + tmp("a.hair"));
    REQUIRE(r.status == 0);
    CHECK(r.out.find("2500 strands") != std::string::npos);
    Strands s = readHair(tmp("a.hair"));
    CHECK(s.strandCount() == 2500);
    CHECK(s.pointCount() == 2500 * 10);  // 3 layers above the root, 3 samples a span, + tip
    // The same through the library.
    GrowOptions o;
    o.count = 2500;
    o.seed = 7;
    o.synthesis.samplesPerSegment = 3;
    CHECK(grow(loadMesh(data("short_cut.hmesh")), o).points == s.points);
    // --threads does not change the output.
    REQUIRE(run("grow " + data("short_cut.hmesh") +
                " --count 2500 --seed 7 --samples-per-segment 3 --threads 1 -o " + tmp("b.hair"))
                .status == 0);
    CHECK(readHair(tmp("b.hair")).points == s.points);
}

TEST_CASE("cli: new, info and validate", "[cli]")
{
    Run r = run("new " + data("head.obj") + " --group scalp --extrude 2 --distance 0.5 -o " +
                tmp("n.hmesh"));
    REQUIRE(r.status == 0);
    HairMesh m = loadMesh(tmp("n.hmesh"));
    CHECK(m.bundleCount() == 288);
    CHECK(m.layerCount() == 3);
    Run i = run("info " + tmp("n.hmesh"));
    CHECK(i.status == 0);
    CHECK(i.out.find("bundles:   288") != std::string::npos);
    CHECK(i.out.find("valid:     yes") != std::string::npos);
    Run v = run("validate " + tmp("n.hmesh"));
    CHECK(v.status == 0);
    CHECK(i.out.find("units:     none") != std::string::npos);
    // --units is recorded, the OBJ's groups are kept, info lists both.
    Run u = run("new " + data("head.obj") + " --units cm -o " + tmp("u.hmesh"));
    REQUIRE(u.status == 0);
    HairMesh um = loadMesh(tmp("u.hmesh"));
    CHECK(um.units() == Units::Centimetres);
    CHECK(um.groupNames() == std::vector<std::string>{"face", "scalp"});
    Run ui = run("info " + tmp("u.hmesh"));
    CHECK(ui.out.find("units:     cm") != std::string::npos);
    CHECK(ui.out.find("scalp: 288 bundles") != std::string::npos);
    CHECK(ui.out.find("face: 128 bundles") != std::string::npos);
    Run bad = run("new " + data("head.obj") + " --units parsec -o " + tmp("bad_units.hmesh"));
    CHECK(bad.status == 2);
    CHECK(bad.err.find("unknown units 'parsec'") != std::string::npos);
}

TEST_CASE("cli: cage writes a layered OBJ that new --layered reads back equal", "[cli]")
{
    Run c = run("cage " + data("ponytail.hmesh") + " -o " + tmp("cage.obj"));
    REQUIRE(c.status == 0);
    Run n = run("new --layered " + tmp("cage.obj") + " -o " + tmp("cage.hmesh"));
    REQUIRE(n.status == 0);
    CHECK(loadMesh(tmp("cage.hmesh")) == loadMesh(data("ponytail.hmesh")));
    Run o = run("cage " + data("ponytail.hmesh") + " --outer -o " + tmp("outer.obj"));
    REQUIRE(o.status == 0);
    Run bad = run("new --layered " + tmp("outer.obj") + " -o " + tmp("bad.hmesh"));
    CHECK(bad.status != 0);
    CHECK(bad.err.find("outer surface") != std::string::npos);
    CHECK(lines(bad.err) == 1);
    Run mixed = run("new --layered " + tmp("cage.obj") + " --group g -o " + tmp("bad.hmesh"));
    CHECK(mixed.status == 2);
}

TEST_CASE("cli: bad input exits non-zero with one line", "[cli]")
{
    auto oneLineError = [](const Run& r, int status, const std::string& text) {
        CHECK(r.status == status);
        CHECK(lines(r.err) == 1);
        CHECK(r.err.find(text) != std::string::npos);
    };
    oneLineError(run("grow " + tmp("missing.hmesh") + " --count 5 -o " + tmp("x.hair")), 1,
                 "cannot open");
    oneLineError(run("grow " + data("short_cut.hmesh") + " --count five -o " + tmp("x.hair")), 2,
                 "--count expects an integer");
    oneLineError(run("grow " + data("short_cut.hmesh") + " -o " + tmp("x.hair")), 2,
                 "--count or --density");
    oneLineError(run("grow " + data("short_cut.hmesh") + " --count 5 --bogus -o " + tmp("x.hair")),
                 2, "unknown option --bogus");
    oneLineError(run("frobnicate"), 2, "unknown command");
    {
        std::ofstream f(tmp("bad.obj"));
        f << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n";
    }
    oneLineError(run("info " + tmp("bad.obj")), 1, "bad.obj:4: vertex index 9 is out of range");
    // A corrupt native file: validate reports it and exits 1.
    {
        std::ifstream in(data("two_locks.hmesh"), std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), {});
        bytes[200] ^= 1;
        std::ofstream out(tmp("corrupt.hmesh"), std::ios::binary);
        out << bytes;
    }
    Run v = run("validate " + tmp("corrupt.hmesh"));
    CHECK(v.status == 1);
    CHECK(v.out.find("checksum") != std::string::npos);
}

TEST_CASE("cli: an operations or style file that is not a regular file is an error", "[cli]")
{
    // Issue 13: `--ops DIR` succeeded with nothing read; a FIFO or /dev/zero never ended.
    std::string dir = tmp("special.XXXXXX");
    REQUIRE(mkdtemp(&dir[0]) != nullptr);
    const std::string fifo = dir + "/fifo", sub = dir + "/folder";
    REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
    REQUIRE(mkdir(sub.c_str(), 0755) == 0);
    for (const std::string& p : {fifo, sub}) {
        Run e = run("edit " + data("short_cut.hmesh") + " --ops " + p + " -o " + dir + "/o.hmesh");
        CHECK(e.status == 1);
        CHECK(e.err.find(p + ": not a regular file") != std::string::npos);
        Run g = run("grow " + data("short_cut.hmesh") + " --count 10 --style " + p + " -o " + dir +
                    "/o.hair");
        CHECK(g.status == 1);
        CHECK(g.err.find(p + ": not a regular file") != std::string::npos);
    }
}

TEST_CASE("examples: the committed meshes are what the generator makes", "[examples]")
{
    std::string dir = std::string(HAIRMESH_TEST_TMP) + "/examples";
    std::string cmd = "mkdir -p " + dir + " && " + std::string(HAIRMESH_MAKE_EXAMPLES) + " " + dir +
                      " > /dev/null";
    REQUIRE(std::system(cmd.c_str()) == 0);
    for (const char* n : {"short_cut.hmesh", "two_locks.hmesh", "ponytail.hmesh"}) {
        HairMesh fresh = loadMesh(dir + "/" + n), shipped = loadMesh(data(n));
        CHECK(fresh.topologyHash() == shipped.topologyHash());
        REQUIRE(fresh.vertexCount() == shipped.vertexCount());
        double worst = 0.0;
        for (std::size_t v = 0; v < fresh.vertexCount(); ++v)
            worst = std::max(worst, glm::length(fresh.positions()[v] - shipped.positions()[v]));
        CHECK(worst < 1e-12);
        CHECK(shipped.validate().empty());
    }
    // The example meshes are what their names say.
    HairMesh locks = loadMesh(data("two_locks.hmesh"));
    // Above layer 2 the locks share no vertex: faces of left and right bundles are disjoint.
    for (int32_t a = 0; a < int32_t(locks.bundleCount()); ++a)
        for (int32_t b = 0; b < int32_t(locks.bundleCount()); ++b) {
            if ((a % 6 < 3) == (b % 6 < 3)) continue;
            for (int32_t k = 3; k <= locks.bundleTip(a); ++k)
                for (int32_t u : locks.bundleFace(a, k))
                    for (int32_t v : locks.bundleFace(b, k)) CHECK(u != v);
        }
    CHECK(loadMesh(data("ponytail.hmesh")).layerCount() == 13);
}

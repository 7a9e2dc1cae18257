// SPDX-License-Identifier: Apache-2.0
// The exporter registry from C++ (plugins.hpp): loader rejections against the fixtures in
// tests/capi/fixtures, lifetime (never unloaded while held), search folders, built-in exporters
// checked against the library's own readers, and concurrency.
#include <catch2/catch.hpp>

#include <dirent.h>

#include <hairmesh/hairmesh.hpp>
#include <hairmesh/hairmesh_plugin.h>
#include <hairmesh/plugins.hpp>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <climits>
#include <stdlib.h>
#include <sys/stat.h>

using namespace hairmesh;

namespace {

std::string fixture(const std::string& name)
{
    return std::string(HM_FIXTURE_DIR) + "/" + name;
}
std::string tmp(const std::string& name)
{
    return std::string(HAIRMESH_TEST_TMP) + "/" + name;
}

std::string readText(const std::string& path)
{
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

bool exists(const std::string& path)
{
    return std::ifstream(path).good();
}

Strands someStrands(HairMesh* meshOut = nullptr, int64_t count = 30)
{
    HairMesh m = loadMesh(std::string(HAIRMESH_TEST_DATA) + "/two_locks.hmesh");
    GrowOptions g;
    g.count = count;
    g.seed = 5;
    Strands s = grow(m, g);
    if (meshOut) *meshOut = m;
    return s;
}

std::string loadError(PluginRegistry& reg, const std::string& path, ErrorCode expected)
{
    try {
        reg.load(path);
    } catch (const Error& e) {
        CHECK(e.code() == expected);
        return e.what();
    }
    FAIL("loaded " << path);
    return {};
}

} // namespace

TEST_CASE("plugin registry: the built-in exporters come first and write what the readers read",
          "[plugin]")
{
    PluginRegistry reg;
    auto all = reg.plugins();
    REQUIRE(all.size() == 2);
    CHECK(all[0].info().id == "hair");
    CHECK(all[0].info().builtIn);
    CHECK(all[1].info().id == "hmesh");
    CHECK(all[1].info().path.empty());

    HairMesh m;
    Strands s = someStrands(&m);
    reg.exportFile(tmp("plugin_builtin.hair"), &s, nullptr);
    Strands back = readHair(tmp("plugin_builtin.hair"));
    CHECK(back.points == s.points);
    CHECK(back.widths == s.widths);
    CHECK(back.offsets == s.offsets);

    reg.exportFile(tmp("plugin_builtin.HMESH"), nullptr, &m);
    CHECK(loadMesh(tmp("plugin_builtin.HMESH")) == m);

    // By id, whatever the extension; and the needs of each exporter are enforced.
    ExportOptions byId;
    byId.pluginId = "hmesh";
    reg.exportFile(tmp("plugin_builtin.bin"), nullptr, &m, byId);
    CHECK(loadMesh(tmp("plugin_builtin.bin")) == m);
    CHECK_THROWS_AS(reg.exportFile(tmp("x.hair"), nullptr, &m), Error);
    CHECK_THROWS_AS(reg.exportFile(tmp("x.hmesh"), &s, nullptr), Error);
    CHECK_THROWS_AS(reg.exportFile(tmp("x.unknown"), &s, &m), Error);
    byId.pluginId = "nope";
    CHECK_THROWS_AS(reg.exportFile(tmp("x.hair"), &s, &m, byId), Error);

    // Inconsistent strands are refused before any exporter runs, leaving no file.
    Strands broken = s;
    broken.offsets.back() += 5;
    std::remove(tmp("plugin_broken.hair").c_str());
    try {
        reg.exportFile(tmp("plugin_broken.hair"), &broken, nullptr);
        FAIL("exported broken strands");
    } catch (const Error& e) {
        CHECK(e.code() == ErrorCode::InvalidArgument);
    }
    CHECK_FALSE(exists(tmp("plugin_broken.hair")));

    // The process-wide registry used by exportFile() has them too.
    exportFile(tmp("plugin_global.hair"), &s, nullptr);
    CHECK(readHair(tmp("plugin_global.hair")).points == s.points);
}

TEST_CASE("plugin registry: a built-in exporter's failure keeps the library's code and message",
          "[plugin]")
{
    HairMesh m;
    Strands s = someStrands(&m);
    PluginRegistry reg;
    std::string dir = tmp("builtin_fifo.XXXXXX");
    REQUIRE(mkdtemp(&dir[0]) != nullptr);
    for (const char* name : {"/groom.hair", "/groom.hmesh"}) {
        const std::string fifo = dir + name;
        REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
        try {
            reg.exportFile(fifo, &s, &m, {});
            FAIL("replaced a FIFO");
        } catch (const Error& e) {
            CHECK(e.code() == ErrorCode::Io);
            CHECK(std::string(e.what()).find(fifo + ": refusing to replace it: it is a FIFO") !=
                  std::string::npos);
        }
    }
}

TEST_CASE("plugin loader: each bad fixture is refused with a clear message, nothing registered",
          "[plugin]")
{
    PluginRegistry reg;
    std::string e = loadError(reg, fixture("fixture_nosymbol.so"), ErrorCode::InvalidOperation);
    CHECK(e.find("fixture_nosymbol.so") != std::string::npos);
    CHECK(e.find("does not export the entry symbol hmPluginEntry") != std::string::npos);
    e = loadError(reg, fixture("fixture_abi.so"), ErrorCode::InvalidOperation);
    CHECK(e.find("built for plugin ABI 999") != std::string::npos);
    e = loadError(reg, fixture("fixture_size.so"), ErrorCode::InvalidOperation);
    CHECK(e.find("descriptor is 16 bytes") != std::string::npos);
    e = loadError(reg, fixture("fixture_initfail.so"), ErrorCode::InvalidOperation);
    CHECK(e.find("init of plugin 'fixture-initfail' failed (code 3): the fixture's licence server "
                 "is unreachable") != std::string::npos);
    e = loadError(reg, fixture("missing.so"), ErrorCode::Io);
    CHECK(e.find("cannot load") != std::string::npos);
    CHECK(reg.plugins().size() == 2);

    PluginRef good = reg.load(fixture("fixture_a_good.so"));
    REQUIRE(good);
    CHECK(good.info().id == "fixture-good");
    CHECK(good.info().extensions == std::vector<std::string>{".fixture"});
    CHECK(good.info().optionHelp.find("fail=") != std::string::npos);
    e = loadError(reg, fixture("fixture_dup.so"), ErrorCode::InvalidOperation);
    CHECK(e.find("duplicate plugin id 'fixture-good': already registered by " +
                 fixture("fixture_a_good.so")) != std::string::npos);
    CHECK(reg.plugins().size() == 3);
}

TEST_CASE("plugin loader: a folder loads the good plugin and lists every refusal", "[plugin]")
{
    PluginRegistry reg;
    auto rejected = reg.loadDirectory(HM_FIXTURE_DIR);
    // fixture_a_good.so sorts first, so the duplicate is the one refused.
    CHECK(rejected.size() == 5);
    REQUIRE(reg.find("fixture-good"));
    CHECK_FALSE(reg.find("fixture-initfail"));
    CHECK_THROWS_AS(reg.loadDirectory("/nonexistent-plugin-folder"), Error);
}

TEST_CASE("plugin loader: HAIRMESH_PLUGIN_PATH and the install's folder", "[plugin]")
{
    // The build tree's plugin folder is found next to the library itself.
    char a[PATH_MAX], b[PATH_MAX];
    REQUIRE(realpath(pluginFolder().c_str(), a));
    REQUIRE(realpath(HM_PLUGIN_DIR, b));
    CHECK(std::string(a) == std::string(b));

    std::string path = std::string("/nonexistent-folder:") + HM_FIXTURE_DIR + "::" + HM_PLUGIN_DIR;
    REQUIRE(setenv("HAIRMESH_PLUGIN_PATH", path.c_str(), 1) == 0);
    PluginRegistry reg;
    auto rejected = reg.loadDefaultFolders();
    unsetenv("HAIRMESH_PLUGIN_PATH");
    CHECK(rejected.size() == 5);
    CHECK(reg.find("fixture-good"));
    REQUIRE(reg.find("povray"));
    CHECK(reg.findByExtension("/a/b/scene.POV").info().id == "povray");
    // Listed twice (in the path and as the install's folder) but loaded once: the two
    // built-ins, fixture-good and each bundled plugin of the build's folder.
    std::size_t bundled = 0;
    if (DIR* d = opendir(HM_PLUGIN_DIR)) {
        while (dirent* e = readdir(d)) {
            const std::string n = e->d_name;
            bundled += n.size() > 3 && n.compare(n.size() - 3, 3, ".so") == 0;
        }
        closedir(d);
    }
    CHECK(bundled >= 2); // povray, usd
    CHECK(reg.plugins().size() == 3 + bundled);
}

TEST_CASE("plugin lifetime: never unloaded while a reference or an export holds it", "[plugin]")
{
    const std::string marker = tmp("plugin_shutdown_marker.txt");
    std::remove(marker.c_str());
    REQUIRE(setenv("HM_FIXTURE_SHUTDOWN_FILE", marker.c_str(), 1) == 0);
    Strands s = someStrands();
    {
        PluginRegistry reg;
        PluginRef ref = reg.load(fixture("fixture_a_good.so"));
        ExportOptions o;
        o.options = {{"k", "v"}, {"color", "1,2,3"}};
        reg.exportFile(tmp("plugin_out.fixture"), &s, nullptr, o);
        std::string text = readText(tmp("plugin_out.fixture"));
        CHECK(text.find("fixture strands=30 points=" + std::to_string(s.pointCount())) == 0);
        CHECK(text.find("option k=v\noption color=1,2,3\n") != std::string::npos);

        // A failing export reports the plugin's message with its code.
        o.options = {{"fail", "disk on fire"}};
        try {
            reg.exportFile(tmp("plugin_out.fixture"), &s, nullptr, o);
            FAIL("the fixture did not fail");
        } catch (const Error& e) {
            CHECK(e.code() == ErrorCode::InvalidArgument);
            CHECK(std::string(e.what()).find("exporter 'fixture-good' failed to write") !=
                  std::string::npos);
            CHECK(std::string(e.what()).find("asked to fail: disk on fire") != std::string::npos);
        }

        CHECK(reg.unregister("fixture-good"));
        CHECK_FALSE(reg.unregister("fixture-good"));
        CHECK_FALSE(reg.find("fixture-good"));
        CHECK_THROWS_AS(reg.exportFile(tmp("plugin_out2.fixture"), &s, nullptr), Error);
        // Still callable through the reference: its code is still mapped.
        exportFile(ref, tmp("plugin_out2.fixture"), &s, nullptr);
        CHECK(readText(tmp("plugin_out2.fixture")).find("fixture strands=30") == 0);
        CHECK_FALSE(exists(marker));
        // Re-registering the same id is possible once unregistered; the library (and its init)
        // is shared with the first registration, so dropping that one shuts nothing down.
        PluginRef again = reg.load(fixture("fixture_a_good.so"));
        CHECK(again.get() != ref.get());
        ref = PluginRef();
        CHECK_FALSE(exists(marker));
        {
            // Another registry loading the same file shares it too.
            PluginRegistry other;
            other.load(fixture("fixture_a_good.so"));
        }
        CHECK_FALSE(exists(marker));
    }
    // The last owner (the registry's registration) let go: shutdown ran exactly once.
    CHECK(readText(marker) == "shutdown\n");
    unsetenv("HM_FIXTURE_SHUTDOWN_FILE");
}

TEST_CASE("plugin registry: concurrent exports while another thread unregisters", "[plugin]")
{
    Strands s = someStrands(nullptr, 10);
    PluginRegistry reg;
    reg.load(fixture("fixture_a_good.so"));
    std::atomic<int> ok{0}, refused{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            for (int i = 0; i < 25; ++i) {
                try {
                    reg.exportFile(tmp("plugin_mt_" + std::to_string(t) + ".fixture"), &s, nullptr);
                    ++ok;
                } catch (const Error&) {
                    ++refused; // after the unregister: no exporter for .fixture
                }
            }
        });
    threads.emplace_back([&] { reg.unregister("fixture-good"); });
    for (auto& t : threads)
        t.join();
    CHECK(ok + refused == 100);
    CHECK_FALSE(reg.find("fixture-good"));
}

TEST_CASE("plugin export: a progress callback can cancel a plugin's export", "[plugin]")
{
    HairMesh m;
    Strands s = someStrands(&m, 3000);
    PluginRegistry reg;
    reg.load(std::string(HM_PLUGIN_DIR) + "/povray.so");
    ExportOptions o;
    int calls = 0;
    o.progress = [&](double f) {
        CHECK(f >= 0.0);
        CHECK(f <= 1.0);
        return ++calls < 2;
    };
    const std::string pov = tmp("plugin_cancel.pov");
    std::remove(pov.c_str());
    try {
        reg.exportFile(pov, &s, &m, o);
        FAIL("not cancelled");
    } catch (const Error& e) {
        CHECK(e.code() == ErrorCode::Cancelled);
    }
    CHECK(calls == 2);
    CHECK_FALSE(exists(pov));
    CHECK_FALSE(exists(pov + ".tmp"));
}

TEST_CASE("plugin export: a cancel is honoured by small exports and by the built-in .hair",
          "[plugin]")
{
    // Issue 13: an export whose progress callback cancelled still succeeded: the .hair
    // exporter never asked, and the POV-Ray plugin asked only every 1024 strands.
    HairMesh m;
    Strands s = someStrands(&m, 100);
    PluginRegistry reg;
    reg.load(std::string(HM_PLUGIN_DIR) + "/povray.so");
    ExportOptions o;
    int calls = 0;
    o.progress = [&](double) {
        ++calls;
        return false;
    };
    for (const std::string& name : {"small_cancel.pov", "small_cancel.hair"}) {
        const std::string path = tmp(name);
        std::remove(path.c_str());
        calls = 0;
        try {
            reg.exportFile(path, &s, &m, o);
            FAIL("not cancelled: " << name);
        } catch (const Error& e) {
            CHECK(e.code() == ErrorCode::Cancelled);
        }
        CHECK(calls == 1);
        CHECK_FALSE(exists(path));
    }
}

TEST_CASE("plugin CLI: hairmesh plugins lists exporters and refusals", "[plugin][cli]")
{
    std::string out = tmp("plugin_cli.txt");
    std::string cmd = std::string("HAIRMESH_PLUGIN_PATH=") + HM_FIXTURE_DIR + " " + HAIRMESH_CLI +
                      " plugins > " + out;
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::string text = readText(out);
    CHECK(text.find("hair ") != std::string::npos);
    CHECK(text.find("povray") != std::string::npos);
    CHECK(text.find("fixture-good") != std::string::npos);
    CHECK(text.find("refused: plugin " + fixture("fixture_abi.so") + ": ABI version mismatch") !=
          std::string::npos);
    cmd = std::string(HAIRMESH_CLI) + " plugins povray > " + out;
    REQUIRE(std::system(cmd.c_str()) == 0);
    CHECK(readText(out).find("max-strands=N") != std::string::npos);
    cmd = std::string(HAIRMESH_CLI) + " plugins nope > " + out + " 2>&1";
    CHECK(std::system(cmd.c_str()) != 0);
    // grow exports by extension or id; an unknown extension is a usage error before growing.
    cmd = std::string(HAIRMESH_CLI) + " grow " + HAIRMESH_TEST_DATA +
          "/two_locks.hmesh --count 20 --plugin hair -o " + tmp("plugin_cli.strands") + " > " + out;
    REQUIRE(std::system(cmd.c_str()) == 0);
    CHECK(readHair(tmp("plugin_cli.strands")).strandCount() == 20);
    cmd = std::string(HAIRMESH_CLI) + " grow " + HAIRMESH_TEST_DATA +
          "/two_locks.hmesh --count 20 -o " + tmp("plugin_cli.xyz") + " > " + out + " 2>&1";
    int rc = std::system(cmd.c_str());
    CHECK(WEXITSTATUS(rc) == 2);
    CHECK(readText(out).find("no exporter for") != std::string::npos);
}

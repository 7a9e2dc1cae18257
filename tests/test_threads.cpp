// SPDX-License-Identifier: Apache-2.0
// threads.hpp: the worker limit, and that results never depend on it.
#include <catch2/catch.hpp>

#include <hairmesh/io.hpp>
#include <hairmesh/threads.hpp>

#include <tbb/info.h>

#include <cmath>
#include <unistd.h>

using namespace hairmesh;

TEST_CASE("threads: the limit applies and resets", "[threads]")
{
    const int all = tbb::info::default_concurrency();
    setMaxThreads(1);
    CHECK(maxThreads() == 1);
    setMaxThreads(0);
    CHECK(maxThreads() == all);
}

TEST_CASE("threads: strands and Poisson roots are the same for 1, 2 and 3 threads", "[threads]")
{
    HairMesh m = loadMesh(std::string(HAIRMESH_TEST_DATA) + "/two_locks.hmesh");
    GrowOptions o;
    o.count = 4000;
    o.seed = 17;
    o.synthesis.pointsPerStrand = 20;
    std::vector<Buffer<float>> out;
    for (int t : {1, 2, 3}) {
        setMaxThreads(t);
        out.push_back(grow(m, o).points);
    }
    setMaxThreads(0);
    CHECK(out[0] == out[1]);
    CHECK(out[0] == out[2]);
}

TEST_CASE("memory budget: set, reset, the figure in the error, decimal units", "[threads][memory]")
{
    CHECK(formatBytes(999) == "999 bytes");
    CHECK(formatBytes(1500) == "1.50 kB");
    CHECK(formatBytes(37.2e9) == "37.2 GB");
    CHECK(formatBytes(372e9) == "372 GB");
    CHECK(formatBytes(4.2e15) == "4.20 PB");
    // The default: the physical memory (or an rlimit below it), never 0.
    const uint64_t physical = uint64_t(sysconf(_SC_PHYS_PAGES)) * uint64_t(sysconf(_SC_PAGESIZE));
    CHECK(memoryBudget() > 0);
    CHECK(memoryBudget() <= physical);
    setMemoryBudget(900);
    CHECK(memoryBudget() == 900);
    CHECK_NOTHROW(checkMemory(900, "x"));
    try {
        checkMemory(1001, "grow: 7 strands");
        FAIL("no error");
    } catch (const Error& e) {
        CHECK(e.code() == ErrorCode::OutOfMemory);
        CHECK(std::string(e.what()) ==
              "grow: 7 strands would need 1.00 kB, more than the memory budget of 900 bytes");
    }
    // NaN and infinity are over any budget.
    CHECK_THROWS_AS(checkMemory(std::nan(""), "x"), Error);
    CHECK_THROWS_AS(checkMemory(HUGE_VAL, "x"), Error);
    setMemoryBudget(0);
    CHECK(memoryBudget() <= physical);
    CHECK(memoryBudget() > 900);
}

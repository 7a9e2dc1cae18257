// SPDX-License-Identifier: Apache-2.0
// threads.hpp: the worker limit, and that results never depend on it.
#include <catch2/catch.hpp>

#include <hairmesh/io.hpp>
#include <hairmesh/threads.hpp>

#include <tbb/info.h>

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

// SPDX-License-Identifier: Apache-2.0
// The C API from several threads: per-thread error state, and handles released by one thread
// while others use them (each call either succeeds or reports HM_ERROR_INVALID_HANDLE).
#include <catch2/catch.hpp>

#include <hairmesh/hairmesh.h>

#include <atomic>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

HMMesh square(HMContext c)
{
    double p[12] = {0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1};
    int32_t sizes[1] = {4}, idx[4] = {0, 1, 2, 3};
    return hmNewMeshFromPolygons(c, p, 4, sizes, 1, idx, 4);
}

} // namespace

TEST_CASE("capi threads: the last error is per thread", "[capi]")
{
    HMContextArguments a;
    hmInitContextArguments(&a);
    a.flags = HM_CONTEXT_FLAG_NO_DEFAULT_PLUGINS;
    HMContext c = hmNewContext(&a);
    REQUIRE(c);
    std::atomic<int> wrong{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            for (int i = 0; i < 200; ++i) {
                if (t % 2) {
                    // This thread fails: its message names its own call.
                    if (hmLoadMesh(c, "/nonexistent/odd.hmesh") != nullptr) ++wrong;
                    if (hmGetLastError() != HM_ERROR_IO) ++wrong;
                    if (!std::strstr(hmGetLastErrorMessage(), "odd.hmesh")) ++wrong;
                } else {
                    // This one succeeds: nothing the failing threads do shows up here.
                    HMMesh m = square(c);
                    if (!m || hmGetLastError() != HM_ERROR_NONE ||
                        hmGetLastErrorMessage()[0] != '\0')
                        ++wrong;
                    if (hmReleaseMesh(m) != HM_ERROR_NONE) ++wrong;
                }
            }
        });
    for (auto& t : threads)
        t.join();
    CHECK(wrong == 0);
    CHECK(hmReleaseContext(c) == HM_ERROR_NONE);
}

TEST_CASE("capi threads: releasing while other threads use a handle never crashes", "[capi]")
{
    HMContext c = hmNewContext(nullptr);
    REQUIRE(c);
    for (int round = 0; round < 20; ++round) {
        std::vector<HMMesh> meshes;
        for (int i = 0; i < 16; ++i)
            meshes.push_back(square(c));
        std::atomic<bool> go{false};
        std::atomic<int> ok{0}, invalid{0}, other{0};
        std::vector<std::thread> readers;
        for (int t = 0; t < 3; ++t)
            readers.emplace_back([&] {
                while (!go)
                    std::this_thread::yield();
                for (int k = 0; k < 50; ++k)
                    for (HMMesh m : meshes) {
                        HMMeshInfo info;
                        hmInitMeshInfo(&info);
                        HMError e = hmGetMeshInfo(m, &info);
                        if (e == HM_ERROR_NONE && info.vertexCount == 4)
                            ++ok;
                        else if (e == HM_ERROR_INVALID_HANDLE)
                            ++invalid;
                        else
                            ++other;
                    }
            });
        std::thread releaser([&] {
            go = true;
            for (HMMesh m : meshes)
                hmReleaseMesh(m);
        });
        releaser.join();
        for (auto& t : readers)
            t.join();
        CHECK(other == 0);
        CHECK(ok + invalid == 3 * 50 * 16);
        // Every handle is gone now.
        for (HMMesh m : meshes)
            CHECK(hmRetainMesh(m) == HM_ERROR_INVALID_HANDLE);
    }
    CHECK(hmReleaseContext(c) == HM_ERROR_NONE);
}

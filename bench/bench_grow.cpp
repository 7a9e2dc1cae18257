// SPDX-License-Identifier: Apache-2.0
// Growing strands (issue 2): time, strands/s and peak memory for 10k, 100k and 1M strands of
// 32 points from a 10-layer mesh, against a plain multithreaded write of the same output bytes
// measured in the same run. Each size runs in a child process so its peak RSS is its own.
#include <hairmesh/hairmesh.hpp>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using namespace hairmesh;
using Clock = std::chrono::steady_clock;

static long peakRssKiB()
{
    FILE* f = std::fopen("/proc/self/status", "r");
    char line[256];
    long kb = -1;
    while (f && std::fgets(line, sizeof line, f))
        if (std::strncmp(line, "VmHWM:", 6) == 0) kb = std::atol(line + 6);
    if (f) std::fclose(f);
    return kb;
}

static HairMesh makeMesh()
{
    HairMesh m = readObj(std::string(HAIRMESH_BENCH_DATA) + "/head.obj", ObjOptions{{"scalp"}});
    ExtrudeOptions ex;
    ex.distance = 1.0;
    for (int i = 0; i < 9; ++i) m.extrudeAll(ex);  // layers 0..9
    return m;
}

// The same arrays grow() fills, written with constants by a parallel loop: the floor.
static std::size_t plainWrite(std::size_t N, std::size_t perStrand, int arity,
                              double* secondPassMs = nullptr)
{
    const std::size_t P = N * perStrand;
    std::vector<int64_t> offsets(N + 1);
    std::vector<float> points(3 * P), widths(P);
    std::vector<int32_t> bundle(N), group(N);
    std::vector<int64_t> woff(N + 1);
    std::vector<double> weights(N * arity), roots(3 * N);
    auto pass = [&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, N, 1024),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t i = r.begin(); i < r.end(); ++i) {
                                  offsets[i + 1] = int64_t((i + 1) * perStrand);
                                  woff[i + 1] = int64_t((i + 1) * arity);
                                  bundle[i] = group[i] = int32_t(i);
                                  for (int a = 0; a < arity; ++a)
                                      weights[i * arity + a] = 0.25;
                                  roots[3 * i] = roots[3 * i + 1] = roots[3 * i + 2] = 1.0;
                                  float* p = points.data() + 3 * i * perStrand;
                                  float* w = widths.data() + i * perStrand;
                                  for (std::size_t q = 0; q < perStrand; ++q) {
                                      p[3 * q] = float(q);
                                      p[3 * q + 1] = 1.0f;
                                      p[3 * q + 2] = 2.0f;
                                      w[q] = 0.5f;
                                  }
                              }
                          });
    };
    pass();
    if (secondPassMs) {  // the same write again, into memory that is already mapped
        auto t0 = Clock::now();
        pass();
        *secondPassMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    }
    return points.size() + widths.size() + offsets.size() + weights.size();  // keep it alive
}

struct Result {
    double growMs, writeMs;
    long growPeakKiB, writePeakKiB;
};

template <typename F>
static void inChild(F f, double* ms, long* kib)
{
    int fd[2];
    if (pipe(fd) != 0) return;
    pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        double t = f();
        long k = peakRssKiB();
        if (write(fd[1], &t, sizeof t) < 0 || write(fd[1], &k, sizeof k) < 0) _exit(1);
        _exit(0);
    }
    close(fd[1]);
    if (read(fd[0], ms, sizeof *ms) <= 0 || read(fd[0], kib, sizeof *kib) <= 0) *ms = -1;
    close(fd[0]);
    waitpid(pid, nullptr, 0);
}

int main()
{
    HairMesh mesh = makeMesh();
    const int reps = 5;
    std::printf("mesh: %zu bundles, %d layers, %zu vertices; 32 points a strand; %d threads; "
                "median of %d\n\n",
                mesh.bundleCount(), mesh.layerCount(), mesh.vertexCount(), maxThreads(), reps);
    std::printf("| strands | grow (ms) | strands/s | grow peak RSS (MiB) | plain write (ms) | "
                "write peak RSS (MiB) | grow / write | write into mapped memory (ms) |\n");
    std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (std::size_t N : {std::size_t(10000), std::size_t(100000), std::size_t(1000000)}) {
        std::vector<double> g, w, h;
        long gk = 0, wk = 0;
        for (int r = 0; r < reps; ++r) {
            double ms;
            long k;
            inChild([&] {
                GrowOptions o;
                o.count = int64_t(N);
                o.seed = 1;
                o.synthesis.pointsPerStrand = 32;
                auto t0 = Clock::now();
                Strands s = grow(mesh, o);
                auto t1 = Clock::now();
                if (s.strandCount() != N) std::abort();
                return std::chrono::duration<double, std::milli>(t1 - t0).count();
            }, &ms, &k);
            g.push_back(ms);
            gk = std::max(gk, k);
            inChild([&] {
                auto t0 = Clock::now();
                volatile std::size_t keep = plainWrite(N, 32, 4);
                (void)keep;
                auto t1 = Clock::now();
                return std::chrono::duration<double, std::milli>(t1 - t0).count();
            }, &ms, &k);
            w.push_back(ms);
            wk = std::max(wk, k);
            inChild([&] {
                double second = 0.0;
                volatile std::size_t keep = plainWrite(N, 32, 4, &second);
                (void)keep;
                return second;
            }, &ms, &k);
            h.push_back(ms);
        }
        std::sort(g.begin(), g.end());
        std::sort(w.begin(), w.end());
        std::sort(h.begin(), h.end());
        double gm = g[reps / 2], wm = w[reps / 2], hm = h[reps / 2];
        std::printf("| %zu | %.1f | %.3g | %.0f | %.1f | %.0f | %.2fx | %.1f |\n", N, gm,
                    double(N) / (gm / 1000.0), gk / 1024.0, wm, wk / 1024.0, gm / wm, hm);
    }
    return 0;
}

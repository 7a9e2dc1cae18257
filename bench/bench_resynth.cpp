// SPDX-License-Identifier: Apache-2.0
// Real-time re-synthesis (issue 14): resynthesize in place frame after frame, resynthesize
// followed by the styling benchmark's four-operation stack, grow into reused and into fresh
// buffers, for 10k, 100k and 1M strands of 32 points on the grow benchmark's mesh (head.obj
// extruded to 10 layers), on 1 and 2 threads. The peers, in the same process: a plain TBB
// parallel write of the same output bytes into memory already mapped, and into fresh memory
// with the library's allocation policy (64-byte aligned operator new, huge-page advice, first
// touch by the writing threads). Each (threads, strands) pair runs in a child process so its
// peak RSS is its own.
#include <hairmesh/hairmesh.hpp>
#include <hairmesh/style.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using namespace hairmesh;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point t0)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

long peakRssKiB()
{
    FILE* f = std::fopen("/proc/self/status", "r");
    char line[256];
    long kb = -1;
    while (f && std::fgets(line, sizeof line, f))
        if (std::strncmp(line, "VmHWM:", 6) == 0) kb = std::atol(line + 6);
    if (f) std::fclose(f);
    return kb;
}

std::string thpMode()
{
    FILE* f = std::fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r");
    char line[128] = {};
    if (!f) return "unknown";
    if (!std::fgets(line, sizeof line, f)) line[0] = 0;
    std::fclose(f);
    std::string s(line);
    const auto a = s.find('['), b = s.find(']');
    return a != std::string::npos && b > a ? s.substr(a + 1, b - a - 1) : "unknown";
}

HairMesh makeMesh()
{
    HairMesh m = readObj(std::string(HAIRMESH_BENCH_DATA) + "/head.obj", ObjOptions{{"scalp"}});
    ExtrudeOptions ex;
    ex.distance = 1.0;
    for (int i = 0; i < 9; ++i) m.extrudeAll(ex);  // layers 0..9
    return m;
}

Style stack4()  // bench_style's four-operation stack
{
    Style s;
    s.seed = 1;
    StyleOp curl = makeStyleOp(StyleOpType::Curl);
    curl.radius = 0.2;
    curl.variation = 0.2;
    StyleOp frizz = makeStyleOp(StyleOpType::Frizz);
    StyleOp clump = makeStyleOp(StyleOpType::Clump);
    clump.clumps = 4;
    StyleOp length = makeStyleOp(StyleOpType::Length);
    length.fraction = 0.9;
    length.variation = 0.2;
    s.operations = {clump, curl, frizz, length};
    return s;
}

// Arrays written by the peer: sizes in bytes, allocated as the library does.
struct Arrays {
    std::vector<std::size_t> bytes;
    std::vector<char*> data;
    explicit Arrays(std::vector<std::size_t> b) : bytes(std::move(b)) {}
    void allocate()
    {
        for (std::size_t n : bytes) {
            char* p = static_cast<char*>(::operator new(n, std::align_val_t{64}));
            const std::uintptr_t huge = std::uintptr_t(1) << 21;
            std::uintptr_t a = (std::uintptr_t(p) + huge - 1) & ~(huge - 1);
            std::uintptr_t e = (std::uintptr_t(p) + n) & ~(huge - 1);
            if (e > a) (void)madvise(reinterpret_cast<void*>(a), e - a, MADV_HUGEPAGE);
            data.push_back(p);
        }
    }
    void release()
    {
        for (char* p : data) ::operator delete(p, std::align_val_t{64});
        data.clear();
    }
    std::size_t total() const
    {
        std::size_t t = 0;
        for (std::size_t n : bytes) t += n;
        return t;
    }
    // Every array in N parallel slices (a strand's share each), the way the library writes.
    void write(std::size_t N)
    {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, N, 1024),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t k = 0; k < bytes.size(); ++k) {
                                  const std::size_t per = bytes[k] / N;
                                  float* p = reinterpret_cast<float*>(data[k] + r.begin() * per);
                                  const std::size_t n = (r.end() - r.begin()) * per / 4;
                                  for (std::size_t q = 0; q < n; ++q) p[q] = float(q & 255);
                              }
                          });
    }
};

struct Row {
    double v[3];  // median, min, max
};
Row stats(std::vector<double> x)
{
    std::sort(x.begin(), x.end());
    return {{x[x.size() / 2], x.front(), x.back()}};
}

// Figures of one (threads, strands) pair, sent from the child.
struct Result {
    Row resynth, mapped, fresh, styled, growReused, growFresh, growMapped, growFreshWrite;
    double outBytes, growBytes;
    long peakKiB;
};

void move(HairMesh& m, int frame)
{
    Span<Vec3> p = m.positions();
    for (std::size_t v = 0; v < m.vertexCount(); ++v)
        if (m.vertexLayers()[v] > 0) p[v] += Vec3(0.001 * std::sin(0.1 * frame), 0.0, 0.0);
}

Result measure(std::size_t N, int threads, int reps)
{
    setMaxThreads(threads);
    HairMesh mesh = makeMesh();
    GrowOptions o;
    o.count = int64_t(N);
    o.seed = 1;
    o.synthesis.pointsPerStrand = 32;
    Result r{};
    Strands s = grow(mesh, o);
    const std::size_t P = s.pointCount();
    ResynthesisOptions inPlace;
    inPlace.commit = Commit::InPlace;
    resynthesize(s, mesh, inPlace);  // the first frame
    std::vector<double> t;
    for (int k = 0; k < reps; ++k) {
        move(mesh, k);
        auto t0 = Clock::now();
        resynthesize(s, mesh, inPlace);
        t.push_back(msSince(t0));
    }
    r.resynth = stats(t);
    r.peakKiB = peakRssKiB();  // the strands, the mesh, the first frames

    Arrays out({3 * P * sizeof(float), P * sizeof(float), (N + 1) * sizeof(int64_t)});
    r.outBytes = double(out.total());
    out.allocate();
    out.write(N);
    t.clear();
    for (int k = 0; k < reps; ++k) {
        auto t0 = Clock::now();
        out.write(N);
        t.push_back(msSince(t0));
    }
    r.mapped = stats(t);
    out.release();
    t.clear();
    for (int k = 0; k < reps; ++k) {
        auto t0 = Clock::now();
        out.allocate();
        out.write(N);
        t.push_back(msSince(t0));
        out.release();
    }
    r.fresh = stats(t);

    const Style style = stack4();
    t.clear();
    for (int k = 0; k < std::max(2, reps / 2); ++k) {
        move(mesh, k);
        auto t0 = Clock::now();
        resynthesize(s, mesh, inPlace);
        applyStyle(s, mesh, style, Commit::InPlace);
        t.push_back(msSince(t0));
    }
    r.styled = stats(t);

    // grow: into the strands' own arrays, and into fresh ones.
    t.clear();
    for (int k = 0; k < reps; ++k) {
        auto t0 = Clock::now();
        growInto(s, mesh, o);
        t.push_back(msSince(t0));
    }
    r.growReused = stats(t);
    Arrays all({3 * P * sizeof(float), P * sizeof(float), (N + 1) * sizeof(int64_t),
                N * sizeof(int32_t), N * sizeof(int32_t), (N + 1) * sizeof(int64_t),
                s.weights.size() * sizeof(double), 3 * N * sizeof(double)});
    r.growBytes = double(all.total());
    s = Strands();
    t.clear();
    for (int k = 0; k < reps; ++k) {
        auto t0 = Clock::now();
        Strands g = grow(mesh, o);
        t.push_back(msSince(t0));
        if (g.strandCount() != N) std::abort();
    }
    r.growFresh = stats(t);
    t.clear();
    for (int k = 0; k < reps; ++k) {
        auto t0 = Clock::now();
        all.allocate();
        all.write(N);
        t.push_back(msSince(t0));
        all.release();
    }
    r.growFreshWrite = stats(t);
    all.allocate();
    all.write(N);
    t.clear();
    for (int k = 0; k < reps; ++k) {
        auto t0 = Clock::now();
        all.write(N);
        t.push_back(msSince(t0));
    }
    r.growMapped = stats(t);
    all.release();
    return r;
}

bool inChild(std::size_t N, int threads, int reps, Result& r)
{
    int fd[2];
    if (pipe(fd) != 0) return false;
    pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        Result x = measure(N, threads, reps);
        if (write(fd[1], &x, sizeof x) != ssize_t(sizeof x)) _exit(1);
        _exit(0);
    }
    close(fd[1]);
    const bool ok = read(fd[0], &r, sizeof r) == ssize_t(sizeof r);
    close(fd[0]);
    waitpid(pid, nullptr, 0);
    return ok;
}

std::string cell(const Row& x)
{
    char b[96];
    std::snprintf(b, sizeof b, "%.1f (%.1f-%.1f)", x.v[0], x.v[1], x.v[2]);
    return b;
}

} // namespace

int main(int argc, char** argv)
{
    const int reps = argc > 1 ? std::atoi(argv[1]) : 5;
    const char* isa = std::getenv("HAIRMESH_SIMD");
    std::printf("32 points a strand, head.obj extruded to 10 layers; median (min-max) of %d runs "
                "in ms; transparent huge pages: %s; synthesis code: %s\n\n",
                reps, thpMode().c_str(), isa && *isa ? isa : "the widest the CPU has");
    std::printf("| threads | strands | resynth | mapped write | ratio | fresh write | "
                "fresh / mapped | resynth+style4 | ratio | strands/s | GB/s | peak RSS (MiB) |\n");
    std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    std::vector<std::pair<int, std::size_t>> runs;
    for (int th : {1, 2})
        for (std::size_t N : {std::size_t(10000), std::size_t(100000), std::size_t(1000000)})
            runs.push_back({th, N});
    std::vector<Result> res(runs.size());
    for (std::size_t k = 0; k < runs.size(); ++k) {
        if (!inChild(runs[k].second, runs[k].first, reps, res[k])) return 1;
        const Result& r = res[k];
        const double ms = r.resynth.v[0];
        std::printf("| %d | %zu | %s | %s | %.2fx | %s | %.2fx | %s | %.1fx | %.3g | %.2f | "
                    "%.0f |\n",
                    runs[k].first, runs[k].second, cell(r.resynth).c_str(), cell(r.mapped).c_str(),
                    ms / r.mapped.v[0], cell(r.fresh).c_str(), r.fresh.v[0] / r.mapped.v[0],
                    cell(r.styled).c_str(), r.styled.v[0] / r.mapped.v[0],
                    double(runs[k].second) / (ms / 1e3), r.outBytes / (ms * 1e6),
                    r.peakKiB / 1024.0);
        std::fflush(stdout);
    }
    std::printf("\n| threads | strands | grow into reused | mapped write (grow's bytes) | ratio | "
                "grow fresh | fresh write | ratio | grow strands/s |\n");
    std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (std::size_t k = 0; k < runs.size(); ++k) {
        const Result& r = res[k];
        std::printf("| %d | %zu | %s | %s | %.2fx | %s | %s | %.2fx | %.3g |\n", runs[k].first,
                    runs[k].second, cell(r.growReused).c_str(), cell(r.growMapped).c_str(),
                    r.growReused.v[0] / r.growMapped.v[0], cell(r.growFresh).c_str(),
                    cell(r.growFreshWrite).c_str(), r.growFresh.v[0] / r.growFreshWrite.v[0],
                    double(runs[k].second) / (r.growFresh.v[0] / 1e3));
    }
    // Growth from 10k to 1M (linear: 100x the strands, 100x the time).
    std::printf("\ngrowth 10k -> 1M (x100 strands): resynth 1 thread %.0fx, 2 threads %.0fx\n",
                res[2].resynth.v[0] / res[0].resynth.v[0],
                res[5].resynth.v[0] / res[3].resynth.v[0]);
    return 0;
}

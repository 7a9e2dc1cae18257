// SPDX-License-Identifier: Apache-2.0
// Volumes (issue 15): density of the grow benchmark's strands (head scalp, 10 layers, 32 points
// a strand) against OpenVDB's own point paths on the same points, mesh-only density against
// growing + rasterising, and a shadow volume against a per-voxel ray marcher. Each measurement
// runs in a child process, so its added peak RSS is its own. Peers in the same run:
// - tools::createPointMask of the strand points: topology only, the fastest thing OpenVDB does
//   with points;
// - points::createPointDataGrid + points::FrustumRasterizer::rasterizeUniformDensity in
//   ACCUMULATE mode with scaleByVoxelVolume (its defaults, MAXIMUM without volume scaling,
//   give a maximum of per-point weights, not a density);
// - a ray marcher (written here, OpenVDB's BoxSampler): from each voxel of the box toward the
//   light in half-voxel steps; timed on a sample of voxels and scaled to the box.
// Usage: bench_volume [strands] [voxel size in cm] [repetitions] (default 100000 0.1 3).
#include <hairmesh/hairmesh.hpp>

#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>
#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/points/PointConversion.h>
#include <openvdb/points/PointRasterizeFrustum.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/PointsToMask.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using namespace hairmesh;
using Clock = std::chrono::steady_clock;

static long statusKiB(const char* key)
{
    FILE* f = std::fopen("/proc/self/status", "r");
    char line[256];
    long kb = -1;
    const std::size_t n = std::strlen(key);
    while (f && std::fgets(line, sizeof line, f))
        if (std::strncmp(line, key, n) == 0) kb = std::atol(line + n);
    if (f) std::fclose(f);
    return kb;
}

static double msSince(Clock::time_point t0)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Measure {
    double ms = -1;
    long addedKiB = -1; // peak RSS above the RSS the child started with
    double extra = 0;   // a figure the body reports (voxels, ...)
};

template <typename F> static Measure inChild(F f)
{
    int fd[2];
    Measure m;
    if (pipe(fd) != 0) return m;
    pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        const long start = statusKiB("VmRSS:");
        Measure r;
        r.ms = f(r.extra);
        r.addedKiB = statusKiB("VmHWM:") - start;
        if (write(fd[1], &r, sizeof r) < 0) _exit(1);
        _exit(0);
    }
    close(fd[1]);
    if (read(fd[0], &m, sizeof m) <= 0) m.ms = -1;
    close(fd[0]);
    waitpid(pid, nullptr, 0);
    return m;
}

static HairMesh makeMesh()
{
    HairMesh m = readObj(std::string(HAIRMESH_BENCH_DATA) + "/head.obj", ObjOptions{{"scalp"}});
    ExtrudeOptions ex;
    ex.distance = 1.0;
    for (int i = 0; i < 9; ++i)
        m.extrudeAll(ex); // layers 0..9, as bench_grow
    m.setUnits(Units::Centimetres);
    return m;
}

struct PointList { // tools::createPointMask's point-list interface
    const std::vector<openvdb::Vec3R>* p;
    std::size_t size() const { return p->size(); }
    void getPos(std::size_t i, openvdb::Vec3R& x) const { x = (*p)[i]; }
};

struct Row {
    std::vector<double> ms;
    long kib = 0;
    double extra = 0;
    void add(const Measure& m)
    {
        ms.push_back(m.ms);
        kib = std::max(kib, m.addedKiB);
        extra = m.extra;
    }
    double median() const
    {
        std::vector<double> s = ms;
        std::sort(s.begin(), s.end());
        return s.empty() ? 0 : s[s.size() / 2];
    }
    double lo() const { return *std::min_element(ms.begin(), ms.end()); }
    double hi() const { return *std::max_element(ms.begin(), ms.end()); }
};

int main(int argc, char** argv)
{
    const std::size_t N = argc > 1 ? std::size_t(std::atoll(argv[1])) : 100000;
    const double h = argc > 2 ? std::atof(argv[2]) : 0.1;
    const int reps = argc > 3 ? std::max(1, std::atoi(argv[3])) : 3;
    openvdb::initialize();
    HairMesh mesh = makeMesh();
    GrowOptions g;
    g.count = int64_t(N);
    g.seed = 1;
    g.synthesis.pointsPerStrand = 32;
    Strands strands = grow(mesh, g);
    std::vector<openvdb::Vec3R> pts(strands.pointCount());
    std::vector<openvdb::Vec3f> ptsF(strands.pointCount());
    for (std::size_t i = 0; i < pts.size(); ++i) {
        pts[i] = openvdb::Vec3R(strands.points[3 * i], strands.points[3 * i + 1],
                                strands.points[3 * i + 2]);
        ptsF[i] = openvdb::Vec3f(pts[i]);
    }
    auto xf = openvdb::math::Transform::createLinearTransform(h);
    VolumeOptions vo;
    vo.voxelSize = h;

    std::printf("%zu strands x 32 points (%zu points), voxel %g cm, median of %d (min-max)\n\n", N,
                pts.size(), h, reps);
    std::printf("| threads | case | ms | min-max | added peak RSS (MiB) | note |\n");
    std::printf("|---:|---|---:|---:|---:|---|\n");
    for (int threads : {1, 2}) {
        setMaxThreads(threads);
        Row ours, mask, frustum, meshOnly, growRaster, shadow, marcher;
        for (int r = 0; r < reps; ++r) {
            ours.add(inChild([&](double& extra) {
                auto t0 = Clock::now();
                Volume v = Volume::fromStrands(strands, vo);
                double ms = msSince(t0);
                extra = double(v.activeVoxelCount());
                return ms;
            }));
            mask.add(inChild([&](double& extra) {
                auto t0 = Clock::now();
                PointList pl{&pts};
                auto m = openvdb::tools::createPointMask(pl, *xf);
                double ms = msSince(t0);
                extra = double(m->activeVoxelCount());
                return ms;
            }));
            frustum.add(inChild([&](double& extra) {
                auto t0 = Clock::now();
                auto pdg =
                    openvdb::points::createPointDataGrid<openvdb::points::NullCodec,
                                                         openvdb::points::PointDataGrid>(ptsF, *xf);
                openvdb::points::FrustumRasterizerSettings st(*xf);
                st.scaleByVoxelVolume = true;
                openvdb::points::FrustumRasterizer<openvdb::points::PointDataGrid> fr(st);
                fr.addPoints(pdg, false);
                auto d = fr.rasterizeUniformDensity(openvdb::points::RasterMode::ACCUMULATE, false,
                                                    1.0f);
                double ms = msSince(t0);
                extra = double(d->activeVoxelCount());
                return ms;
            }));
            meshOnly.add(inChild([&](double& extra) {
                auto t0 = Clock::now();
                Volume v = Volume::fromMesh(mesh, g, vo);
                double ms = msSince(t0);
                extra = double(v.activeVoxelCount());
                return ms;
            }));
            growRaster.add(inChild([&](double& extra) {
                auto t0 = Clock::now();
                Volume v = Volume::fromStrands(grow(mesh, g), vo);
                double ms = msSince(t0);
                extra = double(v.activeVoxelCount());
                return ms;
            }));
        }
        // Shadow volume and ray marcher on one density (built once, outside the timing).
        Volume density = Volume::fromStrands(strands, vo);
        ShadowOptions so;
        so.light.vector = Vec3(0.3, -1.0, 0.2);
        IndexBox box = density.indexBox();
        for (int r = 0; r < reps; ++r) {
            shadow.add(inChild([&](double& extra) {
                auto t0 = Clock::now();
                Volume t = density.transmittance(so);
                double ms = msSince(t0);
                extra = double(box.voxelCount());
                return ms;
            }));
            marcher.add(inChild([&](double& extra) {
                // The reference marcher: per voxel, half-voxel trapezoid steps toward the light
                // until leaving the box; 20000 random voxels, scaled to the box's voxel count.
                const std::string path = "/tmp/bench_volume_density.vdb";
                density.write(path);
                openvdb::io::File f(path);
                f.open();
                auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(f.readGrid("density"));
                f.close();
                auto acc = grid->getConstAccessor();
                openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor,
                                            openvdb::tools::BoxSampler>
                    smp(acc, grid->transform());
                const Vec3 dir = -glm::normalize(so.light.vector);
                const Vec3 lo = h * Vec3(box.min[0] - 2.5, box.min[1] - 2.5, box.min[2] - 2.5);
                const Vec3 hi = h * Vec3(box.max[0] + 2.5, box.max[1] + 2.5, box.max[2] + 2.5);
                const int samples = 20000;
                uint64_t state = 7;
                double sink = 0.0;
                auto t0 = Clock::now();
                for (int s = 0; s < samples; ++s) {
                    state = state * 6364136223846793005ull + 1442695040888963407ull;
                    Vec3 x(box.min[0] + double((state >> 20) % uint64_t(box.dims()[0])),
                           box.min[1] + double((state >> 30) % uint64_t(box.dims()[1])),
                           box.min[2] + double((state >> 40) % uint64_t(box.dims()[2])));
                    x *= h;
                    double tau = 0.0, prev = smp.wsSample(openvdb::Vec3d(x.x, x.y, x.z));
                    for (double sp = 0.5 * h;; sp += 0.5 * h) {
                        Vec3 p = x + sp * dir;
                        if (glm::any(glm::lessThan(p, lo)) || glm::any(glm::greaterThan(p, hi)))
                            break;
                        double rho = smp.wsSample(openvdb::Vec3d(p.x, p.y, p.z));
                        tau += 0.25 * h * (prev + rho);
                        prev = rho;
                    }
                    sink += std::exp(-tau);
                }
                double ms = msSince(t0) * double(box.voxelCount()) / samples;
                extra = sink;
                // Run on one thread and divided by the thread count (ideal scaling).
                return ms / threads;
            }));
        }
        auto row = [&](const char* name, const Row& r, const char* note) {
            std::printf("| %d | %s | %.0f | %.0f-%.0f | %.0f | %s |\n", threads, name, r.median(),
                        r.lo(), r.hi(), double(r.kib) / 1024.0, note);
        };
        char buf[256];
        std::snprintf(buf, sizeof buf, "%.3g active voxels, %.3g voxels/s", ours.extra,
                      ours.extra / (ours.median() / 1000.0));
        row("ours: density of strands", ours, buf);
        std::snprintf(buf, sizeof buf, "%.3g active voxels; ours / mask %.2f", mask.extra,
                      ours.median() / mask.median());
        row("OpenVDB createPointMask", mask, buf);
        std::snprintf(buf, sizeof buf, "%.3g active voxels; frustum / ours %.2f", frustum.extra,
                      frustum.median() / ours.median());
        row("OpenVDB PointDataGrid + FrustumRasterizer", frustum, buf);
        std::snprintf(buf, sizeof buf, "grow+raster / mesh-only %.2f",
                      growRaster.median() / meshOnly.median());
        row("ours: density from the mesh alone", meshOnly, buf);
        row("grow + density of strands", growRaster, "");
        std::snprintf(buf, sizeof buf, "box %.3g voxels; shadow / density %.2f", shadow.extra,
                      shadow.median() / ours.median());
        row("ours: transmittance, directional light", shadow, buf);
        std::snprintf(buf, sizeof buf, "scaled from 20000 voxels; marcher / ours %.1f",
                      marcher.median() / shadow.median());
        row("ray marcher (per voxel)", marcher, buf);
        std::fflush(stdout);
    }
    return 0;
}

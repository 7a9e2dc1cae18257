// SPDX-License-Identifier: Apache-2.0
// Simulation (paper 4): ours against Bullet's btMultiBody (Featherstone, double precision) on
// the same chains: the same links (uniform rods: mass, inertia), spherical joints with the same
// bending/twisting stiffness and joint damping (explicit joint torques applied every Bullet
// sub-step), gravity, air drag, time step and sub-steps, no collisions, one thread. Bullet has
// no layer coupling: ours runs without it like for like and with it beside. Then a 10,000-vertex
// mesh with a sphere body on 1 and 2 threads, and how the cost grows from 1k to 100k vertices.
// Prints Markdown for docs/benchmarks.md. HAIRMESH_BENCH_QUICK=1 runs fewer frames.
#include <fixtures/grid.hpp>
#include <hairmesh/hairmesh.hpp>
#include <hairmesh/sim.hpp>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <vector>

using namespace hairmesh;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of the calling thread: for one-thread runs it ignores the time slices other
// processes take on this shared machine (not their cache and memory traffic).
double threadCpu()
{
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Spread {
    double median, low, high;
};
Spread spread(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return {v[v.size() / 2], v.front(), v.back()};
}

// A grid of nx x ny quads (unit spacing, in cm) hanging its hair along `step`, `layers` times.
HairMesh gridHair(int nx, int ny, int layers, const Vec3& step)
{
    HairMesh m = fixtures::gridMesh(nx, ny, [](int i, int j) { return Vec3(i, 0.0, j); });
    fixtures::extrudeTranslated(m, layers, step);
    m.setUnits(Units::Centimetres);
    return m;
}

// The Fig. 12 scene of the tests: a 30-vertex scalp (6 x 5 vertices) extruded 4 times.
HairMesh fig12()
{
    HairMesh m = fixtures::gridMesh(5, 4, [](int i, int j) {
        double x = i - 2.5, z = j - 2.0;
        return Vec3(x, -0.05 * (x * x + z * z), z);
    });
    fixtures::extrudeTranslated(m, 4, Vec3(0.0, -1.5, 1.5));
    m.setUnits(Units::Centimetres);
    return m;
}

// ---- Bullet: one btMultiBody per root, its links the same rods as ours -----------------------

struct BulletScene {
    std::unique_ptr<btDefaultCollisionConfiguration> config;
    std::unique_ptr<btCollisionDispatcher> dispatcher;
    std::unique_ptr<btDbvtBroadphase> broadphase;
    std::unique_ptr<btMultiBodyConstraintSolver> solver;
    std::unique_ptr<btMultiBodyDynamicsWorld> world;
    std::vector<std::unique_ptr<btMultiBody>> bodies;
    double damping = 0.0;
    std::vector<double> pivotInertia;  // per body and link: for the joint damping torque
    std::vector<double> k;             // per body and link: ours' automatic bend stiffness
};

btQuaternion rotationFromZ(const btVector3& d)
{
    btVector3 z(0, 0, 1);
    btVector3 axis = z.cross(d);
    double c = z.dot(d);
    if (c < -1.0 + 1e-12) return btQuaternion(btVector3(1, 0, 0), M_PI);
    btQuaternion q(axis.x(), axis.y(), axis.z(), 1.0 + c);
    q.normalize();
    return q;
}

// Springs at every spherical joint: tau = -k phi - c omega (explicit, every Bullet sub-step).
void jointSprings(btDynamicsWorld* w, btScalar)
{
    auto* scene = static_cast<BulletScene*>(w->getWorldUserInfo());
    std::size_t at = 0;
    for (auto& mb : scene->bodies) {
        for (int i = 0; i < mb->getNumLinks(); ++i, ++at) {
            const btScalar* q = mb->getJointPosMultiDof(i);  // x, y, z, w
            const btScalar* v = mb->getJointVelMultiDof(i);
            double s = q[3] < 0.0 ? -2.0 : 2.0;
            double c = scene->damping * scene->pivotInertia[at];
            double k = scene->k[at];
            btScalar tau[3] = {-k * s * q[0] - c * v[0], -k * s * q[1] - c * v[1],
                               -k * s * q[2] - c * v[2]};
            mb->addJointTorqueMultiDof(i, tau);
        }
    }
}

// Chains only (Bullet's multibodies are trees of one root; the benchmark meshes are chains).
std::unique_ptr<BulletScene> bulletScene(const HairMesh& mesh, const SimParameters& p)
{
    auto s = std::make_unique<BulletScene>();
    s->config = std::make_unique<btDefaultCollisionConfiguration>();
    s->dispatcher = std::make_unique<btCollisionDispatcher>(s->config.get());
    s->broadphase = std::make_unique<btDbvtBroadphase>();
    s->solver = std::make_unique<btMultiBodyConstraintSolver>();
    s->world = std::make_unique<btMultiBodyDynamicsWorld>(s->dispatcher.get(), s->broadphase.get(),
                                                          s->solver.get(), s->config.get());
    s->world->setGravity(btVector3(0, -981.0, 0));
    s->damping = p.jointDamping;
    Span<const Vec3> pos = mesh.positions();
    Span<const int32_t> parent = mesh.vertexParents(), layer = mesh.vertexLayers();
    std::vector<std::vector<int32_t>> chains(mesh.vertexCount());
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
        if (layer[v] > 0) chains[mesh.rootVertex(int32_t(v))].push_back(int32_t(v));
    for (std::size_t r = 0; r < chains.size(); ++r) {
        std::vector<int32_t>& c = chains[r];
        if (c.empty()) continue;
        std::sort(c.begin(), c.end(), [&](int32_t a, int32_t b) { return layer[a] < layer[b]; });
        // Base: fixed at the root vertex, oriented like the first link.
        Vec3 d0 = glm::normalize(pos[c[0]] - pos[r]);
        btQuaternion q0 = rotationFromZ(btVector3(d0.x, d0.y, d0.z));
        auto mb = std::make_unique<btMultiBody>(int(c.size()), 0.0, btVector3(0, 0, 0), true,
                                                false);
        mb->setBasePos(btVector3(pos[r].x, pos[r].y, pos[r].z));
        mb->setWorldToBaseRot(q0.inverse());
        btQuaternion parentRot = q0;
        double prevHalf = 0.0;
        for (std::size_t i = 0; i < c.size(); ++i) {
            int32_t v = c[i], b = parent[v];
            Vec3 d = pos[v] - pos[b];
            double L = glm::length(d);
            double m = p.linearDensity * L, rr = p.linkRadius > 0.0 ? p.linkRadius : 0.05 * L;
            double ip = m * (L * L / 12.0 + rr * rr / 4.0), ia = m * rr * rr / 2.0;
            btQuaternion qi = rotationFromZ(btVector3(d.x, d.y, d.z) / L);
            // Bullet: rotParentToThis takes parent-frame vectors to this frame.
            btQuaternion rel = qi.inverse() * parentRot;
            mb->setupSpherical(int(i), m, btVector3(ip, ip, ia), int(i) - 1, rel,
                               btVector3(0, 0, prevHalf), btVector3(0, 0, L / 2),
                               true);
            s->pivotInertia.push_back(ip + m * L * L / 4.0);
            // Ours' automatic stiffness: ratio * density * g * H^2 / 2, H the chain's length.
            double H = 0.0;
            for (int32_t u : c) H += glm::length(pos[u] - pos[parent[u]]);
            s->k.push_back(p.stiffnessRatio * p.linearDensity * 981.0 * H * H / 2.0);
            parentRot = qi;
            prevHalf = L / 2;
        }
        mb->finalizeMultiDof();
        mb->setLinearDamping(p.airDrag);
        mb->setAngularDamping(p.angularDrag);
        mb->setHasSelfCollision(false);
        mb->setUseGyroTerm(true);
        s->world->addMultiBody(mb.get());
        s->bodies.push_back(std::move(mb));
    }
    s->world->setInternalTickCallback(jointSprings, s.get(), true);
    return s;
}

// The scalp shaken sinusoidally (2 cm at 2 Hz along x): the base moves in Bullet, the anchors
// in ours.
Vec3 shake(double t) { return Vec3(2.0 * std::sin(2.0 * M_PI * 2.0 * t), 0.0, 0.0); }

// Seconds per frame (thread CPU time), median of `repeats` runs of `frames` frames.
template <typename Step> Spread timeFrames(int repeats, int frames, Step&& step)
{
    std::vector<double> t;
    for (int r = 0; r < repeats; ++r) {
        double c0 = threadCpu();
        for (int f = 0; f < frames; ++f) step(f);
        t.push_back((threadCpu() - c0) / frames);
    }
    return spread(t);
}

void compareWithBullet(const char* name, const HairMesh& mesh, int frames, int repeats,
                       double maxSubstep)
{
    const double fps = 60.0;
    SimParameters p;
    p.maxSubstep = maxSubstep;
    p.sagFree = false;  // Bullet's springs rest at the modeled shape too
    Simulator probe(mesh, p);
    const int sub = probe.stats().substeps > 0 ? probe.stats().substeps
                                               : int(std::ceil((1.0 / fps) / p.maxSubstep - 1e-9));
    SimParameters uncoupled = p;
    uncoupled.couple = false;
    Simulator ours(mesh, uncoupled), coupled(mesh, p);
    std::unique_ptr<BulletScene> bullet = bulletScene(mesh, p);
    Span<const Vec3> pos = mesh.positions();
    std::vector<btVector3> bases;
    for (auto& mb : bullet->bodies) bases.push_back(mb->getBasePos());
    Spread tb = timeFrames(repeats, frames, [&](int f) {
        Vec3 s = shake(f / fps);
        for (std::size_t i = 0; i < bullet->bodies.size(); ++i)
            bullet->bodies[i]->setBasePos(bases[i] + btVector3(s.x, s.y, s.z));
        bullet->world->stepSimulation(btScalar(1.0 / fps), sub, btScalar(1.0 / (fps * sub)));
    });
    auto stepOurs = [&](Simulator& sim) {
        return [&](int f) {
            RigidTransform t;
            t.translation = shake(f / fps);
            sim.setScalpTransform(t);
            sim.step(1.0 / fps);
        };
    };
    Spread to = timeFrames(repeats, frames, stepOurs(ours));
    Spread tc = timeFrames(repeats, frames, stepOurs(coupled));
    (void)pos;
    std::printf("| %s | %zu | %d | %.1f (%.1f-%.1f) | %.1f (%.1f-%.1f) | %.2f | %.1f (%.1f-%.1f) "
                "| %.0f | %.0fx |\n",
                name, ours.stats().links, sub, tb.median * 1e6, tb.low * 1e6, tb.high * 1e6,
                to.median * 1e6, to.low * 1e6, to.high * 1e6, to.median / tb.median,
                tc.median * 1e6, tc.low * 1e6, tc.high * 1e6, 1.0 / tc.median,
                (1.0 / tc.median) / 92.0);
}

// Seconds per frame of a mesh with a sphere under it, shaken, on `threads` threads: thread CPU
// time on one thread (immune to the shared machine's time slicing), wall time on more.
Spread timeMesh(const HairMesh& mesh, int threads, int frames, int repeats,
                InternalVertices internal = InternalVertices::Simulate)
{
    setMaxThreads(threads);
    SimParameters p;
    p.internalVertices = internal;
    Simulator sim(mesh, p);
    Span<const Vec3> pos = mesh.positions();
    Vec3 lo(1e300), hi(-1e300);
    for (const Vec3& q : pos) { lo = glm::min(lo, q); hi = glm::max(hi, q); }
    sim.setSpheres({SimSphere{0.5 * (lo + hi) + Vec3(0.0, 0.0, 0.3 * (hi.z - lo.z)),
                              0.25 * (hi.x - lo.x)}});
    std::vector<double> t;
    for (int r = 0; r < repeats; ++r) {
        auto t0 = Clock::now();
        double c0 = threadCpu();
        for (int f = 0; f < frames; ++f) {
            RigidTransform tr;
            tr.translation = shake(f / 60.0);
            sim.setScalpTransform(tr);
            sim.step(1.0 / 60.0);
        }
        t.push_back((threads == 1 ? threadCpu() - c0 : since(t0)) / frames);
    }
    setMaxThreads(0);
    return spread(t);
}

} // namespace

int main()
{
    const bool quick = std::getenv("HAIRMESH_BENCH_QUICK") != nullptr;
    const int repeats = quick ? 3 : 5;
    std::printf("Per frame at 60 fps (default sub-steps), one thread, thread CPU time, median "
                "(min-max) of %d runs; Bullet %s, double precision.\n\n",
                repeats, "3.24 btMultiBody");
    std::printf("| scene | links | sub-steps | Bullet us | ours, uncoupled us | ratio | ours, "
                "coupled us | coupled fps | x paper's 92 fps |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    setMaxThreads(1);
    compareWithBullet("Fig. 12 (150 vertices, 5 layers)", fig12(), quick ? 100 : 600, repeats,
                      1.0 / 240.0);
    // 30 links of 0.5 cm whip: ours needs 1/960 s sub-steps there (docs/simulation.md).
    compareWithBullet("120 chains x 30 links", gridHair(11, 9, 30, Vec3(0.0, -0.5, 0.2)),
                      quick ? 10 : 60, repeats, 1.0 / 960.0);
    setMaxThreads(0);

    std::printf("\nInternal vertices (Fig. 12 scene and 10k mesh), one thread, CPU ms a frame:\n\n"
                "| mesh | simulated | re-solved by 3.3 |\n|---|---|---|\n");
    for (int q : {0, 1}) {
        HairMesh m = q == 0 ? fig12() : gridHair(49, 49, 3, Vec3(0.0, -1.0, 0.3));
        Spread a = timeMesh(m, 1, quick ? 20 : 60, repeats, InternalVertices::Simulate);
        Spread b = timeMesh(m, 1, quick ? 20 : 60, repeats, InternalVertices::Resolve);
        std::printf("| %zu vertices | %.3f (%.3f-%.3f) | %.3f (%.3f-%.3f) |\n", m.vertexCount(),
                    a.median * 1e3, a.low * 1e3, a.high * 1e3, b.median * 1e3, b.low * 1e3,
                    b.high * 1e3);
    }

    std::printf("\nWith a sphere body, shaken, a frame at 60 fps (1 thread: thread CPU time; 2 "
                "threads: wall time), median (min-max):\n\n"
                "| vertices | links | 1 thread ms | fps | 2 threads ms | fps | us per 1k vertices "
                "(1 thread) |\n|---|---|---|---|---|---|---|\n");
    for (int n : {16, 50, 100, 158}) {
        HairMesh m = gridHair(n - 1, n - 1, 3, Vec3(0.0, -1.0, 0.3));
        int frames = quick ? 5 : (n <= 50 ? 60 : 15);
        Spread one = timeMesh(m, 1, frames, repeats);
        Spread two = timeMesh(m, 2, frames, repeats);
        std::printf("| %zu | %zu | %.3f (%.3f-%.3f) | %.0f | %.3f (%.3f-%.3f) | %.0f | %.1f |\n",
                    m.vertexCount(), m.vertexCount() - std::size_t(n) * std::size_t(n),
                    one.median * 1e3, one.low * 1e3, one.high * 1e3, 1.0 / one.median,
                    two.median * 1e3, two.low * 1e3, two.high * 1e3, 1.0 / two.median,
                    one.median * 1e6 / (double(m.vertexCount()) / 1000.0));
    }
    return 0;
}

// SPDX-License-Identifier: Apache-2.0
// C API: the simulator (sim.hpp) and drape.
#include "capi/handles.hpp"

#include <hairmesh/sim.hpp>

using namespace hairmesh;
using namespace hairmesh::capi;

struct HMSimulatorTy : hairmesh::capi::Object {
    static constexpr hairmesh::capi::Kind kKind = hairmesh::capi::Kind::Simulator;
    HMSimulatorTy(HMContextTy* c, Simulator s) : Object(kKind, c), sim(std::move(s)) {}
    Simulator sim;
};

namespace {

SimParameters simParameters(const HMSimArguments* args, const char* what)
{
    SimParameters p;
    if (!args) return p;
    needArguments(args, sizeof(HMSimArguments), what);
    p.gravityFromUnits = args->gravityFromUnits != 0;
    p.gravity = Vec3(args->gravity[0], args->gravity[1], args->gravity[2]);
    p.linearDensity = args->linearDensity;
    p.linkRadius = args->linkRadius;
    p.bendStiffness = args->bendStiffness;
    p.twistStiffness = args->twistStiffness;
    p.stiffnessRatio = args->stiffnessRatio;
    p.jointCompliance = args->jointCompliance;
    p.couple = args->couple != 0;
    p.couplingCompliance = args->couplingCompliance;
    p.couplingRatio = args->couplingRatio;
    p.airDrag = args->airDrag;
    p.angularDrag = args->angularDrag;
    p.jointDamping = args->jointDamping;
    p.wind = Vec3(args->wind[0], args->wind[1], args->wind[2]);
    p.turbulence = args->turbulence;
    p.turbulenceScale = args->turbulenceScale;
    p.turbulencePeriod = args->turbulencePeriod;
    p.seed = args->seed;
    p.collisionMargin = args->collisionMargin;
    p.friction = args->friction;
    p.maxSubstep = args->maxSubstep;
    p.sagFree = args->sagFree != 0;
    switch (enumValue(args->internalVertices)) {
    case HM_INTERNAL_VERTICES_SIMULATE:
        p.internalVertices = InternalVertices::Simulate;
        break;
    case HM_INTERNAL_VERTICES_RESOLVE:
        p.internalVertices = InternalVertices::Resolve;
        break;
    default:
        fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), ": unknown internalVertices ",
             enumValue(args->internalVertices));
    }
    return p;
}

std::vector<SimSphere> spheresOf(const double* data, size_t count, const char* what)
{
    if (count && !data) fail(HM_ERROR_INVALID_ARGUMENT, std::string(what) + " is NULL");
    if (count > (size_t(1) << 28)) fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), ": ",
                                        count, " spheres is too many");
    std::vector<SimSphere> s(count);
    for (size_t i = 0; i < count; ++i) {
        s[i].centre = Vec3(data[4 * i], data[4 * i + 1], data[4 * i + 2]);
        s[i].radius = data[4 * i + 3];
    }
    return s;
}

} // namespace

extern "C" {

HM_API HMSimulator hmNewSimulator(HMMesh mesh, const HMSimArguments* args)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmNewSimulator: mesh");
    HM_SET_CONTEXT(m->context);
    SimParameters p = simParameters(args, "hmNewSimulator: args");
    return publish(std::make_unique<HMSimulatorTy>(m->context, Simulator(m->mesh, p)));
    HM_CATCH_END
    return nullptr;
}

HM_API HMError hmRetainSimulator(HMSimulator simulator)
{
    HM_CATCH_BEGIN
    retain(simulator, Kind::Simulator, "hmRetainSimulator: simulator");
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmReleaseSimulator(HMSimulator simulator)
{
    HM_CATCH_BEGIN
    release(simulator, Kind::Simulator, "hmReleaseSimulator: simulator");
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmSetSimulatorArguments(HMSimulator simulator, const HMSimArguments* args)
{
    HM_CATCH_BEGIN
    Use<HMSimulatorTy> s(simulator, "hmSetSimulatorArguments: simulator");
    HM_SET_CONTEXT(s->context);
    needPointer(args, "hmSetSimulatorArguments: args");
    s->sim.setParameters(simParameters(args, "hmSetSimulatorArguments: args"));
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmSetSimulatorScalpTransform(HMSimulator simulator, const double* rotation,
                                            const double* translation)
{
    HM_CATCH_BEGIN
    Use<HMSimulatorTy> s(simulator, "hmSetSimulatorScalpTransform: simulator");
    HM_SET_CONTEXT(s->context);
    RigidTransform t;
    if (rotation)
        for (int k = 0; k < 4; ++k) t.rotation[k] = rotation[k];
    if (translation) t.translation = Vec3(translation[0], translation[1], translation[2]);
    s->sim.setScalpTransform(t);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmSetSimulatorScalpPositions(HMSimulator simulator, const double* xyz,
                                            size_t count)
{
    HM_CATCH_BEGIN
    Use<HMSimulatorTy> s(simulator, "hmSetSimulatorScalpPositions: simulator");
    HM_SET_CONTEXT(s->context);
    if (count && !xyz) fail(HM_ERROR_INVALID_ARGUMENT, "hmSetSimulatorScalpPositions: xyz is NULL");
    if (count > (size_t(1) << 31))
        fail(HM_ERROR_INVALID_ARGUMENT, "hmSetSimulatorScalpPositions: count ", count,
             " is too large");
    std::vector<Vec3> p(count);
    for (size_t i = 0; i < count; ++i) p[i] = Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    s->sim.setScalpPositions(p);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmSetSimulatorSpheres(HMSimulator simulator, const double* spheres, size_t count)
{
    HM_CATCH_BEGIN
    Use<HMSimulatorTy> s(simulator, "hmSetSimulatorSpheres: simulator");
    HM_SET_CONTEXT(s->context);
    s->sim.setSpheres(spheresOf(spheres, count, "hmSetSimulatorSpheres: spheres"));
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmSetSimulatorCapsules(HMSimulator simulator, const double* capsules,
                                      size_t count)
{
    HM_CATCH_BEGIN
    Use<HMSimulatorTy> s(simulator, "hmSetSimulatorCapsules: simulator");
    HM_SET_CONTEXT(s->context);
    if (count && !capsules)
        fail(HM_ERROR_INVALID_ARGUMENT, "hmSetSimulatorCapsules: capsules is NULL");
    if (count > (size_t(1) << 28))
        fail(HM_ERROR_INVALID_ARGUMENT, "hmSetSimulatorCapsules: ", count, " is too many");
    std::vector<SimCapsule> c(count);
    for (size_t i = 0; i < count; ++i) {
        const double* d = capsules + 7 * i;
        c[i].a = Vec3(d[0], d[1], d[2]);
        c[i].b = Vec3(d[3], d[4], d[5]);
        c[i].radius = d[6];
    }
    s->sim.setCapsules(std::move(c));
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmSetSimulatorSignedDistance(HMSimulator simulator,
                                            HMSignedDistanceFunction function, void* userData)
{
    HM_CATCH_BEGIN
    Use<HMSimulatorTy> s(simulator, "hmSetSimulatorSignedDistance: simulator");
    HM_SET_CONTEXT(s->context);
    if (!function) {
        s->sim.setSignedDistance({});
    } else {
        s->sim.setSignedDistance([function, userData](const Vec3& p, Vec3* g) {
            double pt[3] = {p.x, p.y, p.z}, grad[3] = {0.0, 0.0, 0.0};
            double d = function(userData, pt, grad);
            *g = Vec3(grad[0], grad[1], grad[2]);
            return d;
        });
    }
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmStepSimulator(HMSimulator simulator, int frames, double fps,
                               HMProgressFunction progress, void* progressUserData)
{
    HM_CATCH_BEGIN
    Use<HMSimulatorTy> s(simulator, "hmStepSimulator: simulator");
    HM_SET_CONTEXT(s->context);
    if (frames <= 0) fail(HM_ERROR_INVALID_ARGUMENT, "hmStepSimulator: frames must be > 0, not ",
                          frames);
    if (!std::isfinite(fps) || fps <= 0.0)
        fail(HM_ERROR_INVALID_ARGUMENT, "hmStepSimulator: fps must be finite and > 0");
    for (int f = 0; f < frames; ++f) {
        s->sim.step(1.0 / fps);
        if (progress && !progress(progressUserData, double(f + 1) / frames))
            fail(HM_ERROR_CANCELLED, "hmStepSimulator: cancelled after frame ", f + 1);
    }
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmResetSimulator(HMSimulator simulator)
{
    HM_CATCH_BEGIN
    Use<HMSimulatorTy> s(simulator, "hmResetSimulator: simulator");
    HM_SET_CONTEXT(s->context);
    s->sim.reset();
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetSimulatorPositions(HMSimulator simulator, double* xyz, size_t capacity,
                                       size_t* count)
{
    HM_CATCH_BEGIN
    Use<HMSimulatorTy> s(simulator, "hmGetSimulatorPositions: simulator");
    HM_SET_CONTEXT(s->context);
    needOutBuffer(xyz, capacity, count, "hmGetSimulatorPositions", "xyz");
    Span<const Vec3> p = s->sim.positions();
    copyOut(std::vector<Vec3>(p.begin(), p.end()), xyz, capacity, count);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmWriteSimulatorPositions(HMSimulator simulator, HMMesh mesh)
{
    HM_CATCH_BEGIN
    Use<HMSimulatorTy> s(simulator, "hmWriteSimulatorPositions: simulator");
    HM_SET_CONTEXT(s->context);
    Use<HMMeshTy> m(mesh, "hmWriteSimulatorPositions: mesh");
    s->sim.writePositions(m->mesh);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetSimulatorStats(HMSimulator simulator, HMSimStats* stats)
{
    HM_CATCH_BEGIN
    Use<HMSimulatorTy> s(simulator, "hmGetSimulatorStats: simulator");
    HM_SET_CONTEXT(s->context);
    needArguments(stats, sizeof(HMSimStats), "hmGetSimulatorStats: stats");
    const SimStats& t = s->sim.stats();
    stats->links = t.links;
    stats->couplingEdges = t.couplingEdges;
    stats->substeps = t.substeps;
    stats->maxStretch = t.maxStretch;
    stats->maxSpeed = t.maxSpeed;
    stats->contacts = t.contacts;
    stats->time = t.time;
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmDrapeMesh(HMMesh mesh, const HMSimArguments* args, const double* spheres,
                           size_t sphereCount, int maxFrames, double fps,
                           HMProgressFunction progress, void* progressUserData)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmDrapeMesh: mesh");
    HM_SET_CONTEXT(m->context);
    DrapeOptions o;
    o.parameters = simParameters(args, "hmDrapeMesh: args");
    o.spheres = spheresOf(spheres, sphereCount, "hmDrapeMesh: spheres");
    o.maxFrames = maxFrames;
    o.fps = fps;
    o.progress = progressFn(progress, progressUserData);
    HairMesh copy = m->mesh;
    drape(copy, o);
    // Into the mesh's own storage, so its position buffer stays where it was.
    Span<const Vec3> from = static_cast<const HairMesh&>(copy).positions();
    Span<Vec3> to = m->mesh.positions();
    std::copy(from.begin(), from.end(), to.begin());
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

} // extern "C"

/* SPDX-License-Identifier: Apache-2.0 */
/* libhairmesh C API (C99): simulation on the hair mesh (paper section 4; C++: sim.hpp).
 * Included by hairmesh.h, whose opening comment states the conventions; reference:
 * docs/simulation.md. */
#ifndef HAIRMESH_SIM_H
#define HAIRMESH_SIM_H

#include <hairmesh/hairmesh_core.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Simulation --------------------------------------------------------------------------- */

typedef struct HMSimulatorTy* HMSimulator;

typedef enum HMInternalVertices {
    HM_INTERNAL_VERTICES_SIMULATE = 0, /* every inter-layer edge is a link */
    HM_INTERNAL_VERTICES_RESOLVE = 1   /* internal vertices placed by the 3.3 solver per frame */
} HMInternalVertices;

/* The parameters of sim.hpp's SimParameters, same meaning and defaults. */
typedef struct HMSimArguments {
    size_t byteSize;
    int gravityFromUnits;       /* 1: 9.81 m/s^2 along -y in the mesh's units (cm if none) */
    double gravity[3];          /* mesh units / s^2, when gravityFromUnits is 0 */
    double linearDensity;       /* mass per unit length */
    double linkRadius;          /* inertia radius, 0: 5% of the mean link length */
    double bendStiffness;       /* torque / rad; < 0: automatic from stiffnessRatio */
    double twistStiffness;
    double stiffnessRatio;
    double jointCompliance;     /* 0: rigid links */
    int couple;                 /* layer edges as coupling constraints */
    double couplingCompliance;  /* < 0: automatic from couplingRatio */
    double couplingRatio;
    double airDrag;             /* 1/s, relative to the wind */
    double angularDrag;
    double jointDamping;
    double wind[3];             /* mesh units / s */
    double turbulence;
    double turbulenceScale;
    double turbulencePeriod;
    uint64_t seed;
    double collisionMargin;
    double friction;
    double maxSubstep;          /* seconds */
    int sagFree;
    HMInternalVertices internalVertices;
} HMSimArguments;

HM_INLINE void hmInitSimArguments(HMSimArguments* a)
{
    a->byteSize = sizeof(HMSimArguments);
    a->gravityFromUnits = 1;
    a->gravity[0] = 0.0;
    a->gravity[1] = -981.0;
    a->gravity[2] = 0.0;
    a->linearDensity = 1.0;
    a->linkRadius = 0.0;
    a->bendStiffness = -1.0;
    a->twistStiffness = -1.0;
    a->stiffnessRatio = 20.0;
    a->jointCompliance = 0.0;
    a->couple = 1;
    a->couplingCompliance = -1.0;
    a->couplingRatio = 10.0;
    a->airDrag = 0.5;
    a->angularDrag = 0.5;
    a->jointDamping = 5.0;
    a->wind[0] = a->wind[1] = a->wind[2] = 0.0;
    a->turbulence = 0.0;
    a->turbulenceScale = 10.0;
    a->turbulencePeriod = 0.5;
    a->seed = 0;
    a->collisionMargin = 0.0;
    a->friction = 0.3;
    a->maxSubstep = 1.0 / 240.0;
    a->sagFree = 1;
    a->internalVertices = HM_INTERNAL_VERTICES_SIMULATE;
}

typedef struct HMSimStats {
    size_t byteSize;            /* set by the caller: sizeof(HMSimStats) */
    size_t links;
    size_t couplingEdges;
    int substeps;               /* of the last step */
    double maxStretch;          /* max | |v - parent| - L | / L after the last step */
    double maxSpeed;
    size_t contacts;
    double time;                /* simulated seconds */
} HMSimStats;

/* Called from worker threads at once (must be thread-safe): the signed distance to a body at
 * point[3] (negative inside), its gradient written to gradient[3]. */
typedef double (*HMSignedDistanceFunction)(void* userData, const double* point, double* gradient);

/* A simulator of the mesh's inter-layer edges at rest in its current positions (args NULL:
 * defaults). The mesh is copied; later changes to it do not reach the simulator. */
HM_API HMSimulator hmNewSimulator(HMMesh mesh, const HMSimArguments* args);
HM_API HMError hmRetainSimulator(HMSimulator simulator);
HM_API HMError hmReleaseSimulator(HMSimulator simulator);
HM_API HMError hmSetSimulatorArguments(HMSimulator simulator, const HMSimArguments* args);
/* Where the scalp is at the end of the next step: a rigid motion (rotation a unit quaternion
 * w, x, y, z; NULL: none) of the modeled root layer, or new root-layer positions (count = the
 * root-layer vertices, in vertex id order). */
HM_API HMError hmSetSimulatorScalpTransform(HMSimulator simulator, const double* rotation,
                                            const double* translation);
HM_API HMError hmSetSimulatorScalpPositions(HMSimulator simulator, const double* xyz,
                                            size_t count);
/* Bodies, replacing the previous ones: spheres as x, y, z, radius; capsules as ax, ay, az, bx,
 * by, bz, radius; a signed distance function (NULL: none). */
HM_API HMError hmSetSimulatorSpheres(HMSimulator simulator, const double* spheres, size_t count);
HM_API HMError hmSetSimulatorCapsules(HMSimulator simulator, const double* capsules,
                                      size_t count);
HM_API HMError hmSetSimulatorSignedDistance(HMSimulator simulator,
                                            HMSignedDistanceFunction function, void* userData);
/* Advances frames frames of 1 / fps s (the scalp target holds for all of them). progress is
 * called after every frame; a cancel stops after the frame in progress (the simulator keeps
 * the frames done) and returns HM_ERROR_CANCELLED. */
HM_API HMError hmStepSimulator(HMSimulator simulator, int frames, double fps,
                               HMProgressFunction progress, void* progressUserData);
HM_API HMError hmResetSimulator(HMSimulator simulator);
/* Every vertex position (3 doubles each), up to capacity points; *count gets the total. */
HM_API HMError hmGetSimulatorPositions(HMSimulator simulator, double* xyz, size_t capacity,
                                       size_t* count);
/* Copies the positions into a mesh of the simulated topology. */
HM_API HMError hmWriteSimulatorPositions(HMSimulator simulator, HMMesh mesh);
HM_API HMError hmGetSimulatorStats(HMSimulator simulator, HMSimStats* stats);

/* Drape: runs the mesh to rest under gravity with the spheres (x, y, z, r each) and makes the
 * result its modeled shape. maxFrames at fps; a cancel leaves the mesh unchanged. */
HM_API HMError hmDrapeMesh(HMMesh mesh, const HMSimArguments* args, const double* spheres,
                           size_t sphereCount, int maxFrames, double fps,
                           HMProgressFunction progress, void* progressUserData);

#ifdef __cplusplus
}
#endif

#endif

/* SPDX-License-Identifier: Apache-2.0 */
/* libhairmesh C API (C99): the internal vertex solve.
 * Included by hairmesh.h, whose opening comment states the conventions; reference:
 * docs/c-api.md. */
#ifndef HAIRMESH_SOLVE_H
#define HAIRMESH_SOLVE_H

#include <hairmesh/hairmesh_core.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Internal vertex solve (paper 3.3; docs/solver.md) ------------------------------------- */

typedef enum HMPreconditioner {
    HM_PRECONDITIONER_NONE = 0,
    HM_PRECONDITIONER_JACOBI = 1,
    HM_PRECONDITIONER_STRAND = 2, /* sweeps along the strands, diagonal layer scaling */
    HM_PRECONDITIONER_LAYERS = 3  /* the same with exact layer Laplacian solves (default) */
} HMPreconditioner;

typedef enum HMUnderConstrainedRule {
    HM_UNDER_CONSTRAINED_FAIL = 0,          /* HM_ERROR_INVALID_OPERATION naming the vertices */
    HM_UNDER_CONSTRAINED_ANCHOR_LOWEST = 1  /* pin the lowest vertex of each such component */
} HMUnderConstrainedRule;

typedef enum HMAxisFlags {
    HM_AXIS_X = 1 << 0,
    HM_AXIS_Y = 1 << 1,
    HM_AXIS_Z = 1 << 2,
    HM_AXIS_ALL = 7
} HMAxisFlags;

typedef struct HMSolveArguments {
    size_t byteSize;
    double tolerance;             /* relative residual, per coordinate */
    int32_t maxIterations;
    const int32_t* pins;          /* extra fixed vertices */
    size_t pinCount;
    int warmStart;                /* start from the current positions (default 1) */
    HMPreconditioner preconditioner;
    HMUnderConstrainedRule underConstrained;
    uint32_t axes;                /* HMAxisFlags */
    HMProgressFunction progress;  /* once per iteration */
    void* progressUserData;
} HMSolveArguments;

HM_INLINE void hmInitSolveArguments(HMSolveArguments* a)
{
    a->byteSize = sizeof(HMSolveArguments);
    a->tolerance = 1e-8;
    a->maxIterations = 5000;
    a->pins = NULL;
    a->pinCount = 0;
    a->warmStart = 1;
    a->preconditioner = HM_PRECONDITIONER_LAYERS;
    a->underConstrained = HM_UNDER_CONSTRAINED_FAIL;
    a->axes = HM_AXIS_ALL;
    a->progress = NULL;
    a->progressUserData = NULL;
}

typedef struct HMSolveResult {
    size_t byteSize;              /* set by the caller: sizeof(HMSolveResult) */
    int success;                  /* every coordinate reached the tolerance */
    int32_t iterations;
    double relativeError;
    double absoluteError;
    size_t freeVertices;
    size_t fixedVertices;
    size_t anchoredCount;         /* vertices pinned by HM_UNDER_CONSTRAINED_ANCHOR_LOWEST */
    int reusedSystem;             /* the assembled system came from the cache */
} HMSolveResult;

HM_INLINE void hmInitSolveResult(HMSolveResult* r)
{
    r->byteSize = sizeof(HMSolveResult);
}

/* Places the internal vertices (args, result may be NULL). Not reaching the tolerance within
 * maxIterations is no error: result->success is 0 and the improved positions are written. */
HM_API HMError hmSolveInternal(HMMesh mesh, const HMSolveArguments* args, HMSolveResult* result);
/* Moves fixed vertices ids[i] to packed xyz, then solves; all or nothing. */
HM_API HMError hmMoveExternalVertices(HMMesh mesh, const int32_t* ids, const double* xyz,
                                      size_t count, const HMSolveArguments* args,
                                      HMSolveResult* result);
/* Drops the process-wide cache of assembled systems. */
HM_API HMError hmReleaseSolverCache(void);

#ifdef __cplusplus
}
#endif

#endif /* HAIRMESH_SOLVE_H */

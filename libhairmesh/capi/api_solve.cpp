// SPDX-License-Identifier: Apache-2.0
// C API: placement of internal vertices (solve.hpp).
#include "capi/handles.hpp"

#include <hairmesh/solve.hpp>

using namespace hairmesh;
using namespace hairmesh::capi;

namespace {

SolveOptions solveOptions(const HMSolveArguments* a, const char* what)
{
    SolveOptions o;
    if (!a) return o;
    needArguments(a, sizeof(HMSolveArguments), what);
    if (!std::isfinite(a->tolerance) || a->tolerance < 0)
        fail(HM_ERROR_INVALID_ARGUMENT, std::string(what) + ": tolerance must be finite and >= 0");
    if (a->maxIterations < 0)
        fail(HM_ERROR_INVALID_ARGUMENT, std::string(what) + ": maxIterations is negative");
    needIds(a->pins, a->pinCount, what);
    const int pre = enumValue(a->preconditioner), under = enumValue(a->underConstrained);
    if (pre < HM_PRECONDITIONER_NONE || pre > HM_PRECONDITIONER_LAYERS)
        fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), ": unknown preconditioner ", pre);
    if (under != HM_UNDER_CONSTRAINED_FAIL && under != HM_UNDER_CONSTRAINED_ANCHOR_LOWEST)
        fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), ": unknown under-constrained rule ",
             under);
    if (a->axes & ~uint32_t(HM_AXIS_ALL))
        fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), ": unknown axis flags ", a->axes);
    o.tolerance = a->tolerance;
    o.maxIterations = a->maxIterations;
    o.pins.assign(a->pins, a->pins + a->pinCount);
    o.warmStart = a->warmStart != 0;
    o.preconditioner = Preconditioner(pre);
    o.underConstrained = UnderConstrainedRule(under);
    o.axes = a->axes;
    o.progress = progressFn(a->progress, a->progressUserData);
    return o;
}

void fillResult(HMSolveResult* out, const SolveResult& r)
{
    if (!out) return;
    out->success = r.state.success ? 1 : 0;
    out->iterations = r.state.iterations;
    out->relativeError = r.state.relativeError;
    out->absoluteError = r.state.absoluteError;
    out->freeVertices = r.freeVertices;
    out->fixedVertices = r.fixedVertices;
    out->anchoredCount = r.anchored.size();
    out->reusedSystem = r.reusedSystem ? 1 : 0;
}

} // namespace

extern "C" {

HM_API HMError hmSolveInternal(HMMesh mesh, const HMSolveArguments* args, HMSolveResult* result)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmSolveInternal: mesh");
    HM_SET_CONTEXT(m->context);
    if (result) needArguments(result, sizeof(HMSolveResult), "hmSolveInternal: result");
    SolveOptions o = solveOptions(args, "hmSolveInternal: args");
    fillResult(result, relaxInternal(m->mesh, o));
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmMoveExternalVertices(HMMesh mesh, const int32_t* ids, const double* xyz,
                                      size_t count, const HMSolveArguments* args,
                                      HMSolveResult* result)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmMoveExternalVertices: mesh");
    HM_SET_CONTEXT(m->context);
    if (result) needArguments(result, sizeof(HMSolveResult), "hmMoveExternalVertices: result");
    needIds(ids, count, "hmMoveExternalVertices: ids");
    needIds(xyz, count, "hmMoveExternalVertices: xyz");
    std::vector<Vec3> p(count);
    for (std::size_t i = 0; i < count; ++i) {
        if (!finite3(xyz + 3 * i))
            fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmMoveExternalVertices: position "), i,
                 " is not finite");
        p[i] = Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    }
    SolveOptions o = solveOptions(args, "hmMoveExternalVertices: args");
    fillResult(result, moveExternalVertices(m->mesh, {ids, count}, {p.data(), p.size()}, o));
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmReleaseSolverCache(void)
{
    HM_CATCH_BEGIN
    releaseSolverCache();
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

} // extern "C"

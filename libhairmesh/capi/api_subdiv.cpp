// SPDX-License-Identifier: Apache-2.0
// C API: subdivision of bundles (subdiv.hpp). The OpenSubdiv dependency stays in subdiv/.
#include "capi/handles.hpp"

#include <hairmesh/subdiv.hpp>

using namespace hairmesh;
using namespace hairmesh::capi;

extern "C" {

HM_API HMError hmSubdivideMesh(HMMesh mesh, HMSubdivScheme scheme, const int32_t* bundles,
                               size_t bundleCount, int32_t levels, HMEditResult* result)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmSubdivideMesh: mesh");
    HM_SET_CONTEXT(m->context);
    if (result) *result = nullptr;
    needIds(bundles, bundleCount, "hmSubdivideMesh: bundles");
    SubdivScheme s;
    switch (enumValue(scheme)) {
    case HM_SUBDIV_SCHEME_CATMULL_CLARK:
        s = SubdivScheme::CatmullClark;
        break;
    case HM_SUBDIV_SCHEME_LOOP:
        s = SubdivScheme::Loop;
        break;
    default:
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmSubdivideMesh: unknown scheme "),
             enumValue(scheme));
    }
    SubdivBundleMap map;
    EditResult r = bundleCount ? subdivide(m->mesh, s, {bundles, bundleCount}, levels, &map)
                               : subdivideAll(m->mesh, s, levels, &map);
    publishEdit(m->context, std::move(r), result, std::move(map.offsets));
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

} // extern "C"

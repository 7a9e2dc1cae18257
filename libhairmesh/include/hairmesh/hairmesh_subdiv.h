/* SPDX-License-Identifier: Apache-2.0 */
/* libhairmesh C API (C99): subdivision.
 * Included by hairmesh.h, whose opening comment states the conventions; reference:
 * docs/c-api.md. */
#ifndef HAIRMESH_SUBDIV_H
#define HAIRMESH_SUBDIV_H

#include <hairmesh/hairmesh_edit.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Subdivision (docs/subdivision.md) ----------------------------------------------------- */

typedef enum HMSubdivScheme {
    HM_SUBDIV_SCHEME_CATMULL_CLARK = 0,
    HM_SUBDIV_SCHEME_LOOP = 1
} HMSubdivScheme;

/* Subdivides the given bundles (NULL / 0: all) levels times (1..6); the result's BUNDLE_OFFSETS
 * say where each old bundle went. */
HM_API HMError hmSubdivideMesh(HMMesh mesh, HMSubdivScheme scheme, const int32_t* bundles,
                               size_t bundleCount, int32_t levels, HMEditResult* result);

#ifdef __cplusplus
}
#endif

#endif /* HAIRMESH_SUBDIV_H */

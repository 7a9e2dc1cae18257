/* SPDX-License-Identifier: Apache-2.0 */
/* The modeler's C API (hairmesh_modeling.h) as a C99 host uses it: selections on a layered grid
 * against their definitions, a mirrored soft move checked for symmetry, keep-out from a sphere
 * callback, a path extrusion, the scalp checks and unit defaults, and refused calls that leave
 * the mesh unchanged. */
#include <hairmesh/hairmesh.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int failures = 0;
#define CHECK(cond)                                                                                \
    do {                                                                                           \
        if (!(cond)) {                                                                             \
            fprintf(stderr, "%s:%d: CHECK(%s) failed: %s\n", __FILE__, __LINE__, #cond,            \
                    hmGetLastErrorMessage());                                                      \
            ++failures;                                                                            \
        }                                                                                          \
    } while (0)

enum { NX = 4, NY = 3, LAYERS = 3, ROW = NX + 1, PLANE = (NX + 1) * (NY + 1) };

/* An NX x NY grid of unit quads on z = 0, extruded LAYERS times by +1 in z; vertices are found
 * by position (vertexAt). */
static HMMesh makeGrid(HMContext c)
{
    double pos[3 * PLANE];
    int32_t sizes[NX * NY], idx[4 * NX * NY];
    int i, j, l;
    HMExtrudeArguments ex;
    HMMesh m;
    for (j = 0; j <= NY; ++j)
        for (i = 0; i <= NX; ++i) {
            pos[3 * (j * ROW + i)] = i;
            pos[3 * (j * ROW + i) + 1] = j;
            pos[3 * (j * ROW + i) + 2] = 0.0;
        }
    for (j = 0; j < NY; ++j)
        for (i = 0; i < NX; ++i) {
            int32_t* f = idx + 4 * (j * NX + i);
            sizes[j * NX + i] = 4;
            f[0] = j * ROW + i;
            f[1] = j * ROW + i + 1;
            f[2] = (j + 1) * ROW + i + 1;
            f[3] = (j + 1) * ROW + i;
        }
    m = hmNewMeshFromPolygons(c, pos, PLANE, sizes, NX * NY, idx, 4 * NX * NY);
    hmInitExtrudeArguments(&ex);
    ex.mode = HM_EXTRUDE_MODE_TRANSLATE;
    ex.translation[2] = 1.0;
    for (l = 0; l < LAYERS; ++l) CHECK(hmExtrudeMeshTips(m, &ex, NULL) == HM_ERROR_NONE);
    return m;
}

static const double* positions(HMMesh m, size_t* count)
{
    const void* data;
    size_t stride;
    hmGetMeshBuffer(m, HM_MESH_BUFFER_POSITIONS, &data, count, &stride);
    return (const double*)data;
}

/* The vertex at (x, y, z) (grid positions are exact small integers), -1 when none. */
static int32_t vertexAt(HMMesh m, double x, double y, double z)
{
    size_t n, v;
    const double* p = positions(m, &n);
    for (v = 0; v < n; ++v)
        if (p[3 * v] == x && p[3 * v + 1] == y && p[3 * v + 2] == z) return (int32_t)v;
    return -1;
}

static double sphereDistance(void* user, const double* p, double* g)
{
    const double* s = (const double*)user;
    const double dx = p[0] - s[0], dy = p[1] - s[1], dz = p[2] - s[2];
    const double r = sqrt(dx * dx + dy * dy + dz * dz);
    g[0] = r > 0.0 ? dx / r : 1.0;
    g[1] = r > 0.0 ? dy / r : 0.0;
    g[2] = r > 0.0 ? dz / r : 0.0;
    return r - s[3];
}

static void testSelections(HMMesh m)
{
    HMSelectArguments a;
    int32_t out[256];
    size_t n = 0, k;
    int32_t one = 0;
    hmInitSelectArguments(&a);
    a.classes = HM_SELECT_INTERNAL;
    CHECK(hmSelectMeshVertices(m, &a, out, 256, &n) == HM_ERROR_NONE);
    /* Layers 1 and 2, the (NX - 1) * (NY - 1) vertices off the border of each. */
    CHECK(n == 2 * (NX - 1) * (NY - 1));
    {
        size_t np;
        const double* p = positions(m, &np);
        for (k = 0; k < n && k < 256; ++k) {
            const double* q = p + 3 * out[k];
            CHECK(q[2] >= 1 && q[2] <= 2 && q[0] > 0 && q[0] < NX && q[1] > 0 && q[1] < NY);
        }
    }
    hmInitSelectArguments(&a);
    a.useSphere = 1;
    a.sphereCentre[0] = 2.0;
    a.sphereCentre[1] = 1.0;
    a.sphereCentre[2] = 3.0;
    a.sphereRadius = 1.0;
    CHECK(hmSelectMeshVertices(m, &a, out, 256, &n) == HM_ERROR_NONE);
    CHECK(n == 6); /* the centre, its four neighbours on the top layer and the one below */
    a.useBox = 1;
    a.boxHi[0] = a.boxHi[1] = a.boxHi[2] = 2.0;
    CHECK(hmSelectMeshVertices(m, &a, out, 256, &n) == HM_ERROR_NONE);
    CHECK(n == 1 && out[0] == vertexAt(m, 2, 1, 2));
    a.boxLo[0] = 3.0; /* inverted */
    CHECK(hmSelectMeshVertices(m, &a, out, 256, &n) == HM_ERROR_INVALID_ARGUMENT);

    hmInitSelectArguments(&a);
    a.classes = HM_SELECT_TIP;
    CHECK(hmSelectMeshFaces(m, &a, out, 256, &n) == HM_ERROR_NONE);
    CHECK(n == NX * NY);
    CHECK(hmGrowMeshVertexSelection(m, &one, 1, 1, out, 256, &n) == HM_ERROR_NONE);
    CHECK(n == 4 && out[0] == 0 && out[1] == vertexAt(m, 1, 0, 0) &&
          out[2] == vertexAt(m, 0, 1, 0) && out[3] == vertexAt(m, 0, 0, 1));
    CHECK(hmGrowMeshFaceSelection(m, &one, 1, 1, out, 256, &n) == HM_ERROR_NONE);
    CHECK(n == 5); /* bundles 1, NX, NX + 1 on the root layer and its own layer-1 face */
}

static void testTransforms(HMContext c)
{
    HMMesh m = makeGrid(c);
    HMTransformArguments t;
    const int32_t sel[1] = {vertexAt(m, 0, 1, LAYERS)};
    size_t moved = 0, pushed = 0, n, v;
    const double* p;
    int32_t image[PLANE * (LAYERS + 1)];
    int internal[PLANE * (LAYERS + 1)];
    double weights[PLANE * (LAYERS + 1)];
    double sphere[4] = {2.0, 1.5, 2.0, 1.2}, g[3];
    HMMeshInfo before, after;

    CHECK(hmGetMeshSoftWeights(m, sel, 1, 1.5, HM_FALLOFF_LINEAR, weights,
                               PLANE * (LAYERS + 1)) == HM_ERROR_NONE);
    CHECK(weights[sel[0]] == 1.0);
    CHECK(fabs(weights[vertexAt(m, 1, 1, LAYERS)] - (1.0 - 1.0 / 1.5)) < 1e-15);
    CHECK(weights[vertexAt(m, 2, 1, LAYERS)] == 0.0);
    p = positions(m, &n);
    CHECK(n == PLANE * (LAYERS + 1));
    for (v = 0; v < n; ++v) {
        const double* q = p + 3 * v;
        image[v] = vertexAt(m, NX - q[0], q[1], q[2]);
        internal[v] = q[2] >= 1 && q[2] < LAYERS && q[0] > 0 && q[0] < NX && q[1] > 0 && q[1] < NY;
        CHECK(image[v] >= 0);
    }

    /* Mirrored across x = NX / 2: pairs end as reflections of each other. */
    hmInitTransformArguments(&t);
    t.translation[0] = -0.3;
    t.translation[2] = 0.4;
    t.softRadius = 1.5;
    t.mirror = 1;
    t.mirrorPoint[0] = 0.5 * NX;
    CHECK(hmTransformMeshVertices(m, sel, 1, &t, &moved, &pushed) == HM_ERROR_NONE);
    CHECK(moved > 4);
    p = positions(m, &n);
    for (v = 0; v < n; ++v) {
        const size_t u = (size_t)image[v];
        const double tol = internal[v] ? 1e-6 : 1e-12;
        CHECK(fabs(p[3 * v] - (NX - p[3 * u])) <= tol);
        CHECK(fabs(p[3 * v + 1] - p[3 * u + 1]) <= tol);
        CHECK(fabs(p[3 * v + 2] - p[3 * u + 2]) <= tol);
    }

    /* A mirror plane the mesh is not symmetric about is refused and changes nothing. */
    hmInitMeshInfo(&before);
    hmInitMeshInfo(&after);
    hmGetMeshInfo(m, &before);
    t.mirrorPoint[0] = 1.3;
    CHECK(hmTransformMeshVertices(m, sel, 1, &t, NULL, NULL) == HM_ERROR_INVALID_OPERATION);
    hmGetMeshInfo(m, &after);
    CHECK(before.hash == after.hash);

    /* Keep-out: no non-root vertex inside the sphere afterwards. */
    CHECK(hmKeepMeshOut(m, sphereDistance, sphere, 0.0, 1e-7, &pushed) == HM_ERROR_NONE);
    CHECK(pushed > 0);
    p = positions(m, &n);
    for (v = PLANE; v < n; ++v) CHECK(sphereDistance(sphere, p + 3 * v, g) >= -1e-7);
    hmReleaseMesh(m);
}

static void testPathAndScalp(HMContext c)
{
    HMMesh m = makeGrid(c);
    HMPathExtrudeArguments a;
    HMEditResult r = NULL;
    HMOrientReport rep;
    HMMeshInfo info;
    const double path[9] = {0, 0, 0, 0, 0, 2, 1, 0, 3};
    int32_t tips[2];
    size_t violations = 1, n;
    double len = 0, size = 0;
    HMSelectArguments s;

    hmInitSelectArguments(&s);
    s.classes = HM_SELECT_TIP;
    CHECK(hmSelectMeshFaces(m, &s, tips, 2, &n) == HM_ERROR_NONE);
    hmInitPathExtrudeArguments(&a);
    a.path = path;
    a.pointCount = 3;
    a.layers = 5;
    a.twist = 1.0;
    a.scaleEnd = 0.5;
    CHECK(hmExtrudeMeshAlongPath(m, tips, 2, &a, &r) == HM_ERROR_NONE);
    CHECK(r != NULL);
    hmReleaseEditResult(r);
    hmInitMeshInfo(&info);
    hmGetMeshInfo(m, &info);
    CHECK(info.layerCount == LAYERS + 1 + 5);
    CHECK(hmValidateMesh(m, &violations) == HM_ERROR_NONE && violations == 0);
    a.pointCount = 1;
    CHECK(hmExtrudeMeshAlongPath(m, tips, 2, &a, NULL) == HM_ERROR_INVALID_ARGUMENT);

    hmInitOrientReport(&rep);
    CHECK(hmOrientMeshScalp(m, HM_ORIENT_OUTWARD, 0, &rep) == HM_ERROR_NONE);
    CHECK(rep.components == 1 && rep.flippedWinding == 0 && rep.flatComponents == 1);
    CHECK(hmOrientMeshScalp(m, (HMOrientMode)7, 0, &rep) == HM_ERROR_INVALID_ARGUMENT);
    CHECK(hmGetDefaultLength(HM_UNITS_METRES, 1.0, &len) == HM_ERROR_NONE && len == 0.01);
    CHECK(hmGetDefaultLength(HM_UNITS_MILLIMETRES, 1.0, &len) == HM_ERROR_NONE && len == 10.0);
    CHECK(hmGetMeshScalpSize(m, &size) == HM_ERROR_NONE && fabs(size - 5.0) < 1e-12);
    hmReleaseMesh(m);
}

int main(void)
{
    HMContext c = hmNewContext(NULL);
    HMMesh m = makeGrid(c);
    testSelections(m);
    hmReleaseMesh(m);
    testTransforms(c);
    testPathAndScalp(c);
    hmReleaseContext(c);
    if (failures) fprintf(stderr, "%d failures\n", failures);
    return failures ? 1 : 0;
}

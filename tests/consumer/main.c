/* SPDX-License-Identifier: Apache-2.0 */
/* The installed C API from C99: grows strands and writes them through a plugin built with the
 * installed plugin SDK (xyz_plugin.cpp); exits 0 only when the file holds every point. */
#include <hairmesh/hairmesh.h>

#include <stdio.h>

int main(int argc, char** argv)
{
    const double xyz[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const int32_t sizes[] = {4}, corners[] = {0, 1, 2, 3};
    HMContextArguments ca;
    HMGrowArguments ga;
    HMStrandsInfo info;
    HMContext c;
    HMMesh m;
    HMStrands s;
    HMPlugin p;
    FILE* f;
    char line[256];
    size_t lines = 0;
    if (argc != 3) return 2;
    hmInitContextArguments(&ca);
    ca.flags = HM_CONTEXT_FLAG_NO_DEFAULT_PLUGINS;
    c = hmNewContext(&ca);
    m = hmNewMeshFromPolygons(c, xyz, 4, sizes, 1, corners, 4);
    if (!m || hmExtrudeMeshTips(m, NULL, NULL) != HM_ERROR_NONE) return 1;
    hmInitGrowArguments(&ga);
    ga.count = 10;
    s = hmGrowStrands(m, &ga);
    hmInitStrandsInfo(&info);
    if (!s || hmGetStrandsInfo(s, &info) != HM_ERROR_NONE) return 1;
    p = hmLoadPlugin(c, argv[1]);
    if (!p || hmExportWithPlugin(p, argv[2], s, m, NULL) != HM_ERROR_NONE) {
        fprintf(stderr, "consumer_c: %s\n", hmGetLastErrorMessage());
        return 1;
    }
    f = fopen(argv[2], "r");
    if (!f) return 1;
    while (fgets(line, sizeof(line), f))
        ++lines;
    fclose(f);
    printf("hairmesh %s (C): plugin '%s' wrote %zu of %zu points\n", HM_VERSION_STRING,
           hmGetPluginId(p), lines, info.pointCount);
    hmReleasePlugin(p);
    hmReleaseStrands(s);
    hmReleaseMesh(m);
    hmReleaseContext(c);
    return lines == info.pointCount && lines == 50 ? 0 : 1;
}

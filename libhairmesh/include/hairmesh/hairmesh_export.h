/* SPDX-License-Identifier: Apache-2.0 */
/* libhairmesh C API (C99): plugins (exporters) and export.
 * Included by hairmesh.h, whose opening comment states the conventions; reference:
 * docs/c-api.md. */
#ifndef HAIRMESH_EXPORT_H
#define HAIRMESH_EXPORT_H

#include <hairmesh/hairmesh_core.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Plugins (exporters) ------------------------------------------------------------------ */

/* Loads one plugin into the context's registry; returns a new reference to it. */
HM_API HMPlugin hmLoadPlugin(HMContext context, const char* path);
/* Loads every *.so of a folder; counts may be NULL. Rejections are kept on the context. */
HM_API HMError hmLoadPluginFolder(HMContext context, const char* folder, size_t* loadedCount,
                                  size_t* rejectedCount);
/* Messages of the plugins the context refused so far (default folders and hmLoadPluginFolder). */
HM_API size_t hmGetPluginRejectionCount(HMContext context);
HM_API const char* hmGetPluginRejection(HMContext context, size_t index);

HM_API size_t hmGetPluginCount(HMContext context);
/* New references (release them): by registration index, by id, or by a path's extension. */
HM_API HMPlugin hmGetPlugin(HMContext context, size_t index);
HM_API HMPlugin hmFindPlugin(HMContext context, const char* id);
HM_API HMPlugin hmFindPluginForPath(HMContext context, const char* path);
/* Removes a plugin from the registry. Its library stays loaded while handles to it exist. */
HM_API HMError hmUnregisterPlugin(HMContext context, const char* id);

HM_API HMError hmRetainPlugin(HMPlugin plugin);
HM_API HMError hmReleasePlugin(HMPlugin plugin);
/* Strings valid while the handle lives. Path is "" for a built-in exporter. */
HM_API const char* hmGetPluginId(HMPlugin plugin);
HM_API const char* hmGetPluginName(HMPlugin plugin);
HM_API const char* hmGetPluginPath(HMPlugin plugin);
HM_API const char* hmGetPluginOptionHelp(HMPlugin plugin);
HM_API size_t hmGetPluginExtensionCount(HMPlugin plugin);
HM_API const char* hmGetPluginExtension(HMPlugin plugin, size_t index);
/* HMPluginFlags of hairmesh_plugin.h; HM_PLUGIN_BUILT_IN (1 << 16) marks a built-in. */
#define HM_PLUGIN_BUILT_IN (1u << 16)
HM_API uint32_t hmGetPluginFlags(HMPlugin plugin);

/* ---- Export ------------------------------------------------------------------------------- */

typedef struct HMExportArguments {
    size_t byteSize;
    const char* pluginId;             /* NULL: choose by the path's extension */
    const char* const* optionKeys;    /* optionCount each; passed to the exporter */
    const char* const* optionValues;
    size_t optionCount;
    HMProgressFunction progress;
    void* progressUserData;
} HMExportArguments;

HM_INLINE void hmInitExportArguments(HMExportArguments* a)
{
    a->byteSize = sizeof(HMExportArguments);
    a->pluginId = NULL;
    a->optionKeys = NULL;
    a->optionValues = NULL;
    a->optionCount = 0;
    a->progress = NULL;
    a->progressUserData = NULL;
}

/* Writes path through an exporter of the context: strands and/or mesh (either may be NULL when
 * the exporter does not need it). args may be NULL. */
HM_API HMError hmExport(HMContext context, const char* path, HMStrands strands, HMMesh mesh,
                        const HMExportArguments* args);
/* The same through one plugin handle (args->pluginId is ignored). Works even after the plugin
 * was unregistered: a handle keeps its library loaded. */
HM_API HMError hmExportWithPlugin(HMPlugin plugin, const char* path, HMStrands strands, HMMesh mesh,
                                  const HMExportArguments* args);

#ifdef __cplusplus
}
#endif

#endif /* HAIRMESH_EXPORT_H */

/* SPDX-License-Identifier: Apache-2.0 */
/* libhairmesh plugin SDK (C99). See docs/plugins.md.
 *
 * A plugin is a shared library that exports one C symbol, HM_PLUGIN_ENTRY_SYMBOL, returning a
 * pointer to a static HMPluginDescriptor. The host checks its byte size and ABI version, calls
 * init once, and from then on hands the exporter plain data views (pointer, count, stride) of
 * the strands and of the hair mesh. A plugin never sees a C++ type and never links libhairmesh:
 * this header is all it needs.
 *
 * Rules for callbacks: they must not throw or longjmp across the boundary, must report errors
 * through their return code and message buffer, and may be called from any thread (one call at a
 * time per request; several requests may run concurrently unless the plugin sets
 * HM_PLUGIN_FLAG_SERIAL).
 */
#ifndef HAIRMESH_PLUGIN_H
#define HAIRMESH_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped only when the descriptor or a view changes incompatibly. Fields are only ever appended
 * (with byteSize telling the host which are present), which does not change the version. The
 * rules for growing this ABI: docs/plugins.md, "Growing the plugin ABI". */
#define HM_PLUGIN_ABI_VERSION 1u
#define HM_PLUGIN_ENTRY_SYMBOL "hmPluginEntry"

/* Whether *ptr, a struct of type Type that starts with byteSize and was filled by the other side
 * of the boundary, holds field. A field appended after a struct's first version is read only when
 * this is true; otherwise the reader takes the field as absent (its zero / NULL meaning). */
#define HM_PLUGIN_HAS_FIELD(ptr, Type, field)                                                      \
    ((ptr)->byteSize >= offsetof(Type, field) + sizeof(((const Type*)0)->field))

#if defined(_WIN32)
#  define HM_PLUGIN_EXPORT __declspec(dllexport)
#else
#  define HM_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

/* What an exporter needs from the host (flags; 0 is never valid for an exporter). */
typedef enum HMPluginFlags {
    HM_PLUGIN_FLAG_NONE = 0,
    HM_PLUGIN_FLAG_NEEDS_STRANDS = 1 << 0, /* the request must carry strands */
    HM_PLUGIN_FLAG_NEEDS_MESH = 1 << 1,    /* the request must carry the hair mesh */
    HM_PLUGIN_FLAG_SERIAL = 1 << 2         /* the host serialises calls to exportFile */
} HMPluginFlags;

/* Status codes a callback returns; the same numbers as the C API's HMError. */
typedef enum HMPluginStatus {
    HM_PLUGIN_OK = 0,
    HM_PLUGIN_ERROR_UNKNOWN = 1,
    HM_PLUGIN_ERROR_INVALID_ARGUMENT = 2,
    HM_PLUGIN_ERROR_INVALID_OPERATION = 3,
    HM_PLUGIN_ERROR_IO = 4,
    HM_PLUGIN_ERROR_OUT_OF_MEMORY = 6,
    HM_PLUGIN_ERROR_CANCELLED = 7
} HMPluginStatus;

/* Strands in CSR form: points of strand i are [offsets[i], offsets[i+1]). Element k of an
 * attribute lives at (const char*)data + k * stride. Widths are diameters in mesh units. */
typedef struct HMStrandsView {
    size_t byteSize;
    size_t strandCount;
    size_t pointCount;
    const int64_t* offsets;      /* strandCount + 1, contiguous */
    const float* points;         /* x, y, z per point */
    size_t pointStride;          /* bytes */
    const float* widths;         /* one per point; NULL when absent */
    size_t widthStride;          /* bytes */
    const int32_t* bundleIds;    /* one per strand; NULL when absent */
    size_t bundleIdStride;       /* bytes */
} HMStrandsView;

/* A whole hair mesh (paper 3.1), the same arrays as the C API's HMMeshDescriptor, plus the root
 * layer (scalp) already triangulated for renderers. */
typedef struct HMMeshView {
    size_t byteSize;
    size_t vertexCount;
    const double* positions;     /* x, y, z per vertex */
    size_t positionStride;       /* bytes */
    const int32_t* parents;      /* one per vertex, -1 on the root layer; contiguous */
    size_t bundleCount;
    const int32_t* bundleArity;  /* corners per face of each bundle; contiguous */
    const int32_t* bundleTip;    /* tip layer of each bundle; contiguous */
    size_t cornerCount;
    const int32_t* corners;      /* bundle by bundle, layer by layer; contiguous */
    size_t scalpTriangleCount;
    const int32_t* scalpTriangles; /* 3 vertex ids per triangle of the root layer */
    /* Appended in 0.1 after scalpTriangles (read them through HM_PLUGIN_HAS_FIELD; an older
     * host's view has none): the mesh's metadata. */
    uint32_t units;                /* HMUnits: 0 none, 1 mm, 2 cm, 3 m, 4 inches */
    double metersPerUnit;          /* 0.001, 0.01, 1, 0.0254; 0 when the units are none */
    size_t groupCount;
    const char* const* groupNames; /* groupCount UTF-8 names, unique and non-empty */
    const int32_t* bundleGroups;   /* one per bundle: index into groupNames or -1; NULL: none */
} HMMeshView;

/* One key=value option of an export (both NUL-terminated). */
typedef struct HMPluginOption {
    const char* key;
    const char* value;
} HMPluginOption;

typedef struct HMExportRequest {
    size_t byteSize;
    const char* path;              /* the file to write (UTF-8) */
    const HMStrandsView* strands;  /* NULL when the caller exports a mesh only */
    const HMMeshView* mesh;        /* NULL when the caller exports strands only */
    const HMPluginOption* options;
    size_t optionCount;
    /* Long exports may report a fraction in [0, 1]; a 0 return means the user cancelled, and the
     * exporter should then remove its partial output and return HM_PLUGIN_ERROR_CANCELLED.
     * May be NULL. */
    int (*progress)(void* progressData, double fraction);
    void* progressData;
} HMExportRequest;

/* Facts about the host, passed to init. */
typedef struct HMPluginHost {
    size_t byteSize;
    uint32_t abiVersion;          /* HM_PLUGIN_ABI_VERSION of the host */
    uint32_t versionNumber;       /* HM_VERSION_NUMBER of the host library */
} HMPluginHost;

typedef struct HMPluginDescriptor {
    size_t byteSize;              /* sizeof(HMPluginDescriptor) the plugin was built with */
    uint32_t abiVersion;          /* HM_PLUGIN_ABI_VERSION the plugin was built with */
    uint32_t flags;               /* HMPluginFlags */
    const char* id;               /* unique, [a-z0-9._-]+, e.g. "povray" */
    const char* name;             /* one line for humans */
    const char* const* extensions; /* NULL-terminated, lower case with the dot: ".pov" */
    const char* optionHelp;       /* one "key=value: meaning" a line; may be NULL */
    /* Called once after loading; nonzero refuses the plugin (write why into message). NULL: no
     * initialisation needed. */
    int (*init)(const HMPluginHost* host, char* message, size_t messageSize);
    /* Called once before the library is unloaded (never while an export runs). May be NULL. */
    void (*shutdown)(void);
    /* Writes request->path. Returns HM_PLUGIN_OK or an error code with a message (NUL-terminated,
     * at most messageSize bytes including the NUL) saying what went wrong. */
    int (*exportFile)(const HMExportRequest* request, char* message, size_t messageSize);
} HMPluginDescriptor;

typedef const HMPluginDescriptor* (*HMPluginEntryFunction)(void);

#ifdef __cplusplus
}
#endif

#endif /* HAIRMESH_PLUGIN_H */

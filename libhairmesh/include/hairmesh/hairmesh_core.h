/* SPDX-License-Identifier: Apache-2.0 */
/* libhairmesh C API (C99): handles, errors, version, threads and the context.
 * Included by hairmesh.h, whose opening comment states the conventions; reference:
 * docs/c-api.md. */
#ifndef HAIRMESH_CORE_H
#define HAIRMESH_CORE_H

#include <stddef.h>
#include <stdint.h>

#include <hairmesh/version.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32) && defined(HAIRMESH_BUILDING)
#  define HM_API __declspec(dllexport)
#elif defined(_WIN32)
#  define HM_API __declspec(dllimport)
#else
#  define HM_API __attribute__((visibility("default")))
#endif

#if defined(__cplusplus)
#  define HM_INLINE inline
#else
#  define HM_INLINE static inline
#endif

typedef struct HMContextTy* HMContext;
typedef struct HMMeshTy* HMMesh;
typedef struct HMStrandsTy* HMStrands;
typedef struct HMEditResultTy* HMEditResult;
typedef struct HMPluginTy* HMPlugin;
typedef struct HMStyleTy* HMStyle;

/* ---- Errors ------------------------------------------------------------------------------- */

typedef enum HMError {
    HM_ERROR_NONE = 0,
    HM_ERROR_UNKNOWN = 1,
    HM_ERROR_INVALID_ARGUMENT = 2,  /* NULL pointer, NaN, out-of-range index or size */
    HM_ERROR_INVALID_OPERATION = 3, /* preconditions of the operation do not hold; plugin refused */
    HM_ERROR_IO = 4,                /* the file system refused */
    HM_ERROR_PARSE = 5,             /* a file is malformed or truncated */
    HM_ERROR_OUT_OF_MEMORY = 6,
    HM_ERROR_CANCELLED = 7,         /* a progress function returned 0 */
    HM_ERROR_INVALID_MESH = 8,      /* the mesh violates the hair-mesh constraints */
    HM_ERROR_INVALID_HANDLE = 64    /* NULL, released, stale, garbage or wrong-type handle */
} HMError;

/* Called with every error raised on a context's objects, on the thread that raised it, before
 * the entry point returns. message is valid during the call only. */
typedef void (*HMErrorFunction)(void* userData, HMError code, const char* message);

/* Long operations report a fraction in [0, 1]; returning 0 cancels (HM_ERROR_CANCELLED) and
 * leaves every input as it was. */
typedef int (*HMProgressFunction)(void* userData, double fraction);

/* The error code of this thread's last call (HM_ERROR_NONE after a successful one). */
HM_API HMError hmGetLastError(void);
/* Its message: never NULL, "" after success, valid until this thread's next call. */
HM_API const char* hmGetLastErrorMessage(void);
/* A constant name for a code, e.g. "HM_ERROR_IO"; "HM_ERROR_?" for an unknown value. */
HM_API const char* hmGetErrorString(HMError code);

/* ---- Version ------------------------------------------------------------------------------ */

/* The library's version (may differ from the HM_VERSION_* macros a host was built with). Any
 * pointer may be NULL. Returns HM_VERSION_NUMBER of the library. */
HM_API int hmGetVersion(int* major, int* minor, int* patch);
HM_API const char* hmGetVersionString(void);

/* ---- Threads ------------------------------------------------------------------------------ */

/* Worker threads of later calls (0: all cores). Results never depend on it. */
HM_API HMError hmSetMaxThreads(int count);
HM_API int hmGetMaxThreads(void);

/* ---- Context ------------------------------------------------------------------------------ */

typedef enum HMContextFlags {
    HM_CONTEXT_FLAG_NONE = 0,
    /* Do not load plugins from HAIRMESH_PLUGIN_PATH and the install's plugin folder. */
    HM_CONTEXT_FLAG_NO_DEFAULT_PLUGINS = 1 << 0
} HMContextFlags;

typedef struct HMContextArguments {
    size_t byteSize;
    uint32_t flags;                  /* HMContextFlags */
    HMErrorFunction errorFunction;   /* may be NULL */
    void* errorUserData;
} HMContextArguments;

HM_INLINE void hmInitContextArguments(HMContextArguments* a)
{
    a->byteSize = sizeof(HMContextArguments);
    a->flags = HM_CONTEXT_FLAG_NONE;
    a->errorFunction = NULL;
    a->errorUserData = NULL;
}

/* A new context (args may be NULL for the defaults). Loads the built-in exporters and, unless
 * told not to, the plugins of the default folders (rejections: hmGetPluginRejection). */
HM_API HMContext hmNewContext(const HMContextArguments* args);
HM_API HMError hmRetainContext(HMContext context);
HM_API HMError hmReleaseContext(HMContext context);
HM_API HMError hmSetContextErrorFunction(HMContext context, HMErrorFunction function,
                                         void* userData);

/* The bounds every reader of a context checks before it allocates: hmReadMeshObj, hmLoadMesh,
 * hmReadHair, hmReadStyle and hmNewStyleFromJson (docs/reliability.md). A count over its bound
 * is HM_ERROR_PARSE, a file over its byte bound HM_ERROR_IO, each naming the bound. The
 * defaults (hmInitReadLimits) are those of the C++ hairmesh::ReadLimits. */
typedef struct HMReadLimits {
    size_t byteSize;
    uint64_t maxFileBytes; /* a .hmesh, .hair or OBJ file (default 2^40) */
    uint64_t maxTextBytes; /* a style's JSON (default 16 MiB) */
    uint64_t maxVertices;  /* vertices of a mesh (default 2^31 - 1) */
    uint64_t maxFaces;     /* bundles of a .hmesh, faces of an OBJ (default 2^31 - 1) */
    uint64_t maxCorners;   /* corner references of a mesh (default 2^31 - 1) */
    uint64_t maxStrands;   /* strands of a .hair file (default 2^32 - 1) */
    uint64_t maxPoints;    /* points of a .hair file (default 2^32 - 1) */
    uint64_t maxValues;    /* JSON values of a style (default 2^20) */
    uint32_t maxDepth;     /* nesting of a style's JSON (default 64) */
} HMReadLimits;

HM_INLINE void hmInitReadLimits(HMReadLimits* l)
{
    l->byteSize = sizeof(HMReadLimits);
    l->maxFileBytes = (uint64_t)1 << 40;
    l->maxTextBytes = (uint64_t)16 << 20;
    l->maxVertices = 2147483647u;
    l->maxFaces = 2147483647u;
    l->maxCorners = 2147483647u;
    l->maxStrands = 4294967295u;
    l->maxPoints = 4294967295u;
    l->maxValues = (uint64_t)1 << 20;
    l->maxDepth = 64;
}

/* Sets the read limits of the context (NULL: the defaults again). */
HM_API HMError hmSetContextReadLimits(HMContext context, const HMReadLimits* limits);

#ifdef __cplusplus
}
#endif

#endif /* HAIRMESH_CORE_H */

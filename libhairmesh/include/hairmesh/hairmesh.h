/* libhairmesh C API (C99). The stable contract for hosts in C and other languages; the
 * reference for every function is docs/c-api.md.
 *
 * Conventions
 * - Objects are opaque, reference-counted handles created from a context; each holds a reference
 *   to its context. New handles start with a count of 1; hmRetainX adds one, hmReleaseX drops
 *   one and destroys the object at zero.
 * - Every entry point returns an HMError, or NULL / 0 on failure. The last call's error code and
 *   message are kept per thread (hmGetLastError, hmGetLastErrorMessage); a successful call
 *   resets them to HM_ERROR_NONE and "". A context may also have an error function called with
 *   every error raised on its objects.
 * - NULL, released, stale, garbage and wrong-type handles are detected (HM_ERROR_INVALID_HANDLE)
 *   and never dereferenced. No C++ exception ever leaves the library.
 * - Pointers returned by getters (buffers, strings) stay valid until the object is changed or
 *   released, as each function says.
 * - Enum values are numbered explicitly and never renumbered. Argument structs start with
 *   size_t byteSize; fill them with their hmInitX function so later versions can grow them.
 * - Objects are not internally synchronised: concurrent reads of one object are fine, a write
 *   needs exclusive access. Different objects may be used from different threads.
 */
#ifndef HAIRMESH_H
#define HAIRMESH_H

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

/* ---- Geometry (pure functions on caller buffers; geometry.hpp) ---------------------------- */

/* Area of a 3D polygon of n packed xyz corners (half the length of Newell's vector). */
HM_API HMError hmGetPolygonArea(const double* xyz, size_t n, double* area);
/* Mean value coordinates of point x (xyz) in a 3D polygon (n >= 3 packed xyz corners, projected
 * on its best-fit plane): n weights summing to 1 into weights. */
HM_API HMError hmGetMeanValueCoordinates(double* weights, const double* xyz, size_t n,
                                         const double* x);
/* Ear-clipping triangulation of a simple 2D polygon (n >= 3 packed xy corners, either
 * orientation): 3 * (n - 2) corner indices into triangles. */
HM_API HMError hmTriangulatePolygon(int32_t* triangles, const double* xy, size_t n);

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

/* ---- Meshes ------------------------------------------------------------------------------- */

/* A whole hair mesh as arrays (see mesh.hpp): vertex positions and parents (-1 on the root
 * layer), per bundle the face arity and tip layer, and corners bundle by bundle, layer by
 * layer. Positions are read at (const char*)positions + i * positionStride (0: packed). */
typedef struct HMMeshDescriptor {
    size_t byteSize;
    size_t vertexCount;
    const double* positions;
    size_t positionStride;
    const int32_t* parents;
    size_t bundleCount;
    const int32_t* bundleArity;
    const int32_t* bundleTip;
    size_t cornerCount;
    const int32_t* corners;
} HMMeshDescriptor;

HM_INLINE void hmInitMeshDescriptor(HMMeshDescriptor* d)
{
    d->byteSize = sizeof(HMMeshDescriptor);
    d->vertexCount = 0;
    d->positions = NULL;
    d->positionStride = 0;
    d->parents = NULL;
    d->bundleCount = 0;
    d->bundleArity = NULL;
    d->bundleTip = NULL;
    d->cornerCount = 0;
    d->corners = NULL;
}

/* A mesh from a descriptor (NULL: an empty mesh). HM_ERROR_INVALID_MESH lists violations. */
HM_API HMMesh hmNewMesh(HMContext context, const HMMeshDescriptor* descriptor);
/* A root-layer mesh from polygons: faceSizes[i] corners each, faceIndices concatenated,
 * positions packed xyz. Unused vertices are dropped. */
HM_API HMMesh hmNewMeshFromPolygons(HMContext context, const double* positions, size_t vertexCount,
                                    const int32_t* faceSizes, size_t faceCount,
                                    const int32_t* faceIndices, size_t indexCount);

typedef struct HMObjArguments {
    size_t byteSize;
    const char* const* groups; /* faces of these 'g'/'o' groups only; NULL or 0: all */
    size_t groupCount;
} HMObjArguments;

HM_INLINE void hmInitObjArguments(HMObjArguments* a)
{
    a->byteSize = sizeof(HMObjArguments);
    a->groups = NULL;
    a->groupCount = 0;
}

/* A root-layer mesh from a polygon OBJ file (args may be NULL). */
HM_API HMMesh hmReadMeshObj(HMContext context, const char* path, const HMObjArguments* args);
/* Native .hmesh in and out (exact round trip). Saving is atomic. */
HM_API HMMesh hmLoadMesh(HMContext context, const char* path);
HM_API HMError hmSaveMesh(HMMesh mesh, const char* path);
/* A deep copy (a snapshot for undo), in the same context. */
HM_API HMMesh hmCopyMesh(HMMesh mesh);

HM_API HMError hmRetainMesh(HMMesh mesh);
HM_API HMError hmReleaseMesh(HMMesh mesh);

typedef struct HMMeshInfo {
    size_t byteSize;            /* set by the caller: sizeof(HMMeshInfo) */
    size_t vertexCount;
    size_t bundleCount;
    size_t faceCount;
    size_t cornerCount;
    int32_t layerCount;         /* 1 + the highest tip layer; 0 for an empty mesh */
    uint64_t topologyRevision;  /* changes whenever topology changes */
    uint64_t topologyHash;      /* of topology only */
    uint64_t hash;              /* of topology and exact positions */
} HMMeshInfo;

HM_INLINE void hmInitMeshInfo(HMMeshInfo* i)
{
    i->byteSize = sizeof(HMMeshInfo);
}

HM_API HMError hmGetMeshInfo(HMMesh mesh, HMMeshInfo* info);

typedef enum HMMeshBuffer {
    HM_MESH_BUFFER_POSITIONS = 0,      /* double x, y, z per vertex */
    HM_MESH_BUFFER_PARENTS = 1,        /* int32 per vertex */
    HM_MESH_BUFFER_LAYERS = 2,         /* int32 per vertex */
    HM_MESH_BUFFER_BUNDLE_ARITY = 3,   /* int32 per bundle */
    HM_MESH_BUFFER_BUNDLE_TIP = 4,     /* int32 per bundle */
    HM_MESH_BUFFER_CORNERS = 5,        /* int32, bundle by bundle, layer by layer */
    HM_MESH_BUFFER_FACE_OFFSETS = 6,   /* int32 per bundle + 1: face id = offset[b] + layer */
    HM_MESH_BUFFER_CORNER_OFFSETS = 7  /* int64 per bundle + 1 */
} HMMeshBuffer;

/* A read-only view without copy: element i is at (const char*)*data + i * *stride; count is the
 * number of elements (vertices, bundles, ...). Valid until the mesh's topology or positions are
 * changed through the API, or it is released. *data may be NULL when *count is 0. */
HM_API HMError hmGetMeshBuffer(HMMesh mesh, HMMeshBuffer buffer, const void** data, size_t* count,
                               size_t* stride);
/* Moves vertices first .. first + count - 1 to packed xyz values read at stride bytes (0:
 * packed). All or nothing: a NaN or infinity refuses the whole call. */
HM_API HMError hmSetMeshPositions(HMMesh mesh, size_t first, size_t count, const double* xyz,
                                  size_t stride);

HM_API HMError hmGetMeshFace(HMMesh mesh, int32_t faceId, int32_t* bundle, int32_t* layer);
HM_API HMError hmGetMeshFaceId(HMMesh mesh, int32_t bundle, int32_t layer, int32_t* faceId);
/* The corners of a face (pointer into the mesh, valid as for hmGetMeshBuffer). */
HM_API HMError hmGetMeshFaceCorners(HMMesh mesh, int32_t faceId, const int32_t** corners,
                                    size_t* count);
HM_API HMError hmIsMeshTipFace(HMMesh mesh, int32_t faceId, int* isTip);
HM_API HMError hmGetMeshRootVertex(HMMesh mesh, int32_t vertex, int32_t* root);
/* Writes up to capacity tip face ids; *count receives how many there are in all (faces may be
 * NULL with capacity 0 to ask for the count). */
HM_API HMError hmGetMeshTipFaces(HMMesh mesh, int32_t* faces, size_t capacity, size_t* count);

/* Checks the paper's constraints; *violationCount receives how many (0: valid). The messages are
 * then read with hmGetMeshViolation until the next hmValidateMesh or release. */
HM_API HMError hmValidateMesh(HMMesh mesh, size_t* violationCount);
HM_API const char* hmGetMeshViolation(HMMesh mesh, size_t index);

typedef enum HMVertexClass {
    HM_VERTEX_CLASS_ROOT = 0,
    HM_VERTEX_CLASS_EXTERNAL = 1,  /* on the outer surface of the hair volume (paper 3.3) */
    HM_VERTEX_CLASS_INTERNAL = 2
} HMVertexClass;

/* One HMVertexClass value per vertex into classes (capacity >= the vertex count). */
HM_API HMError hmClassifyMeshVertices(HMMesh mesh, uint8_t* classes, size_t capacity);

/* ---- Edits -------------------------------------------------------------------------------- */

/* What an edit did: index maps and new elements, read with hmGetEditResultBuffer. */
typedef enum HMEditBuffer {
    HM_EDIT_BUFFER_VERTEX_MAP = 0,    /* old vertex id -> new id, -1 when removed (may be empty) */
    HM_EDIT_BUFFER_FACE_MAP = 1,      /* old face id -> new id, -1 when removed (may be empty) */
    HM_EDIT_BUFFER_NEW_VERTICES = 2,
    HM_EDIT_BUFFER_NEW_FACES = 3,
    HM_EDIT_BUFFER_VERTEX_ORIGIN = 4, /* new vertex id -> old id it came from, -1 if from several */
    HM_EDIT_BUFFER_FACE_ORIGIN = 5,   /* new face id -> old id it came from, -1 if from several */
    HM_EDIT_BUFFER_BUNDLE_OFFSETS = 6 /* subdivision: old bundle b -> new [off[b], off[b+1]) */
} HMEditBuffer;

HM_API HMError hmRetainEditResult(HMEditResult result);
HM_API HMError hmReleaseEditResult(HMEditResult result);
HM_API HMError hmGetEditResultBuffer(HMEditResult result, HMEditBuffer buffer, const int32_t** data,
                                     size_t* count);
HM_API HMError hmGetEditResultRevision(HMEditResult result, uint64_t* topologyRevision);

typedef enum HMExtrudeMode {
    HM_EXTRUDE_MODE_NORMAL = 0,     /* along the area-weighted vertex normal by distance */
    HM_EXTRUDE_MODE_TRANSLATE = 1,  /* every new vertex offset by translation */
    HM_EXTRUDE_MODE_EXPLICIT = 2    /* positions given, one per new vertex */
} HMExtrudeMode;

typedef struct HMExtrudeArguments {
    size_t byteSize;
    HMExtrudeMode mode;
    double distance;
    double translation[3];
    const double* positions;  /* EXPLICIT: packed xyz, positionCount of them */
    size_t positionCount;
    int connectToExisting;    /* reuse a tip vertex's single child (default 1) */
} HMExtrudeArguments;

HM_INLINE void hmInitExtrudeArguments(HMExtrudeArguments* a)
{
    a->byteSize = sizeof(HMExtrudeArguments);
    a->mode = HM_EXTRUDE_MODE_NORMAL;
    a->distance = 1.0;
    a->translation[0] = a->translation[1] = a->translation[2] = 0.0;
    a->positions = NULL;
    a->positionCount = 0;
    a->connectToExisting = 1;
}

/* Face Extrude (paper 3.2) of tip faces; transactional. args may be NULL (defaults); result may
 * be NULL, else it receives a new edit result (maps, new elements, origins). */
HM_API HMError hmExtrudeMeshFaces(HMMesh mesh, const int32_t* faces, size_t faceCount,
                                  const HMExtrudeArguments* args, HMEditResult* result);
/* The same for every tip face. */
HM_API HMError hmExtrudeMeshTips(HMMesh mesh, const HMExtrudeArguments* args, HMEditResult* result);

/* Composes two edits (first, then second) into a new result, as one edit. */
HM_API HMEditResult hmComposeEditResults(HMEditResult first, HMEditResult second);
/* ids mapped through an edit's VERTEX_MAP or FACE_MAP: removed ids dropped, merged ids kept once,
 * first-seen order. Writes up to capacity; *count receives how many there are. */
HM_API HMError hmRemapIds(HMEditResult result, HMEditBuffer map, const int32_t* ids, size_t idCount,
                          int32_t* out, size_t capacity, size_t* count);

/* ---- Topology operations (paper 3.2; docs/topology.md) ------------------------------------- */
/* All transactional: on error the mesh is unchanged. result may be NULL, else it receives a new
 * edit result. Edges are pairs of vertex ids (a0, b0, a1, b1, ...), edgeCount pairs. */

HM_API HMError hmDeleteMeshFaces(HMMesh mesh, const int32_t* tipFaces, size_t faceCount,
                                 HMEditResult* result);
/* Faces of the selection's layer connected to it (what layer insert/remove act on). */
HM_API HMError hmGetMeshConnectedLayerFaces(HMMesh mesh, const int32_t* faces, size_t faceCount,
                                            int32_t* out, size_t capacity, size_t* count);
/* A new layer below the selected layer k >= 1, at lerp(layer k - 1, layer k, t), 0 < t < 1. */
HM_API HMError hmInsertMeshLayer(HMMesh mesh, const int32_t* faces, size_t faceCount, double t,
                                 HMEditResult* result);
HM_API HMError hmRemoveMeshLayer(HMMesh mesh, const int32_t* faces, size_t faceCount,
                                 HMEditResult* result);
/* faces NULL / 0: every face using the vertex gets its own copy. */
HM_API HMError hmSeparateMeshVertex(HMMesh mesh, int32_t vertex, const int32_t* faces,
                                    size_t faceCount, HMEditResult* result);
HM_API HMError hmSeparateMeshEdges(HMMesh mesh, const int32_t* edges, size_t edgeCount,
                                   HMEditResult* result);

typedef enum HMWeldPosition {
    HM_WELD_POSITION_MEAN = 0,  /* the mean of the merged vertices */
    HM_WELD_POSITION_FIRST = 1  /* the first listed vertex's position */
} HMWeldPosition;

HM_API HMError hmWeldMeshVertices(HMMesh mesh, const int32_t* vertices, size_t vertexCount,
                                  HMWeldPosition position, HMEditResult* result);
/* Several vertex welds in one edit: set i is vertices[setOffsets[i] .. setOffsets[i+1])
 * (setCount + 1 offsets, the first 0); sets may lie on different layers. */
HM_API HMError hmWeldMeshVertexSets(HMMesh mesh, const int32_t* vertices, const size_t* setOffsets,
                                    size_t setCount, HMWeldPosition position,
                                    HMEditResult* result);
HM_API HMError hmWeldMeshEdges(HMMesh mesh, const int32_t* edges, size_t edgeCount,
                               HMWeldPosition position, HMEditResult* result);
/* A chord between two non-neighbouring corners of a face splits its bundle in two. */
HM_API HMError hmDivideMeshFace(HMMesh mesh, int32_t face, int32_t cornerA, int32_t cornerB,
                                HMEditResult* result);
/* A new vertex at lerp(a, b, t), 0 < t < 1, on the edge (a, b), propagated through bundles. */
HM_API HMError hmDivideMeshEdge(HMMesh mesh, int32_t a, int32_t b, double t, HMEditResult* result);

/* ---- Subdivision (docs/subdivision.md) ----------------------------------------------------- */

typedef enum HMSubdivScheme {
    HM_SUBDIV_SCHEME_CATMULL_CLARK = 0,
    HM_SUBDIV_SCHEME_LOOP = 1
} HMSubdivScheme;

/* Subdivides the given bundles (NULL / 0: all) levels times (1..6); the result's BUNDLE_OFFSETS
 * say where each old bundle went. */
HM_API HMError hmSubdivideMesh(HMMesh mesh, HMSubdivScheme scheme, const int32_t* bundles,
                               size_t bundleCount, int32_t levels, HMEditResult* result);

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

/* ---- Strands ------------------------------------------------------------------------------ */

typedef enum HMSplineType {
    HM_SPLINE_CENTRIPETAL = 0,
    HM_SPLINE_UNIFORM = 1,
    HM_SPLINE_CHORDAL = 2
} HMSplineType;

typedef struct HMGrowArguments {
    size_t byteSize;
    int64_t count;            /* strands in all; wins over density when > 0 */
    double density;           /* strands per unit of root area */
    uint64_t seed;
    int poisson;              /* Poisson-disk root spacing */
    double poissonRadius;     /* 0: from count and area */
    HMSplineType spline;
    int32_t samplesPerSegment;
    int32_t pointsPerStrand;  /* > 0: exactly that many points a strand */
    float rootWidth;          /* diameters, mesh units */
    float tipWidth;
    HMProgressFunction progress;
    void* progressUserData;
} HMGrowArguments;

HM_INLINE void hmInitGrowArguments(HMGrowArguments* a)
{
    a->byteSize = sizeof(HMGrowArguments);
    a->count = 0;
    a->density = 0.0;
    a->seed = 0;
    a->poisson = 0;
    a->poissonRadius = 0.0;
    a->spline = HM_SPLINE_CENTRIPETAL;
    a->samplesPerSegment = 4;
    a->pointsPerStrand = 0;
    a->rootWidth = 0.008f;
    a->tipWidth = 0.002f;
    a->progress = NULL;
    a->progressUserData = NULL;
}

/* Samples roots and traces strands (deterministic for a seed, any thread count). */
HM_API HMStrands hmGrowStrands(HMMesh mesh, const HMGrowArguments* args);
/* Re-traces strands from their embedding after positions changed (same topology). */
HM_API HMError hmResynthesizeStrands(HMStrands strands, HMMesh mesh, HMProgressFunction progress,
                                     void* progressUserData);
/* Reads a .hair file (strands without an embedding). */
HM_API HMStrands hmReadHair(HMContext context, const char* path);
HM_API HMStrands hmCopyStrands(HMStrands strands);
HM_API HMError hmRetainStrands(HMStrands strands);
HM_API HMError hmReleaseStrands(HMStrands strands);

typedef struct HMStrandsInfo {
    size_t byteSize;          /* set by the caller: sizeof(HMStrandsInfo) */
    size_t strandCount;
    size_t pointCount;
    int hasEmbedding;         /* can be re-synthesised / styled */
    uint64_t topologyHash;    /* of the mesh the embedding belongs to */
} HMStrandsInfo;

HM_INLINE void hmInitStrandsInfo(HMStrandsInfo* i)
{
    i->byteSize = sizeof(HMStrandsInfo);
}

HM_API HMError hmGetStrandsInfo(HMStrands strands, HMStrandsInfo* info);

typedef enum HMStrandsBuffer {
    HM_STRANDS_BUFFER_OFFSETS = 0,         /* int64 per strand + 1 (CSR) */
    HM_STRANDS_BUFFER_POINTS = 1,          /* float x, y, z per point */
    HM_STRANDS_BUFFER_WIDTHS = 2,          /* float diameter per point */
    HM_STRANDS_BUFFER_BUNDLE_IDS = 3,      /* int32 per strand */
    HM_STRANDS_BUFFER_GROUP_IDS = 4,       /* int32 per strand */
    HM_STRANDS_BUFFER_ROOT_POINTS = 5,     /* double x, y, z per strand */
    HM_STRANDS_BUFFER_WEIGHT_OFFSETS = 6,  /* int64 per strand + 1 */
    HM_STRANDS_BUFFER_WEIGHTS = 7          /* double */
} HMStrandsBuffer;

/* A read-only view without copy (as hmGetMeshBuffer), valid until the strands are changed through
 * the API (resynthesis, styling) or released. */
HM_API HMError hmGetStrandsBuffer(HMStrands strands, HMStrandsBuffer buffer, const void** data,
                                  size_t* count, size_t* stride);
/* The points of one strand on the layers of its bundle, packed xyz into xyz (capacity in points);
 * *count receives how many there are (xyz may be NULL with capacity 0 to ask). */
HM_API HMError hmGetStrandsLayerPoints(HMStrands strands, size_t strand, HMMesh mesh, double* xyz,
                                       size_t capacity, size_t* count);

/* ---- Styles (docs/styling.md) -------------------------------------------------------------- */

typedef enum HMStyleKind {
    HM_STYLE_KIND_STYLE = 0,      /* a stack of operations */
    HM_STYLE_KIND_GROUPS = 1,     /* hair groups, each with its own growth and style */
    HM_STYLE_KIND_WISPS = 2,
    HM_STYLE_KIND_CYLINDERS = 3
} HMStyleKind;

/* A style document from JSON text (length bytes; name is used in messages, may be NULL) or a
 * file. HM_ERROR_PARSE messages read "name:line:column: ...". */
HM_API HMStyle hmNewStyleFromJson(HMContext context, const char* text, size_t length,
                                  const char* name);
HM_API HMStyle hmReadStyle(HMContext context, const char* path);
HM_API HMError hmRetainStyle(HMStyle style);
HM_API HMError hmReleaseStyle(HMStyle style);
HM_API HMError hmGetStyleKind(HMStyle style, HMStyleKind* kind);
/* Styles strands in place (STYLE: its operations; GROUPS: each group's style on its strands).
 * The strands need an embedding of this mesh; on error they are left as they were. */
HM_API HMError hmApplyStyle(HMStrands strands, HMMesh mesh, HMStyle style,
                            HMProgressFunction progress, void* progressUserData);
/* Strands for any style document: a style applied to grown strands, hair groups, wisps or
 * cylinders; defaults (may be NULL) give the growth and synthesis options the document omits. */
HM_API HMStrands hmGrowStyledStrands(HMMesh mesh, HMStyle style, const HMGrowArguments* defaults);

/* The styling operations this library knows, from the one table the JSON reader and the
 * validator read (docs/styling.md): a host can list them and their fields without its own copy.
 * Operation i is the one whose C++ StyleOpType is i; its fields are amount first, then those of
 * its type, each with this type's default and the range a style file may give. Names stay
 * valid for the library's lifetime. */
typedef struct HMStyleOperationInfo {
    size_t byteSize;    /* set by the caller: sizeof(HMStyleOperationInfo) */
    const char* name;   /* the JSON "type" */
    size_t fieldCount;  /* for hmGetStyleOperationField */
    int needsFrame;     /* reads the strand's mesh frame */
    int cuts;           /* may shorten strands */
} HMStyleOperationInfo;

typedef struct HMStyleFieldInfo {
    size_t byteSize;    /* set by the caller: sizeof(HMStyleFieldInfo) */
    const char* name;   /* the JSON key */
    double defaultValue;
    double minimum;
    double maximum;
    int isInteger;
} HMStyleFieldInfo;

HM_INLINE void hmInitStyleOperationInfo(HMStyleOperationInfo* i)
{
    i->byteSize = sizeof(HMStyleOperationInfo);
}
HM_INLINE void hmInitStyleFieldInfo(HMStyleFieldInfo* i)
{
    i->byteSize = sizeof(HMStyleFieldInfo);
}

HM_API size_t hmGetStyleOperationCount(void);
HM_API HMError hmGetStyleOperationInfo(size_t operation, HMStyleOperationInfo* info);
HM_API HMError hmGetStyleOperationField(size_t operation, size_t field, HMStyleFieldInfo* info);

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

#endif /* HAIRMESH_H */

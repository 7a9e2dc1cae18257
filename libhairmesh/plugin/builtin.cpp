// The built-in exporters, registered through the same descriptors as loaded plugins: they
// rebuild the library's own types from the plain views and call the regular writers.
#include "plugin/plugin_internal.hpp"

#include <hairmesh/io.hpp>

#include <cstdio>
#include <cstring>
#include <new>

namespace hairmesh {
namespace internal {

namespace {

int fail(char* message, std::size_t size, int code, const char* what)
{
    std::snprintf(message, size, "%s", what);
    return code;
}

// Runs a writer, turning every exception into a status code and message.
template <typename F> int guarded(char* message, std::size_t size, F&& f)
{
    try {
        f();
        return HM_PLUGIN_OK;
    } catch (const Error& e) {
        return fail(message, size, int(e.code()), e.what());
    } catch (const std::bad_alloc&) {
        return fail(message, size, HM_PLUGIN_ERROR_OUT_OF_MEMORY, "out of memory");
    } catch (const std::exception& e) {
        return fail(message, size, HM_PLUGIN_ERROR_UNKNOWN, e.what());
    } catch (...) {
        return fail(message, size, HM_PLUGIN_ERROR_UNKNOWN, "unknown error");
    }
}

template <typename T> const T& at(const void* base, std::size_t stride, std::size_t i)
{
    return *reinterpret_cast<const T*>(static_cast<const char*>(base) + i * stride);
}

int exportHair(const HMExportRequest* r, char* message, std::size_t size)
{
    return guarded(message, size, [&] {
        const HMStrandsView& v = *r->strands;
        Strands s;
        s.offsets.assign(v.offsets, v.offsets + v.strandCount + 1);
        s.points.resize(3 * v.pointCount);
        s.widths.resize(v.pointCount, 1.0f);
        for (std::size_t i = 0; i < v.pointCount; ++i) {
            std::memcpy(&s.points[3 * i], &at<float>(v.points, v.pointStride, i),
                        3 * sizeof(float));
            if (v.widths) s.widths[i] = at<float>(v.widths, v.widthStride, i);
        }
        writeHair(s, r->path);
    });
}

int exportNative(const HMExportRequest* r, char* message, std::size_t size)
{
    return guarded(message, size, [&] {
        const HMMeshView& v = *r->mesh;
        MeshDescriptor d;
        d.positions.resize(v.vertexCount);
        for (std::size_t i = 0; i < v.vertexCount; ++i) {
            const double* p = &at<double>(v.positions, v.positionStride, i);
            d.positions[i] = Vec3(p[0], p[1], p[2]);
        }
        d.parents.assign(v.parents, v.parents + v.vertexCount);
        d.bundleArity.assign(v.bundleArity, v.bundleArity + v.bundleCount);
        d.bundleTip.assign(v.bundleTip, v.bundleTip + v.bundleCount);
        d.corners.assign(v.corners, v.corners + v.cornerCount);
        saveMesh(HairMesh::fromDescriptor(d), r->path);
    });
}

const char* const kHairExtensions[] = {".hair", nullptr};
const char* const kNativeExtensions[] = {".hmesh", nullptr};

const HMPluginDescriptor kHair = {sizeof(HMPluginDescriptor),
                                  HM_PLUGIN_ABI_VERSION,
                                  HM_PLUGIN_FLAG_NEEDS_STRANDS,
                                  "hair",
                                  "Cem Yuksel's .hair strands (points and thickness)",
                                  kHairExtensions,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  exportHair};
const HMPluginDescriptor kNative = {sizeof(HMPluginDescriptor),
                                    HM_PLUGIN_ABI_VERSION,
                                    HM_PLUGIN_FLAG_NEEDS_MESH,
                                    "hmesh",
                                    "libhairmesh native hair mesh (exact round trip)",
                                    kNativeExtensions,
                                    nullptr,
                                    nullptr,
                                    nullptr,
                                    exportNative};

} // namespace

const HMPluginDescriptor* hairExporter()
{
    return &kHair;
}
const HMPluginDescriptor* nativeExporter()
{
    return &kNative;
}

} // namespace internal
} // namespace hairmesh

// SPDX-License-Identifier: Apache-2.0
// The built-in exporters, registered through the same descriptors as loaded plugins: they
// rebuild the library's own types from the plain views and call the regular writers.
#include "plugin/plugin_internal.hpp"

#include <hairmesh/io.hpp>
#include <hairmesh/sdk/catch_all.hpp>
#include <hairmesh/sdk/views.hpp>

#include <cstring>

namespace hairmesh {
namespace internal {

namespace {

// Runs a writer through the plugin SDK's catch-all, the library's Error keeping its code.
template <typename F> int guarded(char* message, std::size_t size, F&& f)
{
    return sdk::catchAll(message, size, [&] {
        try {
            f();
        } catch (const Error& e) {
            throw sdk::Failure(int(e.code()), e.what());
        }
        return int(HM_PLUGIN_OK);
    });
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
            std::memcpy(&s.points[3 * i], sdk::element<float>(v.points, v.pointStride, i),
                        3 * sizeof(float));
            if (v.widths) s.widths[i] = *sdk::element<float>(v.widths, v.widthStride, i);
        }
        // Before the file is written: a cancelled export leaves nothing (issue 13: this
        // exporter never asked, so a cancel returned success).
        if (r->progress && !r->progress(r->progressData, 0.5))
            throw sdk::Failure(HM_PLUGIN_ERROR_CANCELLED, "cancelled");
        writeHair(s, r->path);
        if (r->progress) r->progress(r->progressData, 1.0);
    });
}

int exportNative(const HMExportRequest* r, char* message, std::size_t size)
{
    return guarded(message, size, [&] {
        const HMMeshView& v = *r->mesh;
        MeshDescriptor d;
        d.positions.resize(v.vertexCount);
        for (std::size_t i = 0; i < v.vertexCount; ++i) {
            const double* p = sdk::element<double>(v.positions, v.positionStride, i);
            d.positions[i] = Vec3(p[0], p[1], p[2]);
        }
        d.parents.assign(v.parents, v.parents + v.vertexCount);
        d.bundleArity.assign(v.bundleArity, v.bundleArity + v.bundleCount);
        d.bundleTip.assign(v.bundleTip, v.bundleTip + v.bundleCount);
        d.corners.assign(v.corners, v.corners + v.cornerCount);
        // The metadata of a host that sends it (plugin ABI growth rule: read through the size).
        if (HM_PLUGIN_HAS_FIELD(&v, HMMeshView, bundleGroups)) {
            d.units = Units(v.units);
            if (v.bundleGroups && v.groupCount) {
                d.groupNames.assign(v.groupNames, v.groupNames + v.groupCount);
                d.bundleGroups.assign(v.bundleGroups, v.bundleGroups + v.bundleCount);
            }
        }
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

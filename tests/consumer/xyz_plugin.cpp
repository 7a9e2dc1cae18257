// SPDX-License-Identifier: Apache-2.0
// A third party's exporter built with the installed plugin SDK and hairmesh_add_plugin(): one
// "x y z" line a point, written atomically, every failure returned as a code and a message.
#include <hairmesh/plugin_sdk.hpp>

namespace {

using namespace hairmesh::sdk;

int writeXyz(const HMExportRequest* r, char* message, size_t size)
{
    return catchAll(message, size, [&] {
        if (r->optionCount) throw Failure(HM_PLUGIN_ERROR_INVALID_ARGUMENT, "no options");
        const HMStrandsView& s = *r->strands;
        AtomicWriter file;
        if (!file.open(r->path)) return setError(message, size, HM_PLUGIN_ERROR_IO, file.error());
        TextWriter out(file);
        for (size_t i = 0; i < s.pointCount; ++i) {
            Vec3 p = strandPoint(s, i);
            out.printf("%.9g %.9g %.9g\n", p.x, p.y, p.z);
        }
        if (!out.flush()) return setError(message, size, HM_PLUGIN_ERROR_IO, out.error());
        if (!file.commit()) return setError(message, size, HM_PLUGIN_ERROR_IO, file.error());
        return int(HM_PLUGIN_OK);
    });
}

const char* const kExtensions[] = {".xyz", nullptr};
const HMPluginDescriptor kDescriptor = {
    sizeof(HMPluginDescriptor), HM_PLUGIN_ABI_VERSION, HM_PLUGIN_FLAG_NEEDS_STRANDS, "xyz",
    "points as text", kExtensions, "no options\n", nullptr, nullptr, writeXyz};

} // namespace

extern "C" HM_PLUGIN_EXPORT const HMPluginDescriptor* hmPluginEntry(void)
{
    return &kDescriptor;
}

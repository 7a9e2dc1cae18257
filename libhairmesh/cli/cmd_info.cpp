// SPDX-License-Identifier: Apache-2.0
#include "cli/cli.hpp"

#include <glm/common.hpp>

#include <chrono>

using namespace hairmesh;
using namespace hairmesh::cli;

namespace {

int cmdInfo(int argc, char** argv)
{
    Args a = parse(argc, argv, 2, {}, {"group"});
    if (a.has("help") ) {
        std::printf("usage: hairmesh info MESH [--group NAME]\n  Prints counts, layers, bounds and "
                    "vertex classes.\n");
        return 0;
    }
    checkPositionals(a.positional, "info");
    if (a.positional.size() != 1) throw Usage("info needs one MESH");
    HairMesh m = openMesh(a.positional[0], a.has("group") ? std::vector<std::string>{a.str("group")}
                                                          : std::vector<std::string>{});
    auto cls = m.classifyVertices();
    std::size_t root = 0, ext = 0, in = 0;
    for (auto c : cls) (c == VertexClass::Root ? root : c == VertexClass::External ? ext : in)++;
    Vec3 lo(1e300), hi(-1e300);
    for (const Vec3& p : m.positions()) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    std::printf("file:      %s\n", a.positional[0].c_str());
    std::printf("vertices:  %zu (root %zu, external %zu, internal %zu)\n", m.vertexCount(), root,
                ext, in);
    std::printf("bundles:   %zu\n", m.bundleCount());
    std::printf("faces:     %zu\n", m.faceCount());
    std::printf("layers:    %d\n", m.layerCount());
    std::printf("units:     %s\n", unitsName(m.units()));
    if (!m.groupNames().empty()) {
        std::printf("groups:    %zu\n", m.groupNames().size());
        for (const std::string& g : m.groupNames())
            std::printf("  %s: %zu bundles\n", g.c_str(), m.groupBundles(g).size());
    }
    if (m.vertexCount())
        std::printf("bounds:    (%g, %g, %g) - (%g, %g, %g)\n", lo.x, lo.y, lo.z, hi.x, hi.y, hi.z);
    std::printf("valid:     %s\n", m.validate().empty() ? "yes" : "no");
    return 0;
}

Command registration("info", "counts, layers, bounds and vertex classes of a hair mesh", cmdInfo);

} // namespace

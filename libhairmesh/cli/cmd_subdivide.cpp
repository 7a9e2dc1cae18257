// SPDX-License-Identifier: Apache-2.0
#include "cli/cli.hpp"

#include <hairmesh/subdiv.hpp>

#include <chrono>

using namespace hairmesh;
using namespace hairmesh::cli;

namespace {

// "3,7,12" -> ids.
std::vector<int32_t> parseIds(const std::string& s)
{
    std::vector<int32_t> ids;
    std::size_t pos = 0;
    while (pos <= s.size()) {
        std::size_t end = s.find(',', pos);
        if (end == std::string::npos) end = s.size();
        std::string item = s.substr(pos, end - pos);
        char* stop = nullptr;
        long long v = std::strtoll(item.c_str(), &stop, 10);
        if (item.empty() || *stop != '\0' || v < 0 || v > 0x7fffffff)
            throw Usage("--bundles expects bundle ids separated by commas, not '" + s + "'");
        ids.push_back(int32_t(v));
        pos = end + 1;
    }
    return ids;
}

int cmdSubdivide(int argc, char** argv)
{
    Args a = parse(argc, argv, 2, {}, {"scheme", "levels", "bundles", "output"});
    if (a.has("help")) {
        std::printf(
            "usage: hairmesh subdivide MESH --scheme catmull-clark|loop [options] -o OUT.hmesh\n"
            "  --scheme S      catmull-clark (any bundles) or loop (triangle bundles only)\n"
            "  --levels N      levels of subdivision, 1 to 6 (default 1)\n"
            "  --bundles IDS   only these bundles, e.g. 3,7,12 (default: all); neighbours gain\n"
            "                  the new edge vertices (docs/subdivision.md)\n");
        return 0;
    }
    checkPositionals(a.positional, "subdivide");
    if (a.positional.size() != 1 || !a.has("output"))
        throw Usage("subdivide needs MESH and -o OUT.hmesh");
    if (!a.has("scheme")) throw Usage("subdivide needs --scheme catmull-clark or --scheme loop");
    const SubdivScheme scheme = parseSubdivScheme(a.str("scheme"));
    const long long levels = a.integer("levels", 1);
    if (levels < 1 || levels > 6) throw Usage("--levels must be between 1 and 6");
    const std::string out = a.str("output");
    checkMeshOutput(out, {a.positional[0]});

    HairMesh m = openMesh(a.positional[0]);
    const std::size_t bundlesBefore = m.bundleCount();
    auto t0 = std::chrono::steady_clock::now();
    EditResult r;
    if (a.has("bundles")) {
        std::vector<int32_t> ids = parseIds(a.str("bundles"));
        r = subdivide(m, scheme, Span<const int32_t>(ids.data(), ids.size()), int32_t(levels));
    } else {
        r = subdivideAll(m, scheme, int32_t(levels));
    }
    auto t1 = std::chrono::steady_clock::now();
    saveMesh(m, out);
    std::printf("wrote %s: %zu -> %zu bundles, %zu new vertices (subdivided in %.1f ms)\n",
                out.c_str(), bundlesBefore, m.bundleCount(), r.newVertices.size(),
                std::chrono::duration<double, std::milli>(t1 - t0).count());
    return 0;
}

Command registration("subdivide", "Catmull-Clark or Loop subdivision of bundles, write .hmesh",
                     cmdSubdivide);

} // namespace

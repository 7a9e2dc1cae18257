// SPDX-License-Identifier: Apache-2.0
#include "cli/cli.hpp"
#include "cli/modeling_args.hpp"

#include <glm/common.hpp>

#include <chrono>

using namespace hairmesh;
using namespace hairmesh::cli;

namespace {

const char* className(VertexClass c)
{
    return c == VertexClass::Root ? "root" : c == VertexClass::External ? "external" : "internal";
}

// --vertices / --faces [--select "KEY=VALUE ..."] [--json]: the elements, one a line or as one
// JSON object (docs/modeling.md). Positions print with 17 significant digits (exact doubles).
int listElements(const HairMesh& m, const Args& a)
{
    KeyValues kv;
    std::stringstream sel(a.str("select"));
    std::string tok;
    while (sel >> tok) {
        const auto eq = tok.find('=');
        if (eq == std::string::npos)
            throw Usage("--select expects KEY=VALUE words, not '" + tok + "'");
        const std::string k = tok.substr(0, eq);
        if (std::find(selectionKeys().begin(), selectionKeys().end(), k) == selectionKeys().end())
            throw Usage("--select: unknown key '" + k + "=' (vertices, faces, layer, group, "
                        "sphere, box, class, grow)");
        kv[k] = tok.substr(eq + 1);
    }
    const bool json = a.has("json");
    const auto cls = m.classifyVertices();
    const auto pos = m.positions();
    const auto layers = m.vertexLayers();
    const auto parents = m.vertexParents();
    if (json) std::printf("{\n  \"units\": \"%s\"", unitsName(m.units()));
    if (a.has("vertices")) {
        const auto ids = selectedVertices(m, kv);
        if (json) std::printf(",\n  \"vertices\": [");
        for (std::size_t i = 0; i < ids.size(); ++i) {
            const std::size_t v = std::size_t(ids[i]);
            const Vec3& p = pos[v];
            if (json)
                std::printf("%s\n    {\"id\": %zu, \"layer\": %d, \"class\": \"%s\", "
                            "\"parent\": %d, \"position\": [%.17g, %.17g, %.17g]}",
                            i ? "," : "", v, layers[v], className(cls[v]), parents[v], p.x, p.y,
                            p.z);
            else
                std::printf("vertex %zu layer %d %s parent %d position %.17g %.17g %.17g\n", v,
                            layers[v], className(cls[v]), parents[v], p.x, p.y, p.z);
        }
        if (json) std::printf("%s]", ids.empty() ? "" : "\n  ");
    }
    if (a.has("faces")) {
        const auto ids = selectedFaces(m, kv);
        const auto groups = m.bundleGroups();
        if (json) std::printf(",\n  \"faces\": [");
        for (std::size_t i = 0; i < ids.size(); ++i) {
            const FaceRef r = m.face(ids[i]);
            const bool tip = r.layer == m.bundleTip(r.bundle);
            const int32_t g = groups.empty() ? -1 : groups[std::size_t(r.bundle)];
            std::string corners;
            for (int32_t c : m.faceCorners(ids[i]))
                corners += (corners.empty() ? "" : json ? ", " : " ") + std::to_string(c);
            if (json) {
                // Group names are unique non-empty strings; escape quotes and backslashes.
                std::string name;
                if (g >= 0)
                    for (char ch : m.groupNames()[std::size_t(g)]) {
                        if (ch == '"' || ch == '\\') name += '\\';
                        name += ch;
                    }
                std::printf("%s\n    {\"id\": %d, \"bundle\": %d, \"layer\": %d, \"tip\": %s, "
                            "\"group\": %s, \"corners\": [%s]}",
                            i ? "," : "", ids[i], r.bundle, r.layer, tip ? "true" : "false",
                            g >= 0 ? ("\"" + name + "\"").c_str() : "null", corners.c_str());
            } else {
                std::printf("face %d bundle %d layer %d%s group %s corners %s\n", ids[i],
                            r.bundle, r.layer, tip ? " tip" : "",
                            g >= 0 ? m.groupNames()[std::size_t(g)].c_str() : "-",
                            corners.c_str());
            }
        }
        if (json) std::printf("%s]", ids.empty() ? "" : "\n  ");
    }
    if (json) std::printf("\n}\n");
    return 0;
}

// The scalp checks (docs/modeling.md) as report lines: winding, orientation, size vs units.
void printScalpChecks(const HairMesh& m)
{
    const OrientReport r = checkScalpOrientation(m);
    std::printf("winding:   %s\n",
                r.flippedWinding.empty()
                    ? "consistent"
                    : (std::to_string(r.flippedWinding.size()) +
                       " root faces disagree with their neighbours (hairmesh edit --orient "
                       "outward fixes it)")
                          .c_str());
    std::printf("normals:   %s\n", !r.flippedOutward.empty() ? "inward (hair would grow into "
                                                                 "the scalp)"
                                    : r.flatComponents == r.components ? "undetermined (flat)"
                                                                       : "outward");
    const std::string size = scalpSizeWarning(m);
    if (!size.empty()) std::printf("size:      %s\n", size.c_str());
}

int cmdInfo(int argc, char** argv)
{
    Args a = parse(argc, argv, 2, {"vertices", "faces", "json"}, {"group", "select"});
    if (a.has("help") ) {
        std::printf("usage: hairmesh info MESH [--group NAME]\n  Prints counts, layers, bounds and "
                    "vertex classes.\n");
        std::printf("       hairmesh info MESH --vertices|--faces [--select \"KEY=VALUE ...\"] "
                    "[--json]\n  Lists ids, layers, classes and positions (or faces' bundles, "
                    "layers, groups\n  and corners) of a selection (docs/modeling.md).\n");
        return 0;
    }
    checkPositionals(a.positional, "info");
    if (a.positional.size() != 1) throw Usage("info needs one MESH");
    HairMesh m = openMesh(a.positional[0], a.has("group") ? std::vector<std::string>{a.str("group")}
                                                          : std::vector<std::string>{});
    if (a.has("vertices") || a.has("faces")) return listElements(m, a);
    if (a.has("json") || a.has("select"))
        throw Usage("--json and --select go with --vertices or --faces");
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
    printScalpChecks(m);
    return 0;
}

Command registration("info", "counts, layers, bounds and vertex classes of a hair mesh", cmdInfo);

} // namespace

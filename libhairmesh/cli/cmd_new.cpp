// SPDX-License-Identifier: Apache-2.0
#include "cli/cli.hpp"

#include <hairmesh/scalp.hpp>

#include <glm/common.hpp>

#include <chrono>

using namespace hairmesh;
using namespace hairmesh::cli;

namespace {

// Winding, outward normals and size against the units, before anything grows from the scalp.
void checkScalp(HairMesh& m, OrientMode mode)
{
    OrientOptions o;
    o.mode = mode;
    for (const std::string& w : orientScalp(m, o).warnings)
        std::fprintf(stderr, "warning: %s\n", w.c_str());
    const std::string size = scalpSizeWarning(m);
    if (!size.empty()) std::fprintf(stderr, "warning: %s\n", size.c_str());
}

ObjOptions objOptions(const Args& a)
{
    ObjOptions o;
    if (a.has("group")) o.groups.push_back(a.str("group"));
    if (a.has("units")) {
        try {
            o.units = parseUnits(a.str("units"));
        } catch (const Error& e) {
            throw Usage(std::string("--units: ") + e.what());
        }
    }
    return o;
}

int cmdNew(int argc, char** argv)
{
    Args a = parse(argc, argv, 2, {"layered"},
                   {"group", "extrude", "distance", "units", "output", "orient"});
    if (a.has("help")) {
        std::printf(
            "usage: hairmesh new SCALP.obj [--group NAME] [--extrude LAYERS] [--distance D]\n"
            "                    [--units none|mm|cm|m|in] [--orient outward|keep] -o OUT.hmesh\n"
            "       hairmesh new --layered CAGE.obj [--extrude LAYERS] [--distance D] "
            "-o OUT.hmesh\n"
            "  Root layer from the OBJ's faces (in group NAME only, if given), then LAYERS "
            "extrusions\n"
            "  of every tip face by D (default 1) along the vertex normals. --units records the "
            "unit\n"
            "  of the OBJ's coordinates on the mesh (nothing is scaled). The OBJ's face groups "
            "are\n"
            "  kept as the mesh's groups.\n"
            "  --layered reads a layered OBJ cage (what 'hairmesh cage' writes: a 'g layer_K' "
            "group\n"
            "  per layer) back to the whole hair mesh, with its units and groups, validated.\n"
            "  Scalp checks (docs/modeling.md): root faces wound against their neighbours are\n"
            "  flipped; normals pointing into the scalp's own volume are flipped (--orient\n"
            "  outward, the default) or kept with a warning (keep). D defaults to 1 cm in the\n"
            "  mesh's units; a scalp whose size does not fit its units gets a warning.\n"
            "  A --layered cage is only checked (kept as it is) unless --orient is given.\n");
        return 0;
    }
    checkPositionals(a.positional, "new");
    if (a.positional.size() != 1 || !a.has("output"))
        throw Usage("new needs SCALP.obj and -o OUT.hmesh");
    checkMeshOutput(a.str("output"), {a.positional[0]});
    const std::string orient = a.str("orient", "outward");
    if (orient != "outward" && orient != "keep")
        throw Usage("--orient must be outward or keep, not '" + orient + "'");
    HairMesh m;
    if (a.has("layered")) {
        if (a.has("group") || a.has("units"))
            throw Usage("--layered: the cage file carries its own layers, groups and units");
        m = readLayeredObj(a.positional[0]);
    } else {
        m = readObj(a.positional[0], objOptions(a));
    }
    long long layers = a.integer("extrude", 0);
    if (layers < 0 || layers > 10000) throw Usage("--extrude must be in [0, 10000]");
    // Each extrusion adds a layer of the root's size: vertices (position, parent, layer) and
    // corners, estimated before the first one.
    checkMemory(double(layers + 1) * (double(m.vertexCount()) * 48.0 +
                                      double(m.corners().size()) * 16.0),
                "new: " + std::to_string(layers) + " extrusions of " +
                    std::to_string(m.bundleCount()) + " faces");
    ExtrudeOptions ex;
    ex.distance = a.num("distance", defaultLength(m.units(), 1.0));
    // A layered cage is a finished hair mesh: it round-trips as it is unless --orient is given.
    if (a.has("layered") && !a.has("orient")) {
        for (const std::string& w : checkScalpOrientation(m).warnings)
            std::fprintf(stderr, "warning: %s (--orient outward fixes it)\n", w.c_str());
    } else {
        checkScalp(m, orient == "keep" ? OrientMode::Keep : OrientMode::Outward);
    }
    for (long long i = 0; i < layers; ++i) m.extrudeAll(ex);
    saveMesh(m, a.str("output"));
    std::printf("wrote %s: %zu vertices, %zu bundles, %d layers\n", a.str("output").c_str(),
                m.vertexCount(), m.bundleCount(), m.layerCount());
    return 0;
}

Command registration("new", "make a hair mesh from a scalp OBJ or a layered cage OBJ", cmdNew);

// The whole mesh out as a layered OBJ cage, for a modeler; 'new --layered' brings it back.
int cmdCage(int argc, char** argv)
{
    Args a = parse(argc, argv, 2, {"outer"}, {"output"});
    if (a.has("help")) {
        std::printf("usage: hairmesh cage MESH.hmesh [--outer] -o CAGE.obj\n"
                    "  Writes the whole hair mesh as a layered OBJ: one group layer_K per layer, "
                    "faces in\n"
                    "  bundle order, exact coordinates (%%.17g); 'hairmesh new --layered' reads "
                    "it back\n"
                    "  to an equal mesh. --outer writes only the volume's outer surface, for "
                    "viewing.\n");
        return 0;
    }
    if (a.positional.size() != 1 || !a.has("output")) throw Usage("cage needs MESH and -o OUT");
    const HairMesh m = loadMesh(a.positional[0]);
    LayeredObjOptions o;
    o.outer = a.has("outer");
    writeLayeredObj(m, a.str("output"), o);
    std::printf("wrote %s: %s of %zu bundles, %d layers\n", a.str("output").c_str(),
                o.outer ? "outer surface" : "layered cage", m.bundleCount(), m.layerCount());
    return 0;
}

Command cageRegistration("cage", "write a hair mesh as a layered OBJ cage for a modeler", cmdCage);

} // namespace

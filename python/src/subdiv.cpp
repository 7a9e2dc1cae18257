// SPDX-License-Identifier: Apache-2.0
// The subdiv module: Catmull-Clark and Loop subdivision of bundles (positions from OpenSubdiv).
#include "bindings.hpp"

#include <hairmesh/subdiv.hpp>
#include <hairmesh/topology.hpp>

namespace hairmesh {
namespace python {

namespace {

struct SubdivideResult : EditResult {
    std::vector<int32_t> bundleOffsets;
};

} // namespace

void exportSubdiv(py::module_& m)
{
    py::class_<SubdivideResult, EditResult>(m, "SubdivideResult",
                                            "An EditResult plus where each old bundle went.")
        .def_property_readonly(
            "bundle_offsets",
            [](const SubdivideResult& r) {
                return copyArray(r.bundleOffsets.data(), r.bundleOffsets.size());
            },
            "Old bundle b became new bundles bundle_offsets[b]:bundle_offsets[b+1] (int32 array).");
    py::class_<PyMesh> mesh = m.attr("HairMesh");
    mesh.def(
        "subdivide",
        [](PyMesh& s, py::object bundles, const std::string& scheme, int32_t levels) {
            SubdivScheme sc = parseSubdivScheme(scheme);
            std::vector<int32_t> ids;
            if (!bundles.is_none()) ids = toIndexList(bundles, "bundles");
            return topologyEdit(s, "HairMesh.subdivide", [&] {
                SubdivBundleMap map;
                SubdivideResult r;
                EditResult e = bundles.is_none()
                                   ? subdivideAll(s.mesh, sc, levels, &map)
                                   : subdivide(s.mesh, sc, {ids.data(), ids.size()}, levels, &map);
                static_cast<EditResult&>(r) = std::move(e);
                r.bundleOffsets = std::move(map.offsets);
                return r;
            });
        },
        py::arg("bundles") = py::none(), py::kw_only(), py::arg("scheme") = "catmull-clark",
        py::arg("levels") = 1,
        "Catmull-Clark ('catmull-clark') or Loop ('loop') subdivision of the given bundles (None: "
        "all), `levels` times, on every layer (positions from OpenSubdiv); each child face becomes "
        "a bundle. Loop needs triangles. Transactional. Returns a SubdivideResult.");
}

} // namespace python
} // namespace hairmesh

// SPDX-License-Identifier: Apache-2.0
// Scalp checks (docs/modeling.md): the root faces wound consistently (mixed winding fixed from
// adjacency), their normals pointing out of the mesh's own volume, and lengths that follow the
// mesh's units. Hair grows along the root faces' normals, so a reversed face grows it inward.
#pragma once

#include <hairmesh/mesh.hpp>

#include <optional>
#include <string>
#include <vector>

namespace hairmesh {

enum class OrientMode : int {
    Outward = 0, // flip a component whose normals point inward
    Keep = 1,    // leave it, with a warning
};

struct OrientOptions {
    OrientMode mode = OrientMode::Outward;
    // A point inside the head: normals should point away from it. Default: each connected
    // component's own area-weighted centroid (inside for a scalp cap or a closed head).
    std::optional<Vec3> inside;
    bool fixWinding = true; // flip faces that disagree with their neighbours
};

struct OrientReport {
    std::size_t components = 0;          // edge-connected components of the root layer
    std::vector<int32_t> flippedWinding; // bundles flipped to agree with their neighbours
    std::vector<int32_t> flippedOutward; // bundles flipped because their component faced in
    std::size_t inwardComponents = 0;    // components left facing inward (mode Keep)
    std::size_t flatComponents = 0;      // components too flat to tell inside from outside
    std::size_t nonManifoldEdges = 0;    // root edges of more than two faces (not walked)
    bool orientable = true;              // false: a component has no consistent winding
    std::vector<std::string> warnings;   // one line each, for a host to show
};

// Checks (and with fix, repairs) the winding of the root faces. Within each component the
// winding most faces already have wins; a flipped bundle has the corner order of every one of
// its faces reversed (corner 0 kept), so face and vertex ids do not change. Transactional.
HAIRMESH_API OrientReport orientScalp(HairMesh& mesh, const OrientOptions& options = {});
// The same report without changing the mesh.
HAIRMESH_API OrientReport checkScalpOrientation(const HairMesh& mesh,
                                                const OrientOptions& options = {});

// Mesh units per centimetre: 10 (mm), 1 (cm, and None: the library's examples are centimetres),
// 0.01 (m), 1 / 2.54 (in).
HAIRMESH_API double unitsPerCentimetre(Units units);
// A default given in centimetres (extrude distance, widths, style sizes) in the mesh's units.
HAIRMESH_API double defaultLength(Units units, double centimetres);

// The root layer's bounding-box diagonal in centimetres (units None read as centimetres).
HAIRMESH_API double scalpSizeCentimetres(const HairMesh& mesh);
// A warning when the root layer's size does not fit its units (a human scalp spans about 15 to
// 40 cm; outside 5 cm to 5 m it warns, naming the size and the likely unit); empty when it fits
// or the units are None.
HAIRMESH_API std::string scalpSizeWarning(const HairMesh& mesh);

} // namespace hairmesh

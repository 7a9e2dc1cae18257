// SPDX-License-Identifier: Apache-2.0
// Catmull-Clark and Loop subdivision of hair-mesh bundles (paper 3.2), positions from
// OpenSubdiv. Subdividing a bundle splits its face on every layer the same way, so child face c
// of the bundle on layer k+1 sits on top of child face c on layer k and the result is again a
// hair mesh: each child face becomes its own bundle (n quads for an n-gon under Catmull-Clark,
// four triangles under Loop), with the tip layer of its parent.
//
// Rules (docs/subdivision.md has the details):
// - Positions of the subdivided part on layer k are those of one uniform refinement of the
//   polygon mesh formed by all faces on layer k (OpenSubdiv, boundary rule "edges and corners":
//   boundary edges follow the cubic B-spline boundary curve, corners of valence 2 stay put).
// - Partial subdivision: an edge is split on every layer where it descends from a root edge of
//   a selected bundle; a bundle that is not selected but has such an edge gains the new vertex
//   on that edge on all its layers (its faces get more corners). Vertices of selected faces move
//   to their smoothed positions, so bundles that share a vertex with the selection (the touched
//   ring) change shape; every other bundle keeps its corners and positions.
// - The new vertex on a split edge that no selected face uses on that layer sits at the edge's
//   midpoint, so that face keeps its shape there.
// - Vertex ids survive: vertexMap is the identity and new vertices are appended layer by layer.
//   faceMap sends a subdivided face to the child face that holds its corner 0 (the children of
//   bundle b are consecutive bundles; SubdivBundleMap lists them) and any other face to its
//   new id. newFaces lists every face of the child bundles.
// Transactional: on any error the mesh is unchanged. validate() holds after success.
#pragma once

#include <hairmesh/common.hpp>
#include <hairmesh/mesh.hpp>
#include <hairmesh/topology.hpp>

#include <string>
#include <vector>

namespace hairmesh {

enum class SubdivScheme : int { CatmullClark = 0, Loop = 1 };

// Where the bundles went: old bundle b became new bundles [offsets[b], offsets[b+1]) (one
// bundle unless it was subdivided). For `levels` > 1 the map is composed over all levels.
struct SubdivBundleMap {
    std::vector<int32_t> offsets;
};

// Subdivide the given bundles (bundle ids, which are also root face ids' bundles) `levels`
// times. Loop needs every selected bundle, and every bundle sharing a vertex with one, to be
// triangles. Throws Error (InvalidArgument: bad id, duplicate, empty selection, levels out of
// 1..6, non-finite positions, result too large; InvalidOperation: Loop on non-triangles) and
// then leaves the mesh unchanged.
HAIRMESH_API EditResult subdivide(HairMesh& mesh, SubdivScheme scheme, Span<const int32_t> bundles,
                                  int32_t levels = 1, SubdivBundleMap* bundleMap = nullptr);
// Subdivide every bundle.
HAIRMESH_API EditResult subdivideAll(HairMesh& mesh, SubdivScheme scheme, int32_t levels = 1,
                                     SubdivBundleMap* bundleMap = nullptr);

// "catmull-clark" / "loop" (also "cc"), as used by the CLI; throws Error(InvalidArgument).
HAIRMESH_API SubdivScheme parseSubdivScheme(const std::string& name);

} // namespace hairmesh

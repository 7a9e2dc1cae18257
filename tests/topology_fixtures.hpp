// SPDX-License-Identifier: Apache-2.0
// Small hand-built hair meshes for the topology tests, with ids known in advance.
#pragma once

#include <fixtures/grid.hpp>
#include <hairmesh/hairmesh.hpp>

#include <catch2/catch.hpp>

#include <functional>
#include <string>
#include <vector>

// The shared fixtures' namespace (fixtures/grid.hpp: gridDescriptor, gridVertex), so that
// `fixtures::` names both.
namespace hairmesh {
namespace fixtures {

using hairmesh::HairMesh;
using hairmesh::MeshDescriptor;
using hairmesh::Vec3;

// The layered grid of gridDescriptor (vertex (i, j) of layer l is gridVertex(nx, ny, i, j, l);
// bundle j * nx + i has corners (i,j) (i+1,j) (i+1,j+1) (i,j+1)).
inline HairMesh grid(int nx, int ny, int layers)
{
    return HairMesh::fromDescriptor(gridDescriptor(nx, ny, layers));
}

inline std::vector<int32_t> corners(const HairMesh& m, int32_t bundle, int32_t layer)
{
    auto f = m.bundleFace(bundle, layer);
    return {f.begin(), f.end()};
}
inline std::vector<int32_t> ids(std::initializer_list<int32_t> l) { return l; }

// Runs an edit that must be refused: checks the error code, that the message contains `what`,
// and that the mesh is exactly as before (operator==, hash, revision).
inline void requireRefused(HairMesh& mesh, const std::function<void(HairMesh&)>& edit,
                           hairmesh::ErrorCode code, const std::string& what)
{
    const HairMesh before = mesh;
    const uint64_t hash = mesh.hash(), revision = mesh.topologyRevision();
    bool threw = false;
    try {
        edit(mesh);
    } catch (const hairmesh::Error& e) {
        threw = true;
        INFO("message: " << e.what());
        CHECK(e.code() == code);
        CHECK(std::string(e.what()).find(what) != std::string::npos);
    }
    CHECK(threw);
    CHECK(mesh == before);
    CHECK(mesh.hash() == hash);
    CHECK(mesh.topologyRevision() == revision);
    CHECK(mesh.validate().empty());
}

} // namespace fixtures
} // namespace hairmesh

// Small hand-built hair meshes for the topology tests, with ids known in advance.
#pragma once

#include <hairmesh/hairmesh.hpp>

#include <catch2/catch.hpp>

#include <functional>
#include <string>
#include <vector>

namespace fixtures {

using hairmesh::HairMesh;
using hairmesh::MeshDescriptor;
using hairmesh::Vec3;

// An nx x ny grid of unit quads on z = 0 with `layers` layers above it, every layer the same
// topology: root vertex (i, j) is r = j * (nx + 1) + i; its copy on layer l is l * R + r with
// R = (nx + 1) * (ny + 1), at (i, j, l). Bundle j * nx + i has corners (i,j) (i+1,j) (i+1,j+1)
// (i,j+1).
inline MeshDescriptor gridDescriptor(int nx, int ny, int layers)
{
    MeshDescriptor d;
    const int R = (nx + 1) * (ny + 1);
    for (int l = 0; l <= layers; ++l)
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i <= nx; ++i) {
                d.positions.push_back(Vec3(i, j, l));
                d.parents.push_back(l == 0 ? -1 : (l - 1) * R + j * (nx + 1) + i);
            }
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            d.bundleArity.push_back(4);
            d.bundleTip.push_back(layers);
            int r = j * (nx + 1) + i;
            for (int l = 0; l <= layers; ++l)
                for (int c : {r, r + 1, r + nx + 2, r + nx + 1}) d.corners.push_back(l * R + c);
        }
    return d;
}
inline HairMesh grid(int nx, int ny, int layers) { return HairMesh::fromDescriptor(gridDescriptor(nx, ny, layers)); }
inline int gridVertex(int nx, int ny, int i, int j, int l) { return l * (nx + 1) * (ny + 1) + j * (nx + 1) + i; }

inline std::vector<int32_t> corners(const HairMesh& m, int32_t bundle, int32_t layer)
{
    auto f = m.bundleFace(bundle, layer);
    return {f.begin(), f.end()};
}
inline std::vector<int32_t> ids(std::initializer_list<int32_t> l) { return l; }

// Runs an edit that must be refused: checks the error code, that the message contains `what`,
// and that the mesh is exactly as before (operator==, hash, revision).
inline void requireRefused(HairMesh& mesh, const std::function<void(HairMesh&)>& edit, hairmesh::ErrorCode code,
                           const std::string& what)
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

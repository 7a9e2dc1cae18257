// SPDX-License-Identifier: Apache-2.0
// Makes the bundled example hair meshes (examples/data). Run by scripts/make-examples.sh; a test
// regenerates them and compares the bytes, so the committed files are this program's output.
//   short_cut:  a hemisphere scalp (from an OBJ with a 'scalp' and a 'face' group), three layers
//               extruded along the normals: a short straight cut.
//   two_locks:  a strip whose bundles share vertices up to layer 2 and then split into two locks.
//   ponytail:   a round patch gathered into a tube that falls down: a ponytail.
// Units are centimetres; y is up.
#include <fixtures/grid.hpp>
#include <hairmesh/hairmesh.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

using namespace hairmesh;

static const double kPi = 3.14159265358979323846;

// A hemisphere-ish head of radius r: a latitude/longitude quad grid. Rings above 'scalpFrom'
// (latitude in degrees) form group 'scalp', the rest 'face'. The pole is a fan of triangles.
static void writeHeadObj(const std::string& path, double r, int rings, int segments,
                         double scalpFrom)
{
    std::ofstream f(path);
    f.precision(17);
    f << "# Example head for libhairmesh, made by examples/make_examples.cpp (centimetres, y up)\n";
    // Rings from latitude -10 to 80 degrees, then the pole.
    const double lat0 = -10.0, lat1 = 80.0;
    for (int i = 0; i <= rings; ++i) {
        double lat = (lat0 + (lat1 - lat0) * i / rings) * kPi / 180.0;
        for (int j = 0; j < segments; ++j) {
            double lon = 2.0 * kPi * j / segments;
            f << "v " << r * std::cos(lat) * std::cos(lon) << " " << r * std::sin(lat) << " "
              << -r * std::cos(lat) * std::sin(lon) << "\n";
        }
    }
    f << "v 0 " << r << " 0\n";
    auto idx = [&](int i, int j) { return i * segments + (j % segments) + 1; };
    std::string group;
    for (int i = 0; i < rings; ++i) {
        double latMid = lat0 + (lat1 - lat0) * (i + 0.5) / rings;
        std::string g = latMid >= scalpFrom ? "scalp" : "face";
        if (g != group) { f << "g " << g << "\n"; group = g; }
        for (int j = 0; j < segments; ++j)
            f << "f " << idx(i, j) << " " << idx(i, j + 1) << " " << idx(i + 1, j + 1) << " "
              << idx(i + 1, j) << "\n";
    }
    if (group != "scalp") f << "g scalp\n";
    for (int j = 0; j < segments; ++j) // relative indices for the pole fan, as some exporters write
        f << "f " << idx(rings, j) << " " << idx(rings, j + 1)
          << " -1\n"; // -1: the pole, the last vertex
}

static void shortCut(const std::string& dir)
{
    writeHeadObj(dir + "/head.obj", 10.0, 12, 32, 20.0);
    ObjOptions o;
    o.groups = {"scalp"};
    HairMesh m = readObj(dir + "/head.obj", o);
    ExtrudeOptions ex;
    ex.distance = 1.5;
    for (int i = 0; i < 3; ++i) m.extrudeAll(ex);
    saveMesh(m, dir + "/short_cut.hmesh");
}

static void twoLocks(const std::string& dir)
{
    // A 6 x 2 grid of quads on the plane y = 0, grown up the y axis.
    const int nx = 6, nz = 2;
    HairMesh m = fixtures::gridMesh(
        nx, nz, [](int x, int z) { return Vec3(x - nx * 0.5, 0.0, z - nz * 0.5); },
        fixtures::GridFaces::ReversedQuads); // normal +y
    fixtures::extrudeTranslated(m, 2, Vec3(0, 2, 0));
    // Above layer 2 the left and right halves get their own vertices: two locks that part.
    std::vector<int32_t> left, right;
    for (int32_t b = 0; b < int32_t(m.bundleCount()); ++b) {
        int x = b % nx;
        (x < nx / 2 ? left : right).push_back(b);
    }
    for (int layer = 3; layer <= 6; ++layer) {
        double spread = 0.8 * (layer - 2);
        for (int side = 0; side < 2; ++side) {
            auto& sel = side == 0 ? left : right;
            std::vector<int32_t> faces;
            for (int32_t b : sel) faces.push_back(m.faceId(b, m.bundleTip(b)));
            ExtrudeOptions ex;
            ex.mode = ExtrudeOptions::Mode::Translate;
            ex.translation = Vec3(side == 0 ? -spread : spread, 2.0, 0.0);
            ex.connectToExisting = false;
            m.extrude({faces.data(), faces.size()}, ex);
        }
    }
    saveMesh(m, dir + "/two_locks.hmesh");
}

static void ponytail(const std::string& dir)
{
    // A round patch: a centre octagon, a ring of 8 quads and an outer ring of 16 quads, at y = 0.
    std::vector<Vec3> pos;
    auto ring = [&](int n, double r) {
        for (int i = 0; i < n; ++i)
            pos.push_back(Vec3(r * std::cos(2 * kPi * i / n), 0.0, -r * std::sin(2 * kPi * i / n)));
    };
    ring(8, 1.0);   // 0..7
    ring(8, 2.0);   // 8..15
    ring(16, 3.0);  // 16..31
    std::vector<int32_t> sizes, idx;
    sizes.push_back(8);
    for (int i = 0; i < 8; ++i) idx.push_back(i);
    for (int i = 0; i < 8; ++i) {
        sizes.push_back(4);
        idx.insert(idx.end(), {i, 8 + i, 8 + (i + 1) % 8, (i + 1) % 8});
        std::swap(idx[idx.size() - 3], idx[idx.size() - 1]);
    }
    for (int i = 0; i < 8; ++i) {
        // Each middle-ring edge (8+i, 8+i+1) faces two outer edges: a pentagon keeps it simple.
        int a = 8 + i, b = 8 + (i + 1) % 8;
        int o0 = 16 + 2 * i, o1 = 16 + 2 * i + 1, o2 = 16 + (2 * i + 2) % 16;
        sizes.push_back(5);
        idx.insert(idx.end(), {a, o0, o1, o2, b});
        std::reverse(idx.end() - 5, idx.end());
    }
    HairMesh m = HairMesh::fromPolygons({pos.data(), pos.size()}, {sizes.data(), sizes.size()},
                                        {idx.data(), idx.size()});
    // Gather toward a tie 3 cm above and behind, then fall down as a tube of radius 1.2 cm.
    const int layers = 12;
    std::vector<Vec3> root(pos.begin(), pos.end());
    for (int k = 1; k <= layers; ++k) {
        auto faces = m.tipFaces();
        // New vertices are created in first-encounter order of the tip faces' corners.
        std::vector<int32_t> order;
        std::vector<uint8_t> seen(m.vertexCount(), 0);
        for (int32_t f : faces)
            for (int32_t v : m.faceCorners(f))
                if (!seen[v]) { seen[v] = 1; order.push_back(v); }
        ExtrudeOptions ex;
        ex.mode = ExtrudeOptions::Mode::Explicit;
        double t = double(k) / layers;
        double shrink = k <= 3 ? 1.0 - 0.6 * k / 3.0 : 0.4 + 0.1 * std::sin(kPi * t);
        Vec3 centre =
            k <= 3 ? Vec3(0, 1.0 * k, 1.0 * k) : Vec3(0, 3.0 - 2.2 * (k - 3), 3.0 + 0.4 * (k - 3));
        for (int32_t v : order) {
            Vec3 r = root[m.rootVertex(v)];
            ex.positions.push_back(centre + Vec3(r.x * shrink, r.z * shrink * (k <= 3 ? 0.3 : 0.0),
                                                 r.z * shrink * (k <= 3 ? 0.7 : 1.0)));
        }
        m.extrude({faces.data(), faces.size()}, ex);
    }
    saveMesh(m, dir + "/ponytail.hmesh");
}

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_examples OUTPUT_DIR\n");
        return 2;
    }
    try {
        std::string dir = argv[1];
        shortCut(dir);
        twoLocks(dir);
        ponytail(dir);
        for (const char* n : {"short_cut", "two_locks", "ponytail"}) {
            HairMesh m = loadMesh(dir + "/" + n + ".hmesh");
            std::printf("%s: %zu vertices, %zu bundles, %d layers\n", n, m.vertexCount(),
                        m.bundleCount(), m.layerCount());
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "make_examples: %s\n", e.what());
        return 1;
    }
    return 0;
}

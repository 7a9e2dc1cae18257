// SPDX-License-Identifier: Apache-2.0
// The volume module: hairmesh.Volume (density of strands or of a mesh, transmittance, numpy
// values, .vdb files) and hairmesh.SignedDistance (volume.hpp; docs/volume.md).
#include "bindings.hpp"

#include <hairmesh/volume.hpp>

#include <sstream>

namespace hairmesh {
namespace python {

namespace {

using DArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::vector<Vec3> points3(py::object o, const char* what)
{
    DArray a = DArray::ensure(o);
    if (!a || a.ndim() != 2 || a.shape(1) != 3)
        throw py::value_error(std::string(what) + " must have shape (N, 3)");
    std::vector<Vec3> p(std::size_t(a.shape(0)));
    if (!p.empty()) std::memcpy(p.data(), a.data(), p.size() * sizeof(Vec3));
    return p;
}

py::array_t<double> vecArray(const std::vector<Vec3>& v)
{
    py::array_t<double> a({py::ssize_t(v.size()), py::ssize_t(3)});
    if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(Vec3));
    return a;
}

py::tuple boxTuple(const IndexBox& b)
{
    return py::make_tuple(py::make_tuple(b.min[0], b.min[1], b.min[2]),
                          py::make_tuple(b.max[0], b.max[1], b.max[2]));
}

void defineVolume(py::module_& m)
{
    py::class_<Volume> cls(
        m, "Volume",
        "One OpenVDB float grid: 'density' (fraction of each voxel's volume occupied by hair) "
        "or 'transmittance' (toward one light). Voxel (i, j, k) is centred on (i, j, k) * "
        "voxel_size; values() is a (nz, ny, nx) float32 array of the active box.");
    cls.def_static(
           "from_strands",
           [](const PyStrands& s, double voxelSize, py::object progress) {
               VolumeOptions o;
               o.voxelSize = voxelSize;
               Progress p(progress);
               o.progress = p.fn();
               return withoutGil(p, [&] { return Volume::fromStrands(s.strands, o); });
           },
           py::arg("strands"), py::kw_only(), py::arg("voxel_size") = 0.0,
           py::arg("progress") = py::none(),
           "Density of strands (each segment a truncated cone; sum(values) * voxel_size^3 is "
           "the hair volume). voxel_size 0: the default (docs/volume.md).")
        .def_static(
            "from_mesh",
            [](const PyMesh& mesh, int64_t count, double density, float rootWidth, float tipWidth,
               int32_t pointsPerStrand, double voxelSize, py::object progress) {
                GrowOptions g;
                g.count = count;
                g.density = density;
                g.synthesis.rootWidth = rootWidth;
                g.synthesis.tipWidth = tipWidth;
                g.synthesis.pointsPerStrand = pointsPerStrand;
                VolumeOptions o;
                o.voxelSize = voxelSize;
                Progress p(progress);
                o.progress = p.fn();
                return withoutGil(p, [&] { return Volume::fromMesh(mesh.mesh, g, o); });
            },
            py::arg("mesh"), py::kw_only(), py::arg("count") = 0, py::arg("density") = 0.0,
            py::arg("root_width") = 0.008f, py::arg("tip_width") = 0.002f,
            py::arg("points_per_strand") = 0, py::arg("voxel_size") = 0.0,
            py::arg("progress") = py::none(),
            "Density of the hair the mesh would grow (count or density, widths), without "
            "growing it.")
        .def_static("read", &Volume::read, py::arg("path"), py::arg("grid") = "",
                    "The first float grid of a .vdb file, or the one named grid.")
        .def(
            "transmittance",
            [](const Volume& v, py::object direction, py::object point, double scale,
               double fibreRadius, double raySpacing, py::object progress) {
                ShadowOptions o;
                if (direction.is_none() == point.is_none())
                    throw py::value_error("give exactly one of direction= or point=");
                std::vector<double> c =
                    py::cast<std::vector<double>>(direction.is_none() ? point : direction);
                if (c.size() != 3) throw py::value_error("a light vector has 3 components");
                o.light.type = direction.is_none() ? Light::Type::Point : Light::Type::Directional;
                o.light.vector = Vec3(c[0], c[1], c[2]);
                o.extinctionScale = scale;
                o.fibreRadius = fibreRadius;
                o.raySpacing = raySpacing;
                Progress p(progress);
                o.progress = p.fn();
                return withoutGil(p, [&] { return v.transmittance(o); });
            },
            py::kw_only(), py::arg("direction") = py::none(), py::arg("point") = py::none(),
            py::arg("extinction_scale") = 1.0, py::arg("fibre_radius") = 0.0,
            py::arg("ray_spacing") = 0.5, py::arg("progress") = py::none(),
            "Transmittance toward a directional light (direction the light travels) or a point "
            "light (its position): exp(-integral of scale * density / (2 r)).")
        .def_property_readonly("name", &Volume::name, "'density', 'transmittance' or 'sdf'")
        .def_property_readonly("voxel_size", &Volume::voxelSize, "voxel edge in mesh units")
        .def_property_readonly("mean_fibre_radius", &Volume::meanFibreRadius,
                               "sum(r^2 L) / sum(r L) of the hair, mesh units")
        .def_property_readonly("active_voxel_count", &Volume::activeVoxelCount, "active voxels")
        .def_property_readonly("background", &Volume::background,
                               "0 for density, 1 for transmittance")
        .def_property_readonly(
            "box", [](const Volume& v) { return boxTuple(v.indexBox()); },
            "((xmin, ymin, zmin), (xmax, ymax, zmax)), inclusive indices")
        .def("sum", &Volume::sum, "Sum of the active values.")
        .def("min", &Volume::minValue, "Smallest active value.")
        .def("max", &Volume::maxValue, "Largest active value.")
        .def(
            "values",
            [](const Volume& v) {
                IndexBox b = v.indexBox();
                auto d = b.dims();
                py::array_t<float> a({py::ssize_t(d[2]), py::ssize_t(d[1]), py::ssize_t(d[0])});
                v.readDense(b, Span<float>(a.mutable_data(), std::size_t(b.voxelCount())));
                return a;
            },
            "The active box's values as a new (nz, ny, nx) float32 array (box gives its origin).")
        .def(
            "sample",
            [](const Volume& v, py::object pts) {
                std::vector<Vec3> p = points3(pts, "points");
                py::array_t<float> out(py::ssize_t(p.size()));
                v.sample(Span<const Vec3>(p.data(), p.size()),
                         Span<float>(out.mutable_data(), p.size()));
                return out;
            },
            py::arg("points"), "Trilinear samples at (N, 3) world points.")
        .def("write", &Volume::write, py::arg("path"), "Write a .vdb file (atomically).")
        .def_static(
            "write_all",
            [](const std::vector<const Volume*>& vs, const std::string& path) {
                Volume::writeAll(vs, path);
            },
            py::arg("volumes"), py::arg("path"), "Several volumes in one .vdb file.")
        .def("__repr__", [](const Volume& v) {
            std::ostringstream o;
            o << "<hairmesh.Volume '" << v.name() << "': " << v.activeVoxelCount()
              << " active voxels, voxel " << v.voxelSize() << ">";
            return o.str();
        });
}

void defineSignedDistance(py::module_& m)
{
    py::class_<SignedDistance> cls(
        m, "SignedDistance",
        "Signed distance to a closed polygon mesh (negative inside), OpenVDB's meshToLevelSet, "
        "sampled trilinearly.");
    cls.def_static(
           "from_mesh",
           [](py::object positions, std::vector<int32_t> sizes, std::vector<int32_t> indices,
              double voxelSize, double band, bool fillInterior, bool closeHoles) {
               std::vector<Vec3> p = points3(positions, "positions");
               SdfOptions o;
               o.voxelSize = voxelSize;
               o.exteriorBand = band;
               o.fillInterior = fillInterior;
               o.closeHoles = closeHoles;
               py::gil_scoped_release release;
               return SignedDistance::fromMesh(Span<const Vec3>(p.data(), p.size()),
                                               Span<const int32_t>(sizes.data(), sizes.size()),
                                               Span<const int32_t>(indices.data(), indices.size()),
                                               o);
           },
           py::arg("positions"), py::arg("face_sizes"), py::arg("indices"), py::kw_only(),
           py::arg("voxel_size") = 0.0, py::arg("band") = 3.0, py::arg("fill_interior") = true,
           py::arg("close_holes") = true,
           "From polygons: face_sizes[i] corners each, indices concatenated.")
        .def_static(
            "from_obj",
            [](const std::string& path, double voxelSize) {
                SdfOptions o;
                o.voxelSize = voxelSize;
                py::gil_scoped_release release;
                return SignedDistance::fromObj(path, o);
            },
            py::arg("path"), py::kw_only(), py::arg("voxel_size") = 0.0,
            "From every face of an OBJ (boundary loops capped).")
        .def_property_readonly("voxel_size", &SignedDistance::voxelSize, "voxel edge")
        .def(
            "distance",
            [](const SignedDistance& s, py::object pts) {
                std::vector<Vec3> p = points3(pts, "points");
                py::array_t<double> out(py::ssize_t(p.size()));
                s.distance(Span<const Vec3>(p.data(), p.size()),
                           Span<double>(out.mutable_data(), p.size()));
                return out;
            },
            py::arg("points"), "Signed distances at (N, 3) points (+band beyond it).")
        .def(
            "gradient",
            [](const SignedDistance& s, py::object pts) {
                std::vector<Vec3> p = points3(pts, "points"), g(p.size());
                s.gradient(Span<const Vec3>(p.data(), p.size()), Span<Vec3>(g.data(), g.size()));
                return vecArray(g);
            },
            py::arg("points"), "Gradients of the trilinear field, (N, 3).")
        .def(
            "closest_point",
            [](const SignedDistance& s, py::object pts) {
                std::vector<Vec3> p = points3(pts, "points"), g(p.size());
                s.closestPoint(Span<const Vec3>(p.data(), p.size()),
                               Span<Vec3>(g.data(), g.size()));
                return vecArray(g);
            },
            py::arg("points"), "Nearest surface points, (N, 3).")
        .def(
            "to_mesh",
            [](const SignedDistance& s, double iso, double adaptivity) {
                PolygonMesh pm = s.toMesh(iso, adaptivity);
                return py::make_tuple(vecArray(pm.positions),
                                      copyArray(pm.faceSizes.data(), pm.faceSizes.size()),
                                      copyArray(pm.indices.data(), pm.indices.size()));
            },
            py::arg("isovalue") = 0.0, py::arg("adaptivity") = 0.0,
            "(positions (V, 3), face_sizes, indices) of the isosurface (volumeToMesh).")
        .def("volume", &SignedDistance::volume, "The level set grid ('sdf') as a Volume.");
}

} // namespace

void exportVolume(py::module_& m)
{
    defineVolume(m);
    defineSignedDistance(m);
}

} // namespace python
} // namespace hairmesh

// SPDX-License-Identifier: Apache-2.0
// hairmesh::Volume around an OpenVDB FloatGrid: queries, dense reads, .vdb files, memory checks.
#include "volume/volume_impl.hpp"

#include <hairmesh/version.h>

#include "io/atomic_file.hpp"
#include "util/error.hpp"

#include <openvdb/io/File.h>
#include <openvdb/io/Stream.h>
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/Interpolation.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <mutex>
#include <sstream>
#include <unistd.h>

namespace hairmesh {
namespace internal {

void initOpenVdb()
{
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

double memoryLimit(double requested)
{
    if (requested > 0.0) return requested;
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && page > 0 ? 0.5 * double(pages) * double(page) : 8.0 * (1ull << 30);
}

void checkMemory(const char* what, double bytes, double limit)
{
    if (bytes > limit)
        throwError(ErrorCode::InvalidArgument, what, ": this would need about ",
                   bytes / double(1ull << 30), " GiB (limit ", limit / double(1ull << 30),
                   " GiB); use a larger voxel size");
}

Volume makeVolume(openvdb::FloatGrid::Ptr grid, const std::string& name, Units units,
                  double meanRadius)
{
    Volume v;
    Volume::Impl& im = VolumeAccess::impl(v);
    grid->setName(name);
    if (name == "density")
        grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    else if (name == "sdf")
        grid->setGridClass(openvdb::GRID_LEVEL_SET);
    else
        grid->setGridClass(openvdb::GRID_UNKNOWN);
    grid->insertMeta("units", openvdb::StringMetadata(unitsName(units)));
    grid->insertMeta("hairmesh_version", openvdb::StringMetadata(HM_VERSION_STRING));
    grid->insertMeta("voxel_size", openvdb::DoubleMetadata(grid->voxelSize()[0]));
    grid->insertMeta("mean_fibre_radius", openvdb::DoubleMetadata(meanRadius));
    im.grid = grid;
    im.name = name;
    im.units = units;
    im.meanRadius = meanRadius;
    return v;
}

} // namespace internal

using internal::VolumeAccess;

Volume::Volume() : mImpl(std::make_unique<Impl>())
{
    internal::initOpenVdb();
    mImpl->grid = openvdb::FloatGrid::create(0.0f);
}
Volume::~Volume() = default;
Volume::Volume(const Volume& o) : mImpl(std::make_unique<Impl>(*o.mImpl))
{
    mImpl->grid = o.mImpl->grid->deepCopy();
}
Volume& Volume::operator=(const Volume& o)
{
    if (this != &o) {
        Volume c(o);
        std::swap(mImpl, c.mImpl);
    }
    return *this;
}
Volume::Volume(Volume&& o) noexcept : mImpl(std::move(o.mImpl)) {}
Volume& Volume::operator=(Volume&& o) noexcept
{
    std::swap(mImpl, o.mImpl);
    return *this;
}

bool Volume::empty() const
{
    return mImpl->grid->activeVoxelCount() == 0;
}
const std::string& Volume::name() const
{
    return mImpl->name;
}
double Volume::voxelSize() const
{
    return mImpl->grid->voxelSize()[0];
}
Units Volume::units() const
{
    return mImpl->units;
}
double Volume::meanFibreRadius() const
{
    return mImpl->meanRadius;
}
std::size_t Volume::activeVoxelCount() const
{
    return mImpl->grid->activeVoxelCount();
}
float Volume::background() const
{
    return mImpl->grid->background();
}

IndexBox Volume::indexBox() const
{
    IndexBox b;
    if (empty()) return b;
    openvdb::CoordBBox bb = mImpl->grid->evalActiveVoxelBoundingBox();
    for (int a = 0; a < 3; ++a) {
        b.min[a] = bb.min()[a];
        b.max[a] = bb.max()[a];
    }
    return b;
}

double Volume::sum() const
{
    double s = 0.0;
    for (auto it = mImpl->grid->cbeginValueOn(); it; ++it)
        s += double(*it) * double(it.getVoxelCount());
    return s;
}

float Volume::minValue() const
{
    float m = mImpl->grid->background();
    bool first = true;
    for (auto it = mImpl->grid->cbeginValueOn(); it; ++it) {
        m = first ? *it : std::min(m, *it);
        first = false;
    }
    return m;
}

float Volume::maxValue() const
{
    float m = mImpl->grid->background();
    bool first = true;
    for (auto it = mImpl->grid->cbeginValueOn(); it; ++it) {
        m = first ? *it : std::max(m, *it);
        first = false;
    }
    return m;
}

void Volume::sample(Span<const Vec3> points, Span<float> values) const
{
    if (points.size() != values.size())
        internal::throwError(ErrorCode::InvalidArgument, "volume: ", points.size(),
                             " points but room for ", values.size(), " values");
    for (std::size_t i = 0; i < points.size(); ++i)
        if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y) ||
            !std::isfinite(points[i].z))
            internal::throwError(ErrorCode::InvalidArgument, "volume: sample point ", i,
                                 " is not finite");
    const openvdb::FloatGrid& g = *mImpl->grid;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          auto acc = g.getConstAccessor();
                          openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor,
                                                      openvdb::tools::BoxSampler>
                              s(acc, g.transform());
                          for (std::size_t i = r.begin(); i < r.end(); ++i)
                              values[i] =
                                  s.wsSample(openvdb::Vec3d(points[i].x, points[i].y, points[i].z));
                      });
}

void Volume::readDense(const IndexBox& box, Span<float> values) const
{
    if (box.empty()) {
        if (!values.empty())
            throw Error(ErrorCode::InvalidArgument, "volume: an empty box has no values");
        return;
    }
    if (uint64_t(box.voxelCount()) != values.size())
        internal::throwError(ErrorCode::InvalidArgument, "volume: the box has ", box.voxelCount(),
                             " voxels but the buffer ", values.size());
    openvdb::CoordBBox bb(openvdb::Coord(box.min[0], box.min[1], box.min[2]),
                          openvdb::Coord(box.max[0], box.max[1], box.max[2]));
    openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(bb, values.data());
    openvdb::tools::copyToDense(*mImpl->grid, dense);
}

void Volume::writeAll(const std::vector<const Volume*>& volumes, const std::string& path)
{
    openvdb::GridPtrVec grids;
    for (const Volume* v : volumes) {
        if (!v) throw Error(ErrorCode::InvalidArgument, "volume: null volume to write");
        grids.push_back(v->mImpl->grid);
    }
    openvdb::MetaMap meta;
    meta.insertMeta("creator", openvdb::StringMetadata("libhairmesh " HM_VERSION_STRING));
    std::ostringstream os(std::ios_base::binary);
    try {
        openvdb::io::Stream(os).write(grids, meta);
    } catch (const openvdb::Exception& e) {
        internal::throwError(ErrorCode::Io, "volume: cannot encode ", path, ": ", e.what());
    }
    const std::string bytes = os.str();
    internal::AtomicFile f(path);
    f.write(bytes.data(), bytes.size());
    f.commit();
}

void Volume::write(const std::string& path) const
{
    writeAll({this}, path);
}

Volume Volume::read(const std::string& path, const std::string& gridName)
{
    internal::initOpenVdb();
    openvdb::GridPtrVecPtr grids;
    try {
        openvdb::io::File f(path);
        f.open();
        grids = f.getGrids();
        f.close();
    } catch (const openvdb::Exception& e) {
        internal::throwError(ErrorCode::Io, "volume: cannot read ", path, ": ", e.what());
    }
    for (const openvdb::GridBase::Ptr& g : *grids) {
        auto fg = openvdb::gridPtrCast<openvdb::FloatGrid>(g);
        if (!fg || (!gridName.empty() && fg->getName() != gridName)) continue;
        Units units = Units::None;
        double r = 0.0;
        if (auto m = fg->getMetadata<openvdb::StringMetadata>("units")) {
            try {
                units = parseUnits(m->value());
            } catch (const Error&) {
            }
        }
        if (auto m = fg->getMetadata<openvdb::DoubleMetadata>("mean_fibre_radius")) r = m->value();
        if (!fg->transform().isLinear() || !fg->hasUniformVoxels())
            internal::throwError(ErrorCode::Parse, "volume: ", path, ": grid ", fg->getName(),
                                 " has a non-uniform transform");
        return internal::makeVolume(fg, fg->getName(), units, r);
    }
    internal::throwError(ErrorCode::Parse, "volume: ", path, " has no float grid",
                         gridName.empty() ? std::string() : " named " + gridName);
}

} // namespace hairmesh

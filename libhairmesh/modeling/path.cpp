// SPDX-License-Identifier: Apache-2.0
// Extrude along a path (modeling.hpp): the curve sampled at equal arc lengths, a rotation-
// minimising frame by double reflection (Wang, Juettler, Zheng and Liu 2008, "Computation of
// rotation minimizing frames", ACM TOG 27(1)), one Face Extrude per sample.
#include "modeling/modeling_internal.hpp"
#include "util/error.hpp"

#include <hairmesh/geometry.hpp>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>

namespace hairmesh {

using internal::throwError;

namespace {

// Unit tangents of a polyline: the segment direction at the ends, the bisector of the two
// segment directions between.
std::vector<Vec3> polylineTangents(const std::vector<Vec3>& p)
{
    const std::size_t n = p.size();
    std::vector<Vec3> t(n);
    for (std::size_t i = 0; i < n; ++i) {
        Vec3 d(0.0);
        if (i > 0) d += glm::normalize(p[i] - p[i - 1]);
        if (i + 1 < n) d += glm::normalize(p[i + 1] - p[i]);
        const double l = glm::length(d);
        t[i] = l > 0 ? d / l : glm::normalize(p[std::min(i + 1, n - 1)] - p[i > 0 ? i - 1 : 0]);
    }
    return t;
}

Vec3 perpendicular(const Vec3& t)
{
    const Vec3 a = std::abs(t.x) <= std::abs(t.y) && std::abs(t.x) <= std::abs(t.z)
                       ? Vec3(1, 0, 0)
                       : (std::abs(t.y) <= std::abs(t.z) ? Vec3(0, 1, 0) : Vec3(0, 0, 1));
    return glm::normalize(glm::cross(t, a));
}

// Double reflection: r_{i+1} from r_i across the chord, then across the tangents' bisector.
std::vector<Vec3> transportNormals(const std::vector<Vec3>& p, const std::vector<Vec3>& t, Vec3 r0)
{
    r0 -= glm::dot(r0, t[0]) * t[0];
    r0 = glm::length(r0) > 0 ? glm::normalize(r0) : perpendicular(t[0]);
    std::vector<Vec3> r(p.size());
    r[0] = r0;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) {
        const Vec3 v1 = p[i + 1] - p[i];
        const double c1 = glm::dot(v1, v1);
        Vec3 rl = r[i], tl = t[i];
        if (c1 > 0) {
            rl -= (2.0 / c1) * glm::dot(v1, r[i]) * v1;
            tl -= (2.0 / c1) * glm::dot(v1, t[i]) * v1;
        }
        const Vec3 v2 = t[i + 1] - tl;
        const double c2 = glm::dot(v2, v2);
        r[i + 1] = c2 > 0 ? rl - (2.0 / c2) * glm::dot(v2, rl) * v2 : rl;
        r[i + 1] = glm::normalize(r[i + 1] - glm::dot(r[i + 1], t[i + 1]) * t[i + 1]);
    }
    return r;
}

// The curve as a dense polyline with tangents: the points themselves, or a centripetal
// Catmull-Rom spline through them sampled 32 times per segment.
void denseCurve(const std::vector<Vec3>& path, bool smooth, std::vector<Vec3>& pts,
                std::vector<Vec3>& tan)
{
    if (!smooth || path.size() < 3) {
        pts = path;
        tan = polylineTangents(pts);
        return;
    }
    CatmullRom spline;
    spline.build(path.data(), path.size(), SplineType::Centripetal);
    const int per = 32;
    for (std::size_t s = 0; s + 1 < path.size(); ++s)
        for (int j = 0; j < per + (s + 2 == path.size() ? 1 : 0); ++j) {
            Vec3 d;
            pts.push_back(spline.evaluate(s, double(j) / per, &d));
            const double l = glm::length(d);
            tan.push_back(l > 0 ? d / l : Vec3(0.0));
        }
    const auto fallback = polylineTangents(pts);
    for (std::size_t i = 0; i < tan.size(); ++i)
        if (glm::length(tan[i]) == 0.0) tan[i] = fallback[i];
}

} // namespace

CurveFrames rotationMinimisingFrames(Span<const Vec3> points, const Vec3& firstNormal)
{
    CurveFrames f;
    f.points.assign(points.begin(), points.end());
    if (f.points.size() < 2)
        throwError(ErrorCode::InvalidArgument, "frames: a curve needs at least 2 points");
    for (std::size_t i = 0; i < f.points.size(); ++i) {
        if (!internal::finite(f.points[i]))
            throwError(ErrorCode::InvalidArgument, "frames: point ", i, " is not finite");
        if (i > 0 && f.points[i] == f.points[i - 1])
            throwError(ErrorCode::InvalidArgument, "frames: points ", i - 1, " and ", i,
                       " coincide");
    }
    f.tangents = polylineTangents(f.points);
    f.normals = transportNormals(f.points, f.tangents, firstNormal);
    f.arcLength.assign(f.points.size(), 0.0);
    for (std::size_t i = 1; i < f.points.size(); ++i)
        f.arcLength[i] = f.arcLength[i - 1] + glm::length(f.points[i] - f.points[i - 1]);
    return f;
}

EditResult extrudeAlongPath(HairMesh& mesh, Span<const int32_t> tipFaces,
                            const PathExtrudeOptions& o)
{
    const char* what = "extrude along path";
    if (o.path.size() < 2)
        throwError(ErrorCode::InvalidArgument, what, ": the path needs at least 2 points");
    for (std::size_t i = 0; i < o.path.size(); ++i) {
        if (!internal::finite(o.path[i]))
            throwError(ErrorCode::InvalidArgument, what, ": path point ", i, " is not finite");
        if (i > 0 && o.path[i] == o.path[i - 1])
            throwError(ErrorCode::InvalidArgument, what, ": path points ", i - 1, " and ", i,
                       " coincide");
    }
    if (!std::isfinite(o.twist) || !(o.scaleEnd > 0) || !std::isfinite(o.scaleEnd) ||
        !(o.taper > 0) || !std::isfinite(o.taper))
        throwError(ErrorCode::InvalidArgument, what,
                   ": twist must be finite, scaleEnd and taper > 0");
    const int layers = o.layers > 0 ? o.layers : int(o.path.size()) - 1;
    if (o.layers < 0 || o.layers > 100000)
        throwError(ErrorCode::InvalidArgument, what, ": layers must be in [0, 100000], not ",
                   o.layers);
    if (tipFaces.empty()) throwError(ErrorCode::InvalidArgument, what, ": no faces");

    // The bundles and the cross-section: the tip vertices' offsets from their centroid.
    std::vector<int32_t> bundles;
    for (int32_t f : tipFaces) {
        if (f < 0 || std::size_t(f) >= mesh.faceCount())
            throwError(ErrorCode::InvalidArgument, what, ": face ", f,
                       " does not exist (the mesh has ", mesh.faceCount(), ")");
        if (!mesh.isTipFace(f))
            throwError(ErrorCode::InvalidOperation, what, ": face ", f, " is not a tip face");
        bundles.push_back(mesh.face(f).bundle);
    }
    std::sort(bundles.begin(), bundles.end());
    bundles.erase(std::unique(bundles.begin(), bundles.end()), bundles.end());
    const std::vector<int32_t> base = faceVertices(mesh, tipFaces);
    const Vec3 c = selectionCentroid(mesh, base);

    // The curve at equal arc lengths, with its frames.
    std::vector<Vec3> dense, denseTan;
    denseCurve(o.path, o.smooth, dense, denseTan);
    if (o.anchor) {
        const Vec3 shift = c - dense[0];
        for (Vec3& p : dense)
            p += shift;
    }
    std::vector<double> arc(dense.size(), 0.0);
    for (std::size_t i = 1; i < dense.size(); ++i)
        arc[i] = arc[i - 1] + glm::length(dense[i] - dense[i - 1]);
    std::vector<Vec3> pts(std::size_t(layers) + 1), tan(pts.size());
    for (std::size_t k = 0, j = 0; k < pts.size(); ++k) {
        const double s = arc.back() * double(k) / layers;
        while (j + 2 < dense.size() && arc[j + 1] < s)
            ++j;
        const double u = std::min(1.0, std::max(0.0, (s - arc[j]) / (arc[j + 1] - arc[j])));
        pts[k] = k == 0                ? dense.front()
                 : k == pts.size() - 1 ? dense.back()
                                       : glm::mix(dense[j], dense[j + 1], u);
        const Vec3 t = glm::mix(denseTan[j], denseTan[j + 1], u);
        tan[k] = glm::length(t) > 0 ? glm::normalize(t) : glm::normalize(dense[j + 1] - dense[j]);
    }
    const std::vector<Vec3> nrm = transportNormals(pts, tan, Vec3(0.0));
    const glm::dmat3 f0(tan[0], nrm[0], glm::cross(tan[0], nrm[0]));
    const glm::dmat3 f0t = glm::transpose(f0);

    const Span<const Vec3> original = static_cast<const HairMesh&>(mesh).positions();
    HairMesh work = mesh;
    std::vector<int32_t> ancestor(work.vertexCount(), -1); // new vertex -> its base vertex
    for (int32_t v : base)
        ancestor[std::size_t(v)] = v;
    EditResult total;
    bool first = true;
    ExtrudeOptions ex;
    ex.mode = ExtrudeOptions::Mode::Translate;
    // A tip vertex shared with a bundle extruded before gets its own child: the path owns it.
    ex.connectToExisting = false;
    for (int k = 1; k <= layers; ++k) {
        std::vector<int32_t> faces;
        for (int32_t b : bundles)
            faces.push_back(work.faceId(b, work.bundleTip(b)));
        EditResult r = faceExtrude(work, {faces.data(), faces.size()}, ex);
        // Ids of old vertices survive an extrude (vertexMap); new ones take their parent's base.
        std::vector<int32_t> next(work.vertexCount(), -1);
        for (std::size_t v = 0; v < r.vertexMap.size(); ++v)
            if (r.vertexMap[v] >= 0) next[std::size_t(r.vertexMap[v])] = ancestor[v];
        const auto parents = work.vertexParents();
        for (int32_t v : r.newVertices)
            next[std::size_t(v)] = next[std::size_t(parents[v])];
        ancestor.swap(next);

        const double t = arc.back() > 0 ? double(k) / layers : 0.0;
        const double s = 1.0 + (o.scaleEnd - 1.0) * std::pow(t, o.taper);
        const glm::dmat3 fk(tan[std::size_t(k)], nrm[std::size_t(k)],
                            glm::cross(tan[std::size_t(k)], nrm[std::size_t(k)]));
        const glm::dmat3 rot =
            glm::mat3_cast(glm::angleAxis(o.twist * t, tan[std::size_t(k)])) * fk * f0t;
        Span<Vec3> pos = work.positions();
        for (int32_t v : r.newVertices) {
            const Vec3 local = original[std::size_t(ancestor[std::size_t(v)])] - c;
            pos[std::size_t(v)] = pts[std::size_t(k)] + s * (rot * local);
        }
        total = first ? r : composeEdits(total, r);
        first = false;
    }
    if (o.relax) internal::relaxAfterEdit(work, o.solve, {}, what);
    if (o.keepOut) keepOut(work, *o.keepOut, o.solve);
    total.topologyRevision = work.topologyRevision();
    mesh = std::move(work);
    return total;
}

} // namespace hairmesh

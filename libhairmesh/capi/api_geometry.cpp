// SPDX-License-Identifier: Apache-2.0
// C API: the pure geometric functions of geometry.hpp on caller buffers.
#include "capi/handles.hpp"

#include <hairmesh/geometry.hpp>

using namespace hairmesh;
using namespace hairmesh::capi;

namespace {

std::vector<Vec3> corners3(const double* xyz, std::size_t n, const char* what)
{
    if (n < 3 || n > (std::size_t(1) << 24))
        fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), ": ", n, " corners (3 to 2^24 allowed)");
    needPointer(xyz, what);
    std::vector<Vec3> c(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (!finite3(xyz + 3 * i))
            fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), ": corner ", i, " is not finite");
        c[i] = Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    }
    return c;
}

} // namespace

extern "C" {

HM_API HMError hmGetPolygonArea(const double* xyz, size_t n, double* area)
{
    HM_CATCH_BEGIN
    needPointer(area, "hmGetPolygonArea: area");
    auto c = corners3(xyz, n, "hmGetPolygonArea");
    *area = polygonArea(c.data(), c.size());
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetMeanValueCoordinates(double* weights, const double* xyz, size_t n,
                                         const double* x)
{
    HM_CATCH_BEGIN
    needPointer(weights, "hmGetMeanValueCoordinates: weights");
    needPointer(x, "hmGetMeanValueCoordinates: x");
    if (!finite3(x)) fail(HM_ERROR_INVALID_ARGUMENT, "hmGetMeanValueCoordinates: x is not finite");
    auto c = corners3(xyz, n, "hmGetMeanValueCoordinates");
    std::vector<double> w(n);
    meanValueCoordinates3(w.data(), c.data(), c.size(), Vec3(x[0], x[1], x[2]));
    std::copy(w.begin(), w.end(), weights);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmTriangulatePolygon(int32_t* triangles, const double* xy, size_t n)
{
    HM_CATCH_BEGIN
    needPointer(triangles, "hmTriangulatePolygon: triangles");
    needPointer(xy, "hmTriangulatePolygon: xy");
    if (n < 3 || n > (std::size_t(1) << 24))
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmTriangulatePolygon: "), n,
             " corners (3 to 2^24 allowed)");
    std::vector<Vec2> c(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(xy[2 * i]) || !std::isfinite(xy[2 * i + 1]))
            fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmTriangulatePolygon: corner "), i,
                 " is not finite");
        c[i] = Vec2(xy[2 * i], xy[2 * i + 1]);
    }
    std::vector<int32_t> t;
    triangulatePolygon(t, c.data(), c.size());
    if (t.size() != 3 * (n - 2))
        fail(HM_ERROR_UNKNOWN, std::string("hmTriangulatePolygon: got "), t.size() / 3,
             " triangles for ", n, " corners");
    std::copy(t.begin(), t.end(), triangles);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

} // extern "C"

// SPDX-License-Identifier: Apache-2.0
// Plugin SDK: reading the host's strided views (HMStrandsView, HMMeshView of hairmesh_plugin.h)
// element by element, header-only. Part of hairmesh::plugin_sdk (docs/plugins.md).
#ifndef HAIRMESH_SDK_VIEWS_HPP
#define HAIRMESH_SDK_VIEWS_HPP

#include <hairmesh/hairmesh_plugin.h>
#include <hairmesh/sdk/vec3.hpp>

#include <cstddef>

namespace hairmesh {
namespace sdk {

// Element i of a view attribute: it lives at (const char*)base + i * stride.
template <typename T> const T* element(const void* base, std::size_t stride, std::size_t i)
{
    return reinterpret_cast<const T*>(static_cast<const char*>(base) + i * stride);
}

// Point i of the strands (floats widened to double).
inline Vec3 strandPoint(const HMStrandsView& s, std::size_t i)
{
    const float* p = element<float>(s.points, s.pointStride, i);
    return {p[0], p[1], p[2]};
}

// The width (diameter) of point i, 0 when the view has no widths.
inline double strandWidth(const HMStrandsView& s, std::size_t i)
{
    return s.widths ? *element<float>(s.widths, s.widthStride, i) : 0.0;
}

// Vertex v of the hair mesh.
inline Vec3 meshPosition(const HMMeshView& m, std::size_t v)
{
    const double* p = element<double>(m.positions, m.positionStride, v);
    return {p[0], p[1], p[2]};
}

} // namespace sdk
} // namespace hairmesh

#endif // HAIRMESH_SDK_VIEWS_HPP

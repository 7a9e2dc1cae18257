// SPDX-License-Identifier: Apache-2.0
// The numeric options of wisps, cylinders and cylinder levels: one row each (JSON key, member,
// range), read by the JSON reader (style_json.cpp) and by the checks of wisps.cpp and
// cylinders.cpp.
#pragma once

#include "util/error.hpp"

#include <hairmesh/style.hpp>

#include <cmath>
#include <string>

namespace hairmesh {
namespace internal {

// One numeric member of T. Exactly one of real, wide and narrow is set; integer members take
// whole numbers only.
template <class T>
struct OptionRow {
    const char* name;
    double T::*real;
    int64_t T::*wide;
    int32_t T::*narrow;
    double lo, hi;

    bool integer() const { return real == nullptr; }
    double get(const T& o) const
    {
        return real ? o.*real : wide ? double(o.*wide) : double(o.*narrow);
    }
    void set(T& o, double v) const
    {
        if (real)
            o.*real = v;
        else if (wide)
            o.*wide = int64_t(v);
        else
            o.*narrow = int32_t(v);
    }
};

// exponent: the Power distribution's (read for Power only).
inline constexpr OptionRow<WispOptions> kWispRows[] = {
    {"count", nullptr, &WispOptions::wispCount, nullptr, 0.0, 2147483648.0},
    {"strandsPerWisp", nullptr, nullptr, &WispOptions::strandsPerWisp, 0.0, 1e6},
    {"radius", &WispOptions::radius, nullptr, nullptr, 0.0, 1e12},
    {"tipRadius", &WispOptions::tipRadius, nullptr, nullptr, 0.0, 1e12},  // C++: < 0 = radius
    {"variation", &WispOptions::variation, nullptr, nullptr, 0.0, 10.0},
    {"variationFrequency", &WispOptions::variationFrequency, nullptr, nullptr, 0.0, 1e12},
    {"lengthVariation", &WispOptions::lengthVariation, nullptr, nullptr, 0.0, 1.0},
    {"exponent", &WispOptions::exponent, nullptr, nullptr, 1e-6, 100.0},
};

inline constexpr OptionRow<CylinderOptions> kCylinderRows[] = {
    {"count", nullptr, &CylinderOptions::count, nullptr, 0.0, 16777216.0},
    {"radius", &CylinderOptions::radius, nullptr, nullptr, 0.0, 1e12},
    {"strandsPerLeaf", nullptr, nullptr, &CylinderOptions::strandsPerLeaf, 0.0, 1e6},
    {"exponent", &CylinderOptions::exponent, nullptr, nullptr, 1e-6, 100.0},
};

inline constexpr OptionRow<CylinderLevel> kCylinderLevelRows[] = {
    {"children", nullptr, nullptr, &CylinderLevel::children, 1.0, 1024.0},
    {"radiusScale", &CylinderLevel::radiusScale, nullptr, nullptr, 0.0, 1.0},
    {"spread", &CylinderLevel::spread, nullptr, nullptr, 0.0, 1.0},
};

constexpr std::size_t kMaxCylinderLevels = 8;  // below the first

// The row of key in rows; nullptr for none.
template <class T, std::size_t K>
const OptionRow<T>* findOption(const OptionRow<T> (&rows)[K], const std::string& key)
{
    for (const OptionRow<T>& r : rows)
        if (key == r.name) return &r;
    return nullptr;
}

// Throws Error(InvalidArgument) "what: name must be in [lo, hi], not v" unless row's value of o
// is finite and in its range.
template <class T>
void checkOption(const OptionRow<T>& row, const T& o, const char* what)
{
    const double v = row.get(o);
    if (!std::isfinite(v) || v < row.lo || v > row.hi)
        throwError(ErrorCode::InvalidArgument, what, ": ", row.name, " must be in [", row.lo, ", ",
                   row.hi, "], not ", v);
}

}  // namespace internal
}  // namespace hairmesh

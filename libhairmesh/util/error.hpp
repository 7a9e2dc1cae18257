// SPDX-License-Identifier: Apache-2.0
// The one way the library builds its errors: the message is streamed from its parts (numbers
// print as they do in a stream), the way OpenVDB's OPENVDB_THROW does, instead of chains of
// std::to_string concatenations.
//   throwError(ErrorCode::InvalidArgument, "bundle ", b, " has arity ", n);
#pragma once

#include <hairmesh/common.hpp>

#include <sstream>
#include <string>

namespace hairmesh {
namespace internal {

// The parts written one after another to a string (doubles with 10 significant digits, so a
// range such as [0, 2147483648] reads as written).
template <typename... Parts> std::string errorMessage(const Parts&... parts)
{
    std::ostringstream s;
    s.precision(10);
    (s << ... << parts);
    return s.str();
}

// Throws Error(code) with the streamed parts as its message.
template <typename... Parts> [[noreturn]] void throwError(ErrorCode code, const Parts&... parts)
{
    throw Error(code, errorMessage(parts...));
}

} // namespace internal
} // namespace hairmesh

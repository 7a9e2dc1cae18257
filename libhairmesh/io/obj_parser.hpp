// SPDX-License-Identifier: Apache-2.0
// The tokenizer and number reader the OBJ readers share (the scalp OBJ, the layered cage):
// errors name the file and the line.
#pragma once

#include "util/error.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

namespace hairmesh {
namespace internal {

struct ObjParser {
    const std::string& name;
    std::size_t line = 0;

    template <typename... Parts> [[noreturn]] void fail(const Parts&... what) const
    {
        internal::throwError(ErrorCode::Parse, name, ":", line, ": ", what...);
    }

    static bool isSpace(char c)
    {
        return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
    }

    static std::string_view token(std::string_view& s)
    {
        std::size_t i = 0;
        while (i < s.size() && isSpace(s[i]))
            ++i;
        std::size_t j = i;
        while (j < s.size() && !isSpace(s[j]))
            ++j;
        std::string_view t = s.substr(i, j - i);
        s.remove_prefix(j);
        return t;
    }

    double number(std::string_view t, const char* what) const
    {
        if (t.empty()) fail(std::string("missing ") + what + " (truncated line?)");
        double v = 0.0;
        const char* b = t.data();
        if (*b == '+') ++b;
        auto r = std::from_chars(b, t.data() + t.size(), v);
        if (r.ec != std::errc() || r.ptr != t.data() + t.size())
            fail("'" + std::string(t) + "' is not a number (" + what + ")");
        if (!std::isfinite(v)) fail(std::string(what) + " is not finite");
        return v;
    }
};

} // namespace internal
} // namespace hairmesh

// SPDX-License-Identifier: Apache-2.0
// A small JSON reader (RFC 8259) for style files: a tree of values, each remembering the line
// and column where it starts so that later checks can point at the offending value.
#pragma once

#include <hairmesh/common.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace hairmesh {
namespace internal {

struct JsonValue {
    enum class Type { Null, Bool, Number, String, Array, Object };
    Type type = Type::Null;
    bool boolean = false;
    double number = 0.0;
    bool integral = false;  // the number was written without fraction or exponent
    std::string string;
    std::vector<JsonValue> items;                            // Array
    std::vector<std::pair<std::string, JsonValue>> members;  // Object, in file order
    int line = 1;
    int column = 1;

    const JsonValue* find(const std::string& key) const;
    const char* typeName() const;
};

// Parse a whole document; throws Error(Parse) "name:line:column: message". Duplicate keys,
// trailing commas, comments and text after the value are errors; the text's size, the nesting
// and the number of values are bounded by limits (maxTextBytes, maxDepth, maxValues).
JsonValue parseJson(const std::string& text, const std::string& name,
                    const ReadLimits& limits = {});

}  // namespace internal
}  // namespace hairmesh

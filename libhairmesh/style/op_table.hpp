// SPDX-License-Identifier: Apache-2.0
// The table of styling operations (rows in operations.hpp, beside their kernels): what the
// validator, the JSON reader, the public styleOperations() (C API, Python, the docs test) read
// instead of each keeping its own names, ranges and rules.
#pragma once

#include <hairmesh/style.hpp>

#include <cstddef>
#include <string>

namespace hairmesh {
namespace internal {

constexpr double kStyleBig = 1e12;  // the bound of "any" lengths, frequencies and angles

// A numeric field of StyleOp: its JSON key, its member, its range. Exactly one of real and
// integer is set.
struct FieldRow {
    const char* name;
    double StyleOp::*real;
    int32_t StyleOp::*integer;
    double lo, hi;
};

// Every numeric field of StyleOp, in the order validateStyle checks them.
inline constexpr FieldRow kFieldRows[] = {
    {"amount", &StyleOp::amount, nullptr, 0.0, kStyleBig},
    {"radius", &StyleOp::radius, nullptr, 0.0, kStyleBig},
    {"amplitude", &StyleOp::amplitude, nullptr, 0.0, kStyleBig},
    {"frequency", &StyleOp::frequency, nullptr, 0.0, kStyleBig},
    {"variation", &StyleOp::variation, nullptr, 0.0, 1.0},
    {"angle", &StyleOp::angle, nullptr, -kStyleBig, kStyleBig},
    {"angleVariation", &StyleOp::angleVariation, nullptr, 0.0, 360.0},
    {"octaves", nullptr, &StyleOp::octaves, 1.0, 16.0},
    {"lacunarity", &StyleOp::lacunarity, nullptr, 1e-3, 1e3},
    {"gain", &StyleOp::gain, nullptr, 0.0, 1.0},
    {"correlation", &StyleOp::correlation, nullptr, 0.0, 1.0},
    {"tightness", &StyleOp::tightness, nullptr, 0.0, 1.0},
    {"tipSpread", &StyleOp::tipSpread, nullptr, 0.0, 1.0},
    {"clumps", nullptr, &StyleOp::clumps, 0.0, 65536.0},
    {"fraction", &StyleOp::fraction, nullptr, 0.0, 1.0},
    {"turns", &StyleOp::turns, nullptr, -kStyleBig, kStyleBig},
};

inline double fieldValue(const FieldRow& f, const StyleOp& op)
{
    return f.real ? op.*f.real : double(op.*f.integer);
}
inline void setField(const FieldRow& f, StyleOp& op, double value)
{
    if (f.real)
        op.*f.real = value;
    else
        op.*f.integer = int32_t(value);
}
// The row of a field name; nullptr for none.
const FieldRow* findField(const std::string& name);

// What an empty ramp means for an operation.
enum class DefaultRamp {
    FadeIn,  // [[0, 0], [0.1, 1]]: displacements leave the root on the scalp
    Linear,  // [[0, 0], [1, 1]]
    One      // constant 1 (the ramp is not read)
};
Ramp makeRamp(DefaultRamp r);

// What the styling pass prepares for an operation.
enum OpFlag : unsigned {
    kNeedsFrame = 1,    // reads the mesh frame T, N, B (built once per strand, on first use)
    kUsesCentres = 2,   // reads centre curves (bundle centres or `clumps` leaders)
    kCuts = 4           // may shorten strands (not allowed in a wisp style)
};

struct FieldDefault {
    const char* name;  // a kFieldRows name
    double value;
};
constexpr int kMaxOpFields = 8;

// One operation: its JSON type name, the fields it reads besides amount, ramp, mask and seed,
// with their defaults (makeStyleOp), its flags and its default ramp.
struct OpRow {
    StyleOpType type;
    const char* name;
    FieldDefault fields[kMaxOpFields];  // ends at the first null name
    unsigned flags;
    DefaultRamp ramp;
};

// The rows, in StyleOpType order.
const OpRow* opRowsBegin();
const OpRow* opRowsEnd();
// The row of a type or JSON name; nullptr for none.
const OpRow* findOp(StyleOpType type);
const OpRow* findOp(const std::string& name);
// "curl, wave, ...": the names, for messages.
std::string opNameList();
// Throws Error(InvalidArgument) "style operation i (name): what".
[[noreturn]] void badStyleOp(std::size_t i, const StyleOp& op, const std::string& what);

}  // namespace internal
}  // namespace hairmesh

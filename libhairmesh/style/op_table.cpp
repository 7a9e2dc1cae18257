// SPDX-License-Identifier: Apache-2.0
// The table of styling operations gathered from the rows of operations.hpp, and what reads
// only the table: lookups, makeStyleOp, validateStyle.
#include "style/op_table.hpp"
#include "style/operations.hpp"
#include "util/error.hpp"

#include <array>
#include <cmath>
#include <cstring>

namespace hairmesh {
namespace internal {

namespace {

template <class... Ops>
constexpr std::array<OpRow, sizeof...(Ops)> rowsOf(ops::OpList<Ops...>)
{
    return {{Ops::kRow...}};
}
constexpr auto kRows = rowsOf(ops::Operations{});

// The rows are in StyleOpType order from 0 (the numbers are never changed), so a type is its
// row's index; and every field a row names is in kFieldRows.
constexpr bool rowsInTypeOrder()
{
    for (std::size_t k = 0; k < kRows.size(); ++k)
        if (int(kRows[k].type) != int(k)) return false;
    return true;
}
static_assert(rowsInTypeOrder(), "operations.hpp: Operations must list the rows in type order");

constexpr bool sameName(const char* a, const char* b)
{
    while (*a && *a == *b) ++a, ++b;
    return *a == *b;
}
constexpr bool fieldsKnown()
{
    for (const OpRow& r : kRows)
        for (const FieldDefault& f : r.fields) {
            if (!f.name) break;
            bool found = false;
            for (const FieldRow& g : kFieldRows) found = found || sameName(f.name, g.name);
            if (!found) return false;
        }
    return true;
}
static_assert(fieldsKnown(), "operations.hpp: a row names a field that kFieldRows lacks");

}  // namespace

const FieldRow* findField(const std::string& name)
{
    for (const FieldRow& f : kFieldRows)
        if (name == f.name) return &f;
    return nullptr;
}

Ramp makeRamp(DefaultRamp r)
{
    switch (r) {
    case DefaultRamp::FadeIn: return Ramp{{0.0, 0.1}, {0.0, 1.0}};
    case DefaultRamp::Linear: return Ramp::linear(0.0, 1.0);
    case DefaultRamp::One: return Ramp::constant(1.0);
    }
    return Ramp::constant(1.0);
}

const OpRow* opRowsBegin() { return kRows.data(); }
const OpRow* opRowsEnd() { return kRows.data() + kRows.size(); }

const OpRow* findOp(StyleOpType type)
{
    const int t = int(type);
    return t >= 0 && std::size_t(t) < kRows.size() ? &kRows[std::size_t(t)] : nullptr;
}

const OpRow* findOp(const std::string& name)
{
    for (const OpRow& r : kRows)
        if (name == r.name) return &r;
    return nullptr;
}

void badStyleOp(std::size_t i, const StyleOp& op, const std::string& what)
{
    const OpRow* row = findOp(op.type);
    internal::throwError(ErrorCode::InvalidArgument, "style operation ", i, " (",
                         (row ? row->name : "?"), "): ", what);
}

std::string opNameList()
{
    std::string s;
    for (const OpRow& r : kRows) s += (s.empty() ? "" : ", ") + std::string(r.name);
    return s;
}

}  // namespace internal

StyleOp makeStyleOp(StyleOpType type)
{
    StyleOp op;
    op.type = type;
    if (const internal::OpRow* r = internal::findOp(type))
        for (const internal::FieldDefault& f : r->fields) {
            if (!f.name) break;
            internal::setField(*internal::findField(f.name), op, f.value);
        }
    return op;
}

const std::vector<StyleOpInfo>& styleOperations()
{
    static const std::vector<StyleOpInfo> table = [] {
        using namespace internal;
        std::vector<StyleOpInfo> out;
        for (const OpRow& r : kRows) {
            StyleOpInfo info{r.type, r.name, {}, (r.flags & kNeedsFrame) != 0,
                             (r.flags & kCuts) != 0, makeRamp(r.ramp)};
            const FieldRow& amount = *findField("amount");
            info.fields.push_back({amount.name, StyleOp{}.amount, amount.lo, amount.hi, false});
            for (const FieldDefault& f : r.fields) {
                if (!f.name) break;
                const FieldRow& g = *findField(f.name);
                info.fields.push_back({g.name, f.value, g.lo, g.hi, g.integer != nullptr});
            }
            out.push_back(std::move(info));
        }
        return out;
    }();
    return table;
}

namespace {

void validateOp(std::size_t i, const StyleOp& op)
{
    using internal::badStyleOp;
    const internal::OpRow* row = internal::findOp(op.type);
    if (!row)
        internal::throwError(ErrorCode::InvalidArgument, "style operation ", i, ": unknown type ",
                             int(op.type));
    // Every field, whether this type reads it or not (a stray value is an error either way).
    for (const internal::FieldRow& f : internal::kFieldRows) {
        const double v = internal::fieldValue(f, op);
        if (!std::isfinite(v) || v < f.lo || v > f.hi)
            badStyleOp(
                i, op,
                internal::errorMessage(f.name, " must be in [", f.lo, ", ", f.hi, "], not ", v));
    }
    const Ramp& r = op.ramp;
    if (r.t.size() != r.v.size()) badStyleOp(i, op, "the ramp needs as many values as positions");
    for (std::size_t k = 0; k < r.t.size(); ++k) {
        if (!std::isfinite(r.t[k]) || r.t[k] < 0.0 || r.t[k] > 1.0)
            badStyleOp(i, op, "ramp positions must be in [0, 1]");
        if (!std::isfinite(r.v[k])) badStyleOp(i, op, "ramp values must be finite");
        if (k > 0 && r.t[k] < r.t[k - 1]) badStyleOp(i, op, "ramp positions must be ascending");
    }
    for (double v : op.mask.bundleValues)
        if (!std::isfinite(v) || v < 0.0 || v > 1.0)
            badStyleOp(i, op, "mask bundle values must be in [0, 1]");
}

}  // namespace

void validateStyle(const Style& style)
{
    for (std::size_t i = 0; i < style.operations.size(); ++i) validateOp(i, style.operations[i]);
}

}  // namespace hairmesh

// SPDX-License-Identifier: Apache-2.0
// Style files (docs/styling.md): JSON to Style / HairGroup / WispOptions / CylinderOptions, with
// every error pointing at the line and column of the offending value.
#include "util/read_file.hpp"
#include "style/json.hpp"
#include "style/op_table.hpp"
#include "style/option_table.hpp"
#include "util/error.hpp"

#include <hairmesh/style.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace hairmesh {

namespace {

using internal::JsonValue;
using Type = JsonValue::Type;

class Reader {
public:
    explicit Reader(const std::string& name) : mName(name) {}

    [[noreturn]] void fail(const JsonValue& v, const std::string& msg) const
    {
        internal::throwError(ErrorCode::Parse, mName, ":", v.line, ":", v.column, ": ", msg);
    }

    void expect(const JsonValue& v, Type t, const std::string& what) const
    {
        if (v.type != t) {
            JsonValue tmp;
            tmp.type = t;
            fail(v, what + " must be " + tmp.typeName() + ", not " + v.typeName());
        }
    }

    // Reject keys outside the allowed set ("comment" is allowed everywhere).
    void keys(const JsonValue& obj, const std::set<std::string>& allowed,
              const std::string& where) const
    {
        for (const auto& m : obj.members) {
            if (m.first == "comment" || allowed.count(m.first)) continue;
            std::string list;
            for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
            fail(m.second, "unknown key \"" + m.first + "\" in " + where +
                               " (expected one of: " + list + ")");
        }
    }

    double number(const JsonValue& v, const std::string& key, double lo, double hi) const
    {
        expect(v, Type::Number, "\"" + key + "\"");
        if (v.number < lo || v.number > hi)
            fail(v, "\"" + key + "\" must be in [" + fmt(lo) + ", " + fmt(hi) + "], not " +
                        fmt(v.number));
        return v.number;
    }

    int64_t integer(const JsonValue& v, const std::string& key, double lo, double hi) const
    {
        double d = number(v, key, lo, hi);
        if (!v.integral || std::floor(d) != d) fail(v, "\"" + key + "\" must be an integer");
        return int64_t(d);
    }

    bool boolean(const JsonValue& v, const std::string& key) const
    {
        expect(v, Type::Bool, "\"" + key + "\"");
        return v.boolean;
    }

    std::vector<int32_t> intList(const JsonValue& v, const std::string& key) const
    {
        expect(v, Type::Array, "\"" + key + "\"");
        std::vector<int32_t> out;
        for (const JsonValue& x : v.items)
            out.push_back(int32_t(integer(x, key + " entry", 0, 2147483647.0)));
        return out;
    }

    static std::string fmt(double d)
    {
        std::ostringstream s;
        s << d;
        return s.str();
    }

    Ramp ramp(const JsonValue& v) const
    {
        if (v.type == Type::Number) return Ramp::constant(v.number);
        if (v.type != Type::Array)
            fail(v, "\"ramp\" must be a number or an array of [position, value] pairs");
        Ramp r;
        for (const JsonValue& p : v.items) {
            if (p.type != Type::Array || p.items.size() != 2)
                fail(p, "a ramp entry must be a [position, value] pair");
            double t = number(p.items[0], "ramp position", 0.0, 1.0);
            if (!r.t.empty() && t < r.t.back())
                fail(p.items[0], "ramp positions must be ascending");
            r.t.push_back(t);
            r.v.push_back(number(p.items[1], "ramp value", -1e12, 1e12));
        }
        if (r.t.empty()) fail(v, "a ramp needs at least one [position, value] pair");
        return r;
    }

    StyleMask mask(const JsonValue& v) const
    {
        expect(v, Type::Object, "\"mask\"");
        keys(v, {"bundles", "rootFaces", "groups", "bundleValues", "invert"}, "a mask");
        StyleMask m;
        if (auto* x = v.find("bundles")) m.bundles = intList(*x, "bundles");
        if (auto* x = v.find("rootFaces")) m.rootFaces = intList(*x, "rootFaces");
        if (auto* x = v.find("groups")) m.groups = intList(*x, "groups");
        if (auto* x = v.find("bundleValues")) {
            expect(*x, Type::Array, "\"bundleValues\"");
            for (const JsonValue& e : x->items)
                m.bundleValues.push_back(number(e, "bundleValues entry", 0.0, 1.0));
        }
        if (auto* x = v.find("invert")) m.invert = boolean(*x, "invert");
        return m;
    }

    StyleOp op(const JsonValue& v, std::size_t index) const
    {
        expect(v, Type::Object, "an operation");
        const JsonValue* t = v.find("type");
        if (!t) fail(v, "operation " + std::to_string(index) + " has no \"type\"");
        expect(*t, Type::String, "\"type\"");
        const internal::OpRow* row = internal::findOp(t->string);
        if (!row)
            fail(*t, "unknown operation type \"" + t->string + "\" (" + internal::opNameList() +
                         ")");
        std::set<std::string> allowed{"type", "ramp", "mask", "seed", "amount"};
        for (const internal::FieldDefault& f : row->fields) {
            if (!f.name) break;
            allowed.insert(f.name);
        }
        keys(v, allowed, std::string("a ") + t->string + " operation");
        StyleOp o = makeStyleOp(row->type);
        for (const auto& m : v.members) {
            const std::string& k = m.first;
            const JsonValue& x = m.second;
            if (k == "type" || k == "comment") continue;
            if (k == "ramp")
                o.ramp = ramp(x);
            else if (k == "mask")
                o.mask = mask(x);
            else if (k == "seed")
                o.seed = uint64_t(integer(x, k, 0, 9007199254740992.0));
            else if (const internal::FieldRow* f = internal::findField(k))
                internal::setField(*f, o, f->real ? number(x, k, f->lo, f->hi)
                                                  : double(integer(x, k, f->lo, f->hi)));
        }
        return o;
    }

    Style style(const JsonValue& v) const
    {
        expect(v, Type::Object, "a style");
        keys(v, {"seed", "operations"}, "a style");
        Style s;
        if (auto* x = v.find("seed")) s.seed = uint64_t(integer(*x, "seed", 0, 9007199254740992.0));
        if (auto* x = v.find("operations")) {
            expect(*x, Type::Array, "\"operations\"");
            for (std::size_t i = 0; i < x->items.size(); ++i)
                s.operations.push_back(op(x->items[i], i));
        }
        try {
            validateStyle(s);
        } catch (const Error& e) {
            fail(v, e.what());
        }
        return s;
    }

    RadialDistribution distribution(const JsonValue& v) const
    {
        expect(v, Type::String, "\"distribution\"");
        if (v.string == "uniform") return RadialDistribution::Uniform;
        if (v.string == "gaussian") return RadialDistribution::Gaussian;
        if (v.string == "power") return RadialDistribution::Power;
        fail(v, "unknown distribution \"" + v.string + "\" (uniform, gaussian, power)");
    }

    void groups(const JsonValue& v, StyleDocument& d) const
    {
        expect(v, Type::Array, "\"groups\"");
        std::set<int64_t> ids;
        for (const JsonValue& g : v.items) {
            expect(g, Type::Object, "a group");
            keys(g, {"id", "count", "density", "seed", "poisson", "style"}, "a group");
            HairGroup h;
            h.id = int32_t(d.groups.size());
            if (auto* x = g.find("id")) h.id = int32_t(integer(*x, "id", 0, 2147483647.0));
            if (!ids.insert(h.id).second)
                fail(g.find("id") ? *g.find("id") : g,
                     "group id " + std::to_string(h.id) + " is used twice");
            bool has = false;
            if (auto* x = g.find("count")) {
                h.grow.count = integer(*x, "count", 0, 2147483648.0);
                has = true;
            }
            if (auto* x = g.find("density")) {
                h.grow.density = number(*x, "density", 0.0, 1e15);
                has = true;
            }
            if (auto* x = g.find("seed"))
                h.grow.seed = uint64_t(integer(*x, "seed", 0, 9007199254740992.0));
            else
                h.grow.seed = uint64_t(h.id);
            if (auto* x = g.find("poisson")) h.grow.poisson = boolean(*x, "poisson");
            if (auto* x = g.find("style")) h.style = style(*x);
            d.groups.push_back(h);
            d.groupHasCount.push_back(has ? 1 : 0);
        }
        if (d.groups.empty()) fail(v, "\"groups\" needs at least one group");
    }

    // Keys outside rows, "seed" and the extra keys; a row's value read with its range.
    template <class T, std::size_t K>
    std::set<std::string> optionKeys(const internal::OptionRow<T> (&rows)[K],
                                     std::set<std::string> extra) const
    {
        for (const internal::OptionRow<T>& r : rows) extra.insert(r.name);
        return extra;
    }
    template <class T, std::size_t K>
    bool option(const internal::OptionRow<T> (&rows)[K], const std::string& k, const JsonValue& x,
                T& o) const
    {
        const internal::OptionRow<T>* r = internal::findOption(rows, k);
        if (!r) return false;
        r->set(o, r->integer() ? double(integer(x, k, r->lo, r->hi)) : number(x, k, r->lo, r->hi));
        return true;
    }

    void wisps(const JsonValue& v, WispOptions& w) const
    {
        expect(v, Type::Object, "\"wisps\"");
        keys(v, optionKeys(internal::kWispRows, {"seed", "distribution", "style"}), "\"wisps\"");
        for (const auto& m : v.members) {
            const std::string& k = m.first;
            const JsonValue& x = m.second;
            if (option(internal::kWispRows, k, x, w)) continue;
            if (k == "seed")
                w.seed = uint64_t(integer(x, k, 0, 9007199254740992.0));
            else if (k == "distribution")
                w.distribution = distribution(x);
            else if (k == "style") {
                w.wispStyle = style(x);
                for (std::size_t i = 0; i < w.wispStyle.operations.size(); ++i)
                    if (internal::findOp(w.wispStyle.operations[i].type)->flags & internal::kCuts)
                        fail(x, "the wisp style must not cut (use \"lengthVariation\" for the "
                                "members)");
            }
        }
    }

    void cylinders(const JsonValue& v, CylinderOptions& c) const
    {
        expect(v, Type::Object, "\"cylinders\"");
        keys(v, optionKeys(internal::kCylinderRows, {"seed", "distribution", "levels"}),
             "\"cylinders\"");
        for (const auto& m : v.members) {
            const std::string& k = m.first;
            const JsonValue& x = m.second;
            if (option(internal::kCylinderRows, k, x, c)) continue;
            if (k == "seed")
                c.seed = uint64_t(integer(x, k, 0, 9007199254740992.0));
            else if (k == "distribution")
                c.distribution = distribution(x);
            else if (k == "levels") {
                expect(x, Type::Array, "\"levels\"");
                if (x.items.size() > internal::kMaxCylinderLevels)
                    fail(x, "at most " + std::to_string(internal::kMaxCylinderLevels) + " levels");
                for (const JsonValue& l : x.items) {
                    expect(l, Type::Object, "a level");
                    keys(l, optionKeys(internal::kCylinderLevelRows, {}), "a level");
                    CylinderLevel lv;
                    for (const auto& e : l.members)
                        option(internal::kCylinderLevelRows, e.first, e.second, lv);
                    c.levels.push_back(lv);
                }
            }
        }
    }

private:
    std::string mName;
};

}  // namespace

StyleDocument parseStyleDocument(const std::string& text, const std::string& name,
                                 const ReadLimits& limits)
{
    JsonValue root = internal::parseJson(text, name, limits);
    Reader r(name);
    r.expect(root, Type::Object, "a style file");
    StyleDocument d;
    const bool g = root.find("groups") != nullptr, w = root.find("wisps") != nullptr,
               c = root.find("cylinders") != nullptr;
    const bool s = root.find("operations") != nullptr || root.find("seed") != nullptr;
    if (int(g) + int(w) + int(c) + int(s) > 1)
        r.fail(root, "a style file holds exactly one of a style (\"operations\"), \"groups\", "
                     "\"wisps\" or \"cylinders\"");
    if (g) {
        r.keys(root, {"groups"}, "a groups file");
        d.kind = StyleDocument::Kind::Groups;
        r.groups(*root.find("groups"), d);
    } else if (w) {
        r.keys(root, {"wisps"}, "a wisps file");
        d.kind = StyleDocument::Kind::Wisps;
        r.wisps(*root.find("wisps"), d.wisps);
    } else if (c) {
        r.keys(root, {"cylinders"}, "a cylinders file");
        d.kind = StyleDocument::Kind::Cylinders;
        r.cylinders(*root.find("cylinders"), d.cylinders);
    } else {
        d.kind = StyleDocument::Kind::Style;
        d.style = r.style(root);
    }
    return d;
}

StyleDocument readStyleDocument(const std::string& path, const ReadLimits& limits)
{
    // A regular file of at most maxTextBytes (a style is a few kilobytes; /dev/zero never ends).
    const std::vector<unsigned char> bytes = internal::readFile(path, limits.maxTextBytes);
    return parseStyleDocument(std::string(bytes.begin(), bytes.end()), path, limits);
}

Style parseStyle(const std::string& text, const std::string& name)
{
    StyleDocument d = parseStyleDocument(text, name);
    if (d.kind != StyleDocument::Kind::Style)
        throw Error(ErrorCode::Parse,
                    name + ":1:1: a plain style (\"seed\", \"operations\") was expected");
    return d.style;
}

}  // namespace hairmesh

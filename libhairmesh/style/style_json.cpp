// Style files (docs/styling.md): JSON to Style / HairGroup / WispOptions / CylinderOptions, with
// every error pointing at the line and column of the offending value.
#include "style/json.hpp"

#include <hairmesh/style.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace hairmesh {

StyleOp makeStyleOp(StyleOpType type)
{
    StyleOp op;
    op.type = type;
    switch (type) {
    case StyleOpType::Curl:
        op.radius = 0.1;
        op.frequency = 1.0;
        break;
    case StyleOpType::Wave:
        op.amplitude = 0.3;
        op.frequency = 0.5;
        break;
    case StyleOpType::Frizz:
        op.amplitude = 0.05;
        op.frequency = 4.0;
        break;
    case StyleOpType::Noise:
        op.amplitude = 0.1;
        op.frequency = 0.5;
        break;
    case StyleOpType::Clump: op.tightness = 0.5; break;
    case StyleOpType::Length: op.fraction = 1.0; break;
    case StyleOpType::Twist: op.turns = 1.0; break;
    case StyleOpType::Strays:
        op.fraction = 0.05;
        op.amplitude = 0.5;
        op.frequency = 1.0;
        break;
    }
    return op;
}

namespace {

using internal::JsonValue;
using Type = JsonValue::Type;

class Reader {
public:
    explicit Reader(const std::string& name) : mName(name) {}

    [[noreturn]] void fail(const JsonValue& v, const std::string& msg) const
    {
        throw Error(ErrorCode::Parse, mName + ":" + std::to_string(v.line) + ":" +
                                          std::to_string(v.column) + ": " + msg);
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
        static const std::pair<const char*, StyleOpType> kTypes[] = {
            {"curl", StyleOpType::Curl},   {"wave", StyleOpType::Wave},
            {"frizz", StyleOpType::Frizz}, {"noise", StyleOpType::Noise},
            {"clump", StyleOpType::Clump}, {"length", StyleOpType::Length},
            {"twist", StyleOpType::Twist}, {"strays", StyleOpType::Strays},
        };
        bool found = false;
        StyleOpType type = StyleOpType::Curl;
        for (const auto& k : kTypes)
            if (t->string == k.first) {
                type = k.second;
                found = true;
            }
        if (!found)
            fail(*t, "unknown operation type \"" + t->string +
                         "\" (curl, wave, frizz, noise, clump, length, twist, strays)");
        std::set<std::string> allowed{"type", "amount", "ramp", "mask", "seed"};
        const std::set<std::string> noise{"amplitude", "frequency", "octaves", "lacunarity",
                                          "gain"};
        switch (type) {
        case StyleOpType::Curl: allowed.insert({"radius", "frequency", "variation"}); break;
        case StyleOpType::Wave:
            allowed.insert({"amplitude", "frequency", "variation", "angle", "angleVariation"});
            break;
        case StyleOpType::Frizz: allowed.insert(noise.begin(), noise.end()); break;
        case StyleOpType::Noise:
            allowed.insert(noise.begin(), noise.end());
            allowed.insert("correlation");
            break;
        case StyleOpType::Strays:
            allowed.insert(noise.begin(), noise.end());
            allowed.insert("fraction");
            break;
        case StyleOpType::Clump: allowed.insert({"tightness", "tipSpread", "clumps"}); break;
        case StyleOpType::Twist: allowed.insert({"turns", "clumps"}); break;
        case StyleOpType::Length: allowed.insert({"fraction", "variation"}); break;
        }
        keys(v, allowed, std::string("a ") + t->string + " operation");
        StyleOp o = makeStyleOp(type);
        const double big = 1e12;
        for (const auto& m : v.members) {
            const std::string& k = m.first;
            const JsonValue& x = m.second;
            if (k == "type" || k == "comment") continue;
            if (k == "amount")
                o.amount = number(x, k, 0.0, big);
            else if (k == "ramp")
                o.ramp = ramp(x);
            else if (k == "mask")
                o.mask = mask(x);
            else if (k == "seed")
                o.seed = uint64_t(integer(x, k, 0, 9007199254740992.0));
            else if (k == "radius")
                o.radius = number(x, k, 0.0, big);
            else if (k == "amplitude")
                o.amplitude = number(x, k, 0.0, big);
            else if (k == "frequency")
                o.frequency = number(x, k, 0.0, big);
            else if (k == "variation")
                o.variation = number(x, k, 0.0, 1.0);
            else if (k == "angle")
                o.angle = number(x, k, -big, big);
            else if (k == "angleVariation")
                o.angleVariation = number(x, k, 0.0, 360.0);
            else if (k == "octaves")
                o.octaves = int32_t(integer(x, k, 1, 16));
            else if (k == "lacunarity")
                o.lacunarity = number(x, k, 1e-3, 1e3);
            else if (k == "gain")
                o.gain = number(x, k, 0.0, 1.0);
            else if (k == "correlation")
                o.correlation = number(x, k, 0.0, 1.0);
            else if (k == "tightness")
                o.tightness = number(x, k, 0.0, 1.0);
            else if (k == "tipSpread")
                o.tipSpread = number(x, k, 0.0, 1.0);
            else if (k == "clumps")
                o.clumps = int32_t(integer(x, k, 0, 65536));
            else if (k == "fraction")
                o.fraction = number(x, k, 0.0, 1.0);
            else if (k == "turns")
                o.turns = number(x, k, -big, big);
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

    void wisps(const JsonValue& v, WispOptions& w) const
    {
        expect(v, Type::Object, "\"wisps\"");
        keys(v,
             {"count", "seed", "strandsPerWisp", "radius", "tipRadius", "distribution", "exponent",
              "variation", "variationFrequency", "lengthVariation", "style"},
             "\"wisps\"");
        for (const auto& m : v.members) {
            const std::string& k = m.first;
            const JsonValue& x = m.second;
            if (k == "count")
                w.wispCount = integer(x, k, 0, 2147483648.0);
            else if (k == "seed")
                w.seed = uint64_t(integer(x, k, 0, 9007199254740992.0));
            else if (k == "strandsPerWisp")
                w.strandsPerWisp = int32_t(integer(x, k, 0, 1000000));
            else if (k == "radius")
                w.radius = number(x, k, 0.0, 1e12);
            else if (k == "tipRadius")
                w.tipRadius = number(x, k, 0.0, 1e12);
            else if (k == "distribution")
                w.distribution = distribution(x);
            else if (k == "exponent")
                w.exponent = number(x, k, 1e-6, 100.0);
            else if (k == "variation")
                w.variation = number(x, k, 0.0, 10.0);
            else if (k == "variationFrequency")
                w.variationFrequency = number(x, k, 0.0, 1e12);
            else if (k == "lengthVariation")
                w.lengthVariation = number(x, k, 0.0, 1.0);
            else if (k == "style") {
                w.wispStyle = style(x);
                for (std::size_t i = 0; i < w.wispStyle.operations.size(); ++i)
                    if (w.wispStyle.operations[i].type == StyleOpType::Length)
                        fail(x, "the wisp style must not cut (use \"lengthVariation\" for the "
                                "members)");
            }
        }
    }

    void cylinders(const JsonValue& v, CylinderOptions& c) const
    {
        expect(v, Type::Object, "\"cylinders\"");
        keys(v, {"count", "seed", "radius", "strandsPerLeaf", "distribution", "exponent", "levels"},
             "\"cylinders\"");
        for (const auto& m : v.members) {
            const std::string& k = m.first;
            const JsonValue& x = m.second;
            if (k == "count")
                c.count = integer(x, k, 0, 16777216.0);
            else if (k == "seed")
                c.seed = uint64_t(integer(x, k, 0, 9007199254740992.0));
            else if (k == "radius")
                c.radius = number(x, k, 0.0, 1e12);
            else if (k == "strandsPerLeaf")
                c.strandsPerLeaf = int32_t(integer(x, k, 0, 1000000));
            else if (k == "distribution")
                c.distribution = distribution(x);
            else if (k == "exponent")
                c.exponent = number(x, k, 1e-6, 100.0);
            else if (k == "levels") {
                expect(x, Type::Array, "\"levels\"");
                if (x.items.size() > 8) fail(x, "at most 8 levels");
                for (const JsonValue& l : x.items) {
                    expect(l, Type::Object, "a level");
                    keys(l, {"children", "radiusScale", "spread"}, "a level");
                    CylinderLevel lv;
                    if (auto* y = l.find("children"))
                        lv.children = int32_t(integer(*y, "children", 1, 1024));
                    if (auto* y = l.find("radiusScale"))
                        lv.radiusScale = number(*y, "radiusScale", 0.0, 1.0);
                    if (auto* y = l.find("spread")) lv.spread = number(*y, "spread", 0.0, 1.0);
                    c.levels.push_back(lv);
                }
            }
        }
    }

private:
    std::string mName;
};

}  // namespace

StyleDocument parseStyleDocument(const std::string& text, const std::string& name)
{
    JsonValue root = internal::parseJson(text, name);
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

StyleDocument readStyleDocument(const std::string& path)
{
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Error(ErrorCode::Io, "cannot open the style file " + path);
    std::ostringstream ss;
    ss << f.rdbuf();
    if (f.bad()) throw Error(ErrorCode::Io, "cannot read the style file " + path);
    return parseStyleDocument(ss.str(), path);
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

// SPDX-License-Identifier: Apache-2.0
// The selection, soft-falloff, mirror and keep-out options shared by `hairmesh edit`'s modeling
// operations and `hairmesh info --select` (docs/modeling.md), read from key=value options.
// Functions throw Usage with the key's name; callers add where it was written.
#pragma once

#include "cli/cli.hpp"

#include <hairmesh/modeling.hpp>
#include <hairmesh/scalp.hpp>
#include <hairmesh/select.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace hairmesh {
namespace cli {

using KeyValues = std::map<std::string, std::string>;

// The selection keys: vertices= faces= layer= group= sphere= box= class= grow=.
inline const std::vector<std::string>& selectionKeys()
{
    static const std::vector<std::string> k = {"vertices", "faces", "layer", "group",
                                               "sphere",   "box",   "class", "grow"};
    return k;
}

inline std::vector<std::string> splitList(const std::string& s, char sep = ',')
{
    std::vector<std::string> out;
    std::stringstream in(s);
    std::string part;
    while (std::getline(in, part, sep))
        if (!part.empty()) out.push_back(part);
    return out;
}

inline double parseNumber(const std::string& key, const std::string& s)
{
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v) || errno)
        throw Usage(key + "= expects a number, not '" + s + "'");
    return v;
}

inline int32_t parseInteger(const std::string& key, const std::string& s)
{
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || errno || v < INT32_MIN || v > INT32_MAX)
        throw Usage(key + "= expects an integer, not '" + s + "'");
    return int32_t(v);
}

// n comma-separated numbers.
inline std::vector<double> parseNumbers(const std::string& key, const std::string& s, std::size_t n,
                                        const char* form)
{
    std::vector<double> v;
    for (const auto& p : splitList(s))
        v.push_back(parseNumber(key, p));
    if (v.size() != n) throw Usage(key + "= expects " + form + ", not '" + s + "'");
    return v;
}

inline Vec3 parseVec3(const std::string& key, const std::string& s)
{
    const auto v = parseNumbers(key, s, 3, "X,Y,Z");
    return {v[0], v[1], v[2]};
}

// A face: an id, BUNDLE:LAYER or BUNDLE:tip.
inline int32_t parseFace(const HairMesh& m, const std::string& key, const std::string& s)
{
    const auto colon = s.find(':');
    if (colon == std::string::npos) return parseInteger(key, s);
    const int32_t b = parseInteger(key, s.substr(0, colon));
    if (b < 0 || std::size_t(b) >= m.bundleCount())
        throw Error(ErrorCode::InvalidArgument, "bundle " + std::to_string(b) +
                                                    " does not exist (the mesh has " +
                                                    std::to_string(m.bundleCount()) + " bundles)");
    const std::string l = s.substr(colon + 1);
    return m.faceId(b, l == "tip" ? m.bundleTip(b) : parseInteger(key, l));
}

inline std::vector<int32_t> parseFaces(const HairMesh& m, const std::string& key,
                                       const std::string& s)
{
    if (s == "all") return m.tipFaces();
    std::vector<int32_t> out;
    for (const auto& p : splitList(s))
        out.push_back(parseFace(m, key, p));
    return out;
}

inline bool hasSelection(const KeyValues& kv)
{
    for (const auto& k : selectionKeys())
        if (kv.count(k) && k != "grow") return true;
    return false;
}

// The query of the keys other than vertices=/faces=/grow= (which the callers apply).
inline SelectQuery parseQuery(const KeyValues& kv, bool faces)
{
    SelectQuery q;
    if (kv.count("layer")) {
        std::vector<int32_t> l;
        for (const auto& s : splitList(kv.at("layer")))
            l.push_back(parseInteger("layer", s));
        q.layers = l;
    }
    if (kv.count("group")) q.groups = splitList(kv.at("group"));
    if (kv.count("sphere")) {
        const auto v = parseNumbers("sphere", kv.at("sphere"), 4, "X,Y,Z,R");
        q.sphere = SelectSphere{Vec3(v[0], v[1], v[2]), v[3]};
    }
    if (kv.count("box")) {
        const auto v = parseNumbers("box", kv.at("box"), 6, "X0,Y0,Z0,X1,Y1,Z1");
        q.box = SelectBox{Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5])};
    }
    if (kv.count("class"))
        for (const auto& c : splitList(kv.at("class"))) {
            if (c == "root")
                q.classes |= SelectRoot;
            else if (c == "tip")
                q.classes |= SelectTip;
            else if (c == "external" && !faces)
                q.classes |= SelectExternal;
            else if (c == "internal" && !faces)
                q.classes |= SelectInternal;
            else
                throw Usage(std::string("class= must be ") +
                            (faces ? "root or tip for faces" : "root, external, internal or tip") +
                            ", not '" + c + "'");
        }
    return q;
}

inline std::vector<int32_t> intersect(const std::vector<int32_t>& a, const std::vector<int32_t>& b)
{
    std::vector<int32_t> out;
    std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
    return out;
}

// Vertices: the ids given (items and vertices=), the corners of faces=, and the criteria, all
// intersected, then grown (grow=N) or shrunk (grow=-N).
inline std::vector<int32_t> selectedVertices(const HairMesh& m, const KeyValues& kv,
                                             const std::vector<std::string>& items = {})
{
    SelectQuery q = parseQuery(kv, false);
    std::vector<std::string> ids = items;
    if (kv.count("vertices"))
        for (const auto& s : splitList(kv.at("vertices")))
            ids.push_back(s);
    if (!ids.empty()) {
        std::vector<int32_t> v;
        for (const auto& s : ids)
            v.push_back(parseInteger("vertices", s));
        q.ids = v;
    }
    std::vector<int32_t> out = selectVertices(m, q);
    if (kv.count("faces")) {
        const auto f = parseFaces(m, "faces", kv.at("faces"));
        out = intersect(out, faceVertices(m, {f.data(), f.size()}));
    }
    if (kv.count("grow")) {
        const int32_t g = parseInteger("grow", kv.at("grow"));
        out = growVertexSelection(m, {out.data(), out.size()}, g);
    }
    return out;
}

// Faces: faces= (ids, BUNDLE:LAYER, BUNDLE:tip, all = the tip faces) and the criteria.
inline std::vector<int32_t> selectedFaces(const HairMesh& m, const KeyValues& kv,
                                          const std::vector<std::string>& items = {})
{
    if (kv.count("vertices")) throw Usage("vertices= selects vertices, not faces (use faces=)");
    SelectQuery q = parseQuery(kv, true);
    std::vector<int32_t> ids;
    for (const auto& s : items) {
        const auto f = parseFaces(m, "faces", s);
        ids.insert(ids.end(), f.begin(), f.end());
    }
    if (kv.count("faces")) {
        const auto f = parseFaces(m, "faces", kv.at("faces"));
        ids.insert(ids.end(), f.begin(), f.end());
    }
    if (!items.empty() || kv.count("faces")) q.ids = ids;
    std::vector<int32_t> out = selectFaces(m, q);
    if (kv.count("grow")) {
        const int32_t g = parseInteger("grow", kv.at("grow"));
        out = growFaceSelection(m, {out.data(), out.size()}, g);
    }
    return out;
}

// radius= falloff= affect-root= mirror= keep-out= margin= relax= tolerance=
inline const std::vector<std::string>& transformKeys()
{
    static const std::vector<std::string> k = {"radius",   "falloff", "affect-root", "mirror",
                                               "keep-out", "margin",  "relax",       "tolerance"};
    return k;
}

inline bool parseYesNo(const KeyValues& kv, const std::string& key, bool def)
{
    if (!kv.count(key)) return def;
    const std::string& v = kv.at(key);
    if (v == "yes") return true;
    if (v == "no") return false;
    throw Usage(key + "= must be yes or no, not '" + v + "'");
}

inline Falloff parseFalloff(const std::string& s)
{
    if (s == "smooth") return Falloff::Smooth;
    if (s == "blender") return Falloff::Blender;
    if (s == "linear") return Falloff::Linear;
    if (s == "sharp") return Falloff::Sharp;
    if (s == "constant") return Falloff::Constant;
    throw Usage("falloff= must be smooth, blender, linear, sharp or constant, not '" + s + "'");
}

// mirror=x|y|z (the plane through the origin across that axis) or PX,PY,PZ,NX,NY,NZ.
inline Plane parsePlane(const std::string& s)
{
    if (s == "x") return {Vec3(0.0), Vec3(1, 0, 0)};
    if (s == "y") return {Vec3(0.0), Vec3(0, 1, 0)};
    if (s == "z") return {Vec3(0.0), Vec3(0, 0, 1)};
    const auto v = parseNumbers("mirror", s, 6, "x, y, z or PX,PY,PZ,NX,NY,NZ");
    return {Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5])};
}

// keep-out=sphere:X,Y,Z,R (the volume module's signed distance will plug in here).
inline KeepOutOptions parseKeepOut(const KeyValues& kv)
{
    const std::string& s = kv.at("keep-out");
    if (s.rfind("sphere:", 0) != 0)
        throw Usage("keep-out= expects sphere:X,Y,Z,R, not '" + s + "'");
    const auto v = parseNumbers("keep-out", s.substr(7), 4, "sphere:X,Y,Z,R");
    if (!(v[3] > 0)) throw Usage("keep-out= needs a sphere radius > 0");
    KeepOutOptions o;
    const Vec3 c(v[0], v[1], v[2]);
    const double r = v[3];
    o.sdf.distance = [c, r](const Vec3& p) { return glm::length(p - c) - r; };
    o.margin = kv.count("margin") ? parseNumber("margin", kv.at("margin")) : 0.0;
    o.tolerance = std::max(1e-9, 1e-6 * r);
    return o;
}

inline TransformOptions parseTransformOptions(const KeyValues& kv)
{
    TransformOptions o;
    if (kv.count("radius")) o.soft.radius = parseNumber("radius", kv.at("radius"));
    if (o.soft.radius < 0) throw Usage("radius= must be >= 0");
    if (kv.count("falloff")) o.soft.curve = parseFalloff(kv.at("falloff"));
    o.soft.affectRoot = parseYesNo(kv, "affect-root", false);
    o.soft.connected = parseYesNo(kv, "connected", false);
    if (kv.count("mirror")) o.mirror = parsePlane(kv.at("mirror"));
    if (kv.count("keep-out"))
        o.keepOut = parseKeepOut(kv);
    else if (kv.count("margin"))
        throw Usage("margin= needs keep-out=");
    o.relax = parseYesNo(kv, "relax", true);
    if (kv.count("tolerance")) o.solve.tolerance = parseNumber("tolerance", kv.at("tolerance"));
    return o;
}

} // namespace cli
} // namespace hairmesh

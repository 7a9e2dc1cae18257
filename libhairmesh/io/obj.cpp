// SPDX-License-Identifier: Apache-2.0
// Scalp OBJ reader: positions and polygon faces; groups select the scalp region.
#include "io/atomic_file.hpp"
#include "io/obj_parser.hpp"
#include "util/error.hpp"

#include <hairmesh/io.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

namespace hairmesh {

namespace {

using internal::ObjParser;

constexpr std::size_t kMaxObjBytes = std::size_t(4) << 30;  // 4 GiB
constexpr std::size_t kMaxFaceCorners = 65536;


// The root layer of the kept faces, with the caller's units and the groups of those faces
// (renumbered to the groups some kept face is in).
HairMesh scalpMesh(const std::vector<Vec3>& positions, const std::vector<int32_t>& faceSizes,
                   const std::vector<int32_t>& faceIndices,
                   const std::vector<std::string>& groupNames, std::vector<int32_t> faceGroups,
                   const std::string& name, const ObjOptions& opt)
{
    try {
        HairMesh mesh = HairMesh::fromPolygons({positions.data(), positions.size()},
                                               {faceSizes.data(), faceSizes.size()},
                                               {faceIndices.data(), faceIndices.size()});
        mesh.setUnits(opt.units);
        // Only the groups some kept face is in.
        std::vector<int32_t> renumber(groupNames.size(), -1);
        std::vector<std::string> kept;
        for (int32_t& g : faceGroups) {
            if (g < 0) continue;
            if (renumber[g] < 0) {
                renumber[g] = int32_t(kept.size());
                kept.push_back(groupNames[g]);
            }
            g = renumber[g];
        }
        if (!kept.empty()) mesh.setGroups(std::move(kept), std::move(faceGroups));
        return mesh;
    } catch (const Error& e) {
        // The file's content is at fault: a parse error to the caller.
        bool content = e.code() == ErrorCode::InvalidArgument || e.code() == ErrorCode::InvalidMesh;
        throw Error(content ? ErrorCode::Parse : e.code(), name + ": " + e.what());
    }
}

} // namespace

HairMesh parseObj(const std::string& text, const std::string& name, const ObjOptions& opt,
                  const ReadLimits& limits)
{
    ObjParser P{name};
    if (text.size() > limits.maxFileBytes)
        internal::throwError(ErrorCode::Parse, name, ": the text is ", text.size(),
                             " bytes, more than the limit of ", limits.maxFileBytes);
    const uint64_t maxVertices = std::min<uint64_t>(limits.maxVertices, INT32_MAX);
    std::vector<Vec3> positions;
    std::vector<int32_t> faceSizes, faceIndices;
    std::vector<std::size_t> faceLines;
    std::vector<std::string> current{"default"};
    auto wanted = [&]() {
        if (opt.groups.empty()) return true;
        for (const auto& g : current)
            for (const auto& w : opt.groups)
                if (g == w) return true;
        return false;
    };
    bool active = wanted();
    // The group each kept face is in (its first 'g'/'o' name; -1 before any), kept on the
    // root faces of the mesh.
    std::vector<std::string> groupNames;
    std::vector<int32_t> faceGroups;
    int32_t currentGroup = -1;

    std::size_t pos = 0;
    std::string joined;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string::npos) end = text.size();
        std::string_view ln(text.data() + pos, end - pos);
        ++P.line;
        const std::size_t startLine = P.line;
        pos = end + 1;
        // Backslash continuation joins physical lines.
        if (!ln.empty() && (ln.back() == '\\' ||
                            (ln.size() > 1 && ln.back() == '\r' && ln[ln.size() - 2] == '\\'))) {
            joined.assign(ln.data(), ln.size());
            while (!joined.empty() && (joined.back() == '\\' || joined.back() == '\r')) {
                if (joined.back() == '\\') joined.back() = ' ';
                else { joined.pop_back(); continue; }
                if (pos >= text.size()) break;
                std::size_t e2 = text.find('\n', pos);
                if (e2 == std::string::npos) e2 = text.size();
                joined.append(text, pos, e2 - pos);
                pos = e2 + 1;
                ++P.line;
            }
            ln = joined;
        }
        std::size_t hash = ln.find('#');
        if (hash != std::string_view::npos) ln = ln.substr(0, hash);
        std::string_view rest = ln;
        std::string_view kw = ObjParser::token(rest);
        if (kw.empty()) continue;
        const std::size_t saveLine = P.line;
        P.line = startLine;
        if (kw == "v") {
            if (positions.size() >= maxVertices)
                P.fail("more vertices than the limit of ", maxVertices);
            Vec3 p;
            p.x = P.number(ObjParser::token(rest), "x coordinate");
            p.y = P.number(ObjParser::token(rest), "y coordinate");
            p.z = P.number(ObjParser::token(rest), "z coordinate");
            positions.push_back(p);
        } else if (kw == "f") {
            int32_t count = 0;
            std::size_t first = faceIndices.size();
            for (std::string_view t = ObjParser::token(rest); !t.empty();
                 t = ObjParser::token(rest)) {
                std::string_view idx = t.substr(0, t.find('/'));
                long long v = 0;
                auto r = std::from_chars(idx.data(), idx.data() + idx.size(), v);
                if (idx.empty() || r.ec != std::errc() || r.ptr != idx.data() + idx.size())
                    P.fail("'", std::string(t), "' is not a vertex index");
                if (v == 0) P.fail("vertex index 0 is invalid (OBJ indices start at 1)");
                long long resolved =
                    v > 0 ? v - 1 : (long long)positions.size() + v; // negative: relative
                if (v < 0 && resolved < 0)
                    P.fail("relative index ", v, " points before the first vertex (",
                           positions.size(), " defined so far)");
                if (resolved >= INT32_MAX) P.fail("vertex index ", v, " is out of range");
                if (++count > int32_t(kMaxFaceCorners))
                    P.fail("a face with more than 65536 corners");
                if (active && faceIndices.size() >= limits.maxCorners)
                    P.fail("more corners than the limit of ", limits.maxCorners);
                if (active) faceIndices.push_back(int32_t(resolved));
            }
            if (count < 3) P.fail("a face needs at least 3 vertices, this one has ", count);
            if (active && faceSizes.size() >= limits.maxFaces)
                P.fail("more faces than the limit of ", limits.maxFaces);
            if (active) {
                faceSizes.push_back(count);
                faceLines.push_back(P.line);
                faceGroups.push_back(currentGroup);
            }
            (void)first;
        } else if (kw == "g" || kw == "o") {
            current.clear();
            for (std::string_view t = ObjParser::token(rest); !t.empty();
                 t = ObjParser::token(rest))
                current.emplace_back(t);
            if (current.empty()) current.push_back("default");
            active = wanted();
            currentGroup = -1;
            if (kw == "g" && !(current.size() == 1 && current[0] == "default")) {
                const auto at = std::find(groupNames.begin(), groupNames.end(), current[0]);
                currentGroup = int32_t(at - groupNames.begin());
                if (at == groupNames.end()) groupNames.push_back(current[0]);
            }
        }
        // Other statements (vt, vn, s, usemtl, mtllib, l, ...) carry nothing for a scalp.
        P.line = saveLine;
    }
    // Positive indices may name vertices defined later; check them now against the total.
    std::size_t k = 0;
    for (std::size_t f = 0; f < faceSizes.size(); ++f)
        for (int32_t c = 0; c < faceSizes[f]; ++c, ++k)
            if (std::size_t(faceIndices[k]) >= positions.size()) {
                P.line = faceLines[f];
                P.fail("vertex index ", faceIndices[k] + 1, " is out of range (the file has ",
                       positions.size(), " vertices)");
            }
    if (faceSizes.empty()) {
        std::string g;
        for (const auto& s : opt.groups) g += (g.empty() ? "" : ", ") + s;
        throw Error(ErrorCode::Parse,
                    name + ": no faces" + (g.empty() ? std::string() : " in groups " + g));
    }
    return scalpMesh(positions, faceSizes, faceIndices, groupNames, faceGroups, name, opt);
}

std::string readTextFile(const std::string& path, std::size_t maxBytes)
{
    const std::vector<unsigned char> bytes = internal::readFile(path, maxBytes);
    return std::string(bytes.begin(), bytes.end());
}

HairMesh readObj(const std::string& path, const ObjOptions& opt, const ReadLimits& limits)
{
    auto bytes = internal::readFile(path, limits.maxFileBytes);
    std::string text(bytes.begin(), bytes.end());
    bytes.clear();
    bytes.shrink_to_fit();
    return parseObj(text, path, opt, limits);
}

} // namespace hairmesh

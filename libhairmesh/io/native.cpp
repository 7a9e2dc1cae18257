// The native hair-mesh format; specified in docs/native-format.md (keep the two in step).
#include "io/atomic_file.hpp"
#include "core/mesh_data.hpp"

#include <hairmesh/io.hpp>

#include <cstring>

namespace hairmesh {

namespace {

static_assert(sizeof(Vec3) == 24, "positions are stored as three doubles");
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#  error "the native format is little-endian; add byte swapping for this platform"
#endif

constexpr char kMagic[8] = {'H', 'M', 'E', 'S', 'H', '\0', '\r', '\n'};
constexpr uint32_t kVersionMajor = 1;
constexpr uint32_t kVersionMinor = 0;
constexpr uint32_t kHeaderSize = 64;

uint32_t crc32(const unsigned char* p, std::size_t n, uint32_t crc = 0)
{
    static uint32_t table[256];
    static bool init = [] {
        for (uint32_t i = 0; i < 256; ++i) {
            uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            table[i] = c;
        }
        return true;
    }();
    (void)init;
    crc = ~crc;
    for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 0xFF] ^ (crc >> 8);
    return ~crc;
}

template <typename T>
void putArray(std::vector<unsigned char>& out, const std::vector<T>& v)
{
    if (v.empty()) return;
    const unsigned char* p = reinterpret_cast<const unsigned char*>(v.data());
    out.insert(out.end(), p, p + v.size() * sizeof(T));
}
template <typename T>
T get(const unsigned char* p)
{
    T v;
    std::memcpy(&v, p, sizeof(T));
    return v;
}

} // namespace

std::vector<unsigned char> encodeMesh(const HairMesh& mesh)
{
    const internal::MeshData& m = internal::meshData(mesh);
    const uint64_t V = m.positions.size(), B = m.arity.size(), C = m.corners.size();
    const uint64_t payload = V * 24 + V * 4 + B * 8 + C * 4;
    unsigned char h[kHeaderSize] = {};
    std::memcpy(h, kMagic, 8);
    std::memcpy(h + 8, &kVersionMajor, 4);
    std::memcpy(h + 12, &kVersionMinor, 4);
    std::memcpy(h + 20, &kHeaderSize, 4);  // flags (16..19) stay 0
    std::memcpy(h + 24, &V, 8);
    std::memcpy(h + 32, &B, 8);
    std::memcpy(h + 40, &C, 8);
    std::memcpy(h + 48, &payload, 8);       // 56: payload CRC, 60: header CRC, filled below
    std::vector<unsigned char> out(h, h + kHeaderSize);
    out.reserve(kHeaderSize + payload);
    putArray(out, m.positions);
    putArray(out, m.parent);
    putArray(out, m.arity);
    putArray(out, m.tip);
    putArray(out, m.corners);
    uint32_t pcrc = crc32(out.data() + kHeaderSize, out.size() - kHeaderSize);
    std::memcpy(out.data() + 56, &pcrc, 4);
    uint32_t hcrc = crc32(out.data(), 60);
    std::memcpy(out.data() + 60, &hcrc, 4);
    return out;
}

HairMesh decodeMesh(const unsigned char* d, std::size_t size, const std::string& name)
{
    auto fail = [&](const std::string& what) -> void { throw Error(ErrorCode::Parse, name + ": " + what); };
    if (size < kHeaderSize) fail("truncated header (" + std::to_string(size) + " of 64 bytes)");
    if (std::memcmp(d, kMagic, 8) != 0) fail("not a hair-mesh file (bad signature at byte 0)");
    uint32_t major = get<uint32_t>(d + 8), minor = get<uint32_t>(d + 12);
    if (major != kVersionMajor) fail("format version " + std::to_string(major) + "." + std::to_string(minor) + " is not supported (this reader reads 1.x)");
    uint32_t hcrc = get<uint32_t>(d + 60);
    if (crc32(d, 60) != hcrc) fail("header checksum mismatch (bytes 0-59 are damaged)");
    uint32_t headerSize = get<uint32_t>(d + 20);
    if (headerSize < kHeaderSize || headerSize > size) fail("header size " + std::to_string(headerSize) + " is invalid");
    const uint64_t V = get<uint64_t>(d + 24), B = get<uint64_t>(d + 32), C = get<uint64_t>(d + 40);
    const uint64_t payload = get<uint64_t>(d + 48);
    // Check the counts against the file's size before allocating anything.
    const uint64_t avail = size - headerSize;
    if (V > avail / 28 || B > avail / 8 || C > avail / 4) fail("counts exceed the file's size (truncated or corrupt)");
    const uint64_t expect = V * 24 + V * 4 + B * 8 + C * 4;
    if (payload != expect) fail("payload size " + std::to_string(payload) + " does not match the counts (" + std::to_string(expect) + ")");
    if (avail < payload) fail("truncated: " + std::to_string(avail) + " of " + std::to_string(payload) + " payload bytes");
    if (avail > payload) fail(std::to_string(avail - payload) + " unexpected bytes after the payload");
    if (V > uint64_t(INT32_MAX) || C > uint64_t(INT32_MAX) * 4) fail("too many vertices or corners");
    const unsigned char* p = d + headerSize;
    if (crc32(p, payload) != get<uint32_t>(d + 56)) fail("payload checksum mismatch (the data is damaged)");

    MeshDescriptor desc;
    desc.positions.resize(V);
    desc.parents.resize(V);
    desc.bundleArity.resize(B);
    desc.bundleTip.resize(B);
    desc.corners.resize(C);
    auto take = [&](void* dst, std::size_t n) { if (n) std::memcpy(dst, p, n); p += n; };
    take(desc.positions.data(), V * 24);
    take(desc.parents.data(), V * 4);
    take(desc.bundleArity.data(), B * 4);
    take(desc.bundleTip.data(), B * 4);
    take(desc.corners.data(), C * 4);
    try {
        return HairMesh::fromDescriptor(desc);
    } catch (const Error& e) {
        throw Error(ErrorCode::Parse, name + ": " + e.what());
    }
}

HairMesh loadMesh(const std::string& path)
{
    auto bytes = internal::readFile(path, std::size_t(1) << 40);
    return decodeMesh(bytes.data(), bytes.size(), path);
}

void saveMesh(const HairMesh& mesh, const std::string& path)
{
    auto errors = mesh.validate();
    if (!errors.empty()) throw Error(ErrorCode::InvalidMesh, path + ": refusing to save an invalid mesh: " + errors[0]);
    auto bytes = encodeMesh(mesh);
    internal::AtomicFile f(path);
    f.write(bytes.data(), bytes.size());
    f.commit();
}

} // namespace hairmesh

// SPDX-License-Identifier: Apache-2.0
// The exporter registry: loading plugins with dlopen, checking their descriptors, choosing one by
// id or extension, and calling it with plain data views of the strands and mesh.
#include "plugin/plugin_internal.hpp"
#include "util/error.hpp"

#include <hairmesh/geometry.hpp>
#include <hairmesh/version.h>

#include <dirent.h>
#include <dlfcn.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <cstdlib>
#include <cstring>

namespace hairmesh {

namespace internal {

namespace {
// Loaded libraries by dlopen handle. The lock also orders init, shutdown and dlclose.
std::recursive_mutex gLibraryMutex;
std::map<void*, std::weak_ptr<Library>>& libraries()
{
    static auto* m = new std::map<void*, std::weak_ptr<Library>>();
    return *m;
}
} // namespace

Library::~Library()
{
    std::lock_guard<std::recursive_mutex> lock(gLibraryMutex);
    if (initialised && desc && desc->shutdown) desc->shutdown();
    auto it = libraries().find(handle);
    if (it != libraries().end() && it->second.expired()) libraries().erase(it);
    ::dlclose(handle);
}

std::string checkDescriptor(const HMPluginDescriptor* d)
{
    if (!d) return "the entry function returned no descriptor";
    // byteSize is the first field of every version, so reading it is safe.
    if (d->byteSize < sizeof(HMPluginDescriptor))
        return "descriptor size mismatch: the plugin's descriptor is " +
               std::to_string(d->byteSize) + " bytes, this library needs " +
               std::to_string(sizeof(HMPluginDescriptor)) +
               " (rebuild it against this hairmesh_plugin.h)";
    if (d->byteSize > 65536)
        return "descriptor size " + std::to_string(d->byteSize) + " is not plausible";
    if (d->abiVersion != HM_PLUGIN_ABI_VERSION)
        return "ABI version mismatch: the plugin was built for plugin ABI " +
               std::to_string(d->abiVersion) + ", this library provides ABI " +
               std::to_string(HM_PLUGIN_ABI_VERSION);
    if (!d->id || !*d->id) return "the descriptor has no id";
    std::size_t n = std::strlen(d->id);
    if (n > 64) return "the id is longer than 64 characters";
    for (std::size_t i = 0; i < n; ++i) {
        char c = d->id[i];
        if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-'))
            return std::string("the id '") + d->id + "' has a character outside [a-z0-9._-]";
    }
    if (!d->exportFile) return std::string("plugin '") + d->id + "' has no exportFile callback";
    if (!(d->flags & (HM_PLUGIN_FLAG_NEEDS_STRANDS | HM_PLUGIN_FLAG_NEEDS_MESH)))
        return std::string("plugin '") + d->id + "' declares neither NEEDS_STRANDS nor NEEDS_MESH";
    if (!d->extensions || !d->extensions[0])
        return std::string("plugin '") + d->id + "' lists no file extension";
    for (int i = 0; d->extensions[i]; ++i) {
        if (i >= 64) return std::string("plugin '") + d->id + "' lists more than 64 extensions";
        const char* e = d->extensions[i];
        if (e[0] != '.' || std::strlen(e) < 2 || std::strlen(e) > 32)
            return std::string("plugin '") + d->id + "': extension '" + e +
                   "' must start with a dot";
        for (const char* p = e; *p; ++p)
            if (std::isupper(static_cast<unsigned char>(*p)))
                return std::string("plugin '") + d->id + "': extension '" + e +
                       "' must be lower case";
    }
    return {};
}

} // namespace internal

namespace {

using internal::Plugin;

std::shared_ptr<Plugin> makePlugin(const HMPluginDescriptor* d,
                                   std::shared_ptr<internal::Library> library,
                                   const std::string& path)
{
    auto p = std::make_shared<Plugin>();
    p->desc = d;
    p->info.id = d->id;
    p->info.name = d->name ? d->name : d->id;
    p->info.path = path;
    for (int i = 0; d->extensions[i]; ++i)
        p->info.extensions.push_back(d->extensions[i]);
    p->info.optionHelp = d->optionHelp ? d->optionHelp : "";
    p->info.flags = d->flags;
    p->info.builtIn = !library;
    p->library = std::move(library);
    return p;
}

std::string lower(std::string s)
{
    for (char& c : s)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

bool isDirectory(const std::string& p)
{
    struct stat st;
    return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// Loads are serialised so that the duplicate check and the registration are one step.
std::mutex gLoadMutex;

} // namespace

const PluginInfo& PluginRef::info() const
{
    if (!mPlugin) throw Error(ErrorCode::InvalidArgument, "empty plugin reference");
    return mPlugin->info;
}

PluginRegistry::PluginRegistry()
{
    add(makePlugin(internal::hairExporter(), nullptr, ""));
    add(makePlugin(internal::nativeExporter(), nullptr, ""));
}

PluginRegistry::~PluginRegistry() = default;

void PluginRegistry::add(std::shared_ptr<Plugin> p)
{
    std::lock_guard<std::mutex> lock(mMutex);
    mPlugins.push_back(std::move(p));
}

PluginRegistry& PluginRegistry::global()
{
    static PluginRegistry* registry = [] {
        // Never destroyed: plugins stay mapped until exit, so no static destructor in the host
        // can call into an unloaded library.
        auto* r = new PluginRegistry();
        r->mDefaultRejections = r->loadDefaultFolders();
        return r;
    }();
    return *registry;
}

const std::vector<std::string>& PluginRegistry::defaultRejections() const
{
    return mDefaultRejections;
}

PluginRef PluginRegistry::load(const std::string& path)
{
    std::lock_guard<std::mutex> loadLock(gLoadMutex);
    auto fail = [&](const std::string& why) -> PluginRef {
        throw Error(ErrorCode::InvalidOperation, "plugin " + path + ": " + why);
    };
    std::lock_guard<std::recursive_mutex> libraryLock(internal::gLibraryMutex);
    dlerror();
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* e = dlerror();
        throw Error(ErrorCode::Io,
                    "plugin " + path + ": cannot load it: " + (e ? e : "unknown dlopen error"));
    }
    // The same file loaded before (here or by another registry) shares its library and init.
    std::shared_ptr<internal::Library> library;
    auto known = internal::libraries().find(handle);
    if (known != internal::libraries().end()) library = known->second.lock();
    if (library) {
        ::dlclose(handle); // the reference this dlopen added
    } else {
        library = std::make_shared<internal::Library>();
        library->handle = handle;
        void* sym = ::dlsym(handle, HM_PLUGIN_ENTRY_SYMBOL);
        if (!sym)
            return fail("not a hairmesh plugin: it does not export the entry "
                        "symbol " HM_PLUGIN_ENTRY_SYMBOL);
        HMPluginEntryFunction entry;
        static_assert(sizeof(entry) == sizeof(sym), "function and data pointers differ in size");
        std::memcpy(&entry, &sym, sizeof(sym));
        library->desc = entry();
        std::string why = internal::checkDescriptor(library->desc);
        if (!why.empty()) return fail(why);
    }
    const HMPluginDescriptor* d = library->desc;
    {
        std::lock_guard<std::mutex> lock(mMutex);
        for (auto& p : mPlugins)
            if (p->info.id == d->id)
                return fail(
                    std::string("duplicate plugin id '") + d->id + "': already registered by " +
                    (p->info.builtIn ? std::string("the library (built-in)") : p->info.path));
    }
    if (!library->initialised) {
        if (d->init) {
            HMPluginHost host{sizeof(HMPluginHost), HM_PLUGIN_ABI_VERSION,
                              uint32_t(HM_VERSION_NUMBER)};
            char message[512] = {};
            int rc = d->init(&host, message, sizeof(message));
            message[sizeof(message) - 1] = '\0';
            if (rc != 0)
                return fail(std::string("init of plugin '") + d->id + "' failed (code " +
                            std::to_string(rc) + ")" +
                            (message[0] ? std::string(": ") + message : std::string()));
        }
        library->initialised = true;
        internal::libraries()[handle] = library;
    }
    auto p = makePlugin(d, std::move(library), path);
    add(p);
    return PluginRef(p);
}

std::vector<std::string> PluginRegistry::loadDirectory(const std::string& folder)
{
    std::vector<std::string> rejected, files;
    DIR* dir = ::opendir(folder.c_str());
    if (!dir)
        throw Error(ErrorCode::Io,
                    "plugin folder " + folder + ": cannot open it: " + std::strerror(errno));
    while (dirent* e = ::readdir(dir)) {
        std::string n = e->d_name;
        if (n.size() > 3 && n.compare(n.size() - 3, 3, ".so") == 0)
            files.push_back(folder + "/" + n);
    }
    ::closedir(dir);
    std::sort(files.begin(), files.end());
    for (auto& f : files) {
        try {
            load(f);
        } catch (const Error& e) {
            rejected.push_back(e.what());
        }
    }
    return rejected;
}

std::vector<std::string> PluginRegistry::loadDefaultFolders()
{
    std::vector<std::string> entries, rejected;
    if (const char* env = std::getenv("HAIRMESH_PLUGIN_PATH")) {
        std::string s = env;
        std::size_t start = 0;
        while (start <= s.size()) {
            std::size_t end = s.find(':', start);
            if (end == std::string::npos) end = s.size();
            if (end > start) entries.push_back(s.substr(start, end - start));
            start = end + 1;
        }
    }
    entries.push_back(pluginFolder());
    std::vector<std::string> seen;
    for (auto& e : entries) {
        if (std::find(seen.begin(), seen.end(), e) != seen.end()) continue;
        seen.push_back(e);
        try {
            if (isDirectory(e)) {
                auto r = loadDirectory(e);
                rejected.insert(rejected.end(), r.begin(), r.end());
            } else if (e.size() > 3 && e.compare(e.size() - 3, 3, ".so") == 0) {
                load(e); // a file named directly
            }
            // A folder that does not exist is not an error: the install may have none.
        } catch (const Error& err) {
            rejected.push_back(err.what());
        }
    }
    return rejected;
}

std::vector<PluginRef> PluginRegistry::plugins() const
{
    std::lock_guard<std::mutex> lock(mMutex);
    std::vector<PluginRef> out;
    for (auto& p : mPlugins)
        out.emplace_back(p);
    return out;
}

PluginRef PluginRegistry::find(const std::string& id) const
{
    std::lock_guard<std::mutex> lock(mMutex);
    for (auto& p : mPlugins)
        if (p->info.id == id) return PluginRef(p);
    return {};
}

PluginRef PluginRegistry::findByExtension(const std::string& path) const
{
    std::string l = lower(path);
    std::lock_guard<std::mutex> lock(mMutex);
    std::shared_ptr<Plugin> best;
    std::size_t bestLength = 0;
    // The longest matching extension wins; among equals, the first registered.
    for (auto& p : mPlugins)
        for (auto& e : p->info.extensions)
            if (l.size() > e.size() && l.compare(l.size() - e.size(), e.size(), e) == 0 &&
                e.size() > bestLength) {
                best = p;
                bestLength = e.size();
            }
    return PluginRef(best);
}

bool PluginRegistry::unregister(const std::string& id)
{
    std::shared_ptr<Plugin> victim; // released after the lock, so shutdown never runs under it
    std::lock_guard<std::mutex> loadLock(gLoadMutex);
    {
        std::lock_guard<std::mutex> lock(mMutex);
        for (auto it = mPlugins.begin(); it != mPlugins.end(); ++it)
            if ((*it)->info.id == id) {
                victim = *it;
                mPlugins.erase(it);
                break;
            }
    }
    return bool(victim);
}

void PluginRegistry::exportFile(const std::string& path, const Strands* strands,
                                const HairMesh* mesh, const ExportOptions& options) const
{
    PluginRef p;
    if (!options.pluginId.empty()) {
        p = find(options.pluginId);
        if (!p) {
            std::string known;
            for (auto& r : plugins())
                known += (known.empty() ? "" : ", ") + r.info().id;
            throw Error(ErrorCode::InvalidArgument,
                        "no exporter with id '" + options.pluginId + "' (known: " + known + ")");
        }
    } else {
        p = findByExtension(path);
        if (!p) {
            std::string known;
            for (auto& r : plugins())
                for (auto& e : r.info().extensions)
                    known += (known.empty() ? "" : " ") + e;
            throw Error(ErrorCode::InvalidArgument,
                        path + ": no exporter handles this extension (known: " + known + ")");
        }
    }
    hairmesh::exportFile(p, path, strands, mesh, options);
}

namespace {

void checkStrands(const Strands& s)
{
    const std::size_t N = s.strandCount(), P = s.pointCount();
    if (s.offsets.empty() || s.offsets[0] != 0 || s.points.size() % 3 != 0 ||
        std::size_t(s.offsets.back()) != P)
        throw Error(ErrorCode::InvalidArgument,
                    "export: the strand offsets and points are inconsistent");
    for (std::size_t i = 0; i < N; ++i)
        if (s.offsets[i + 1] < s.offsets[i])
            internal::throwError(ErrorCode::InvalidArgument,
                                 "export: strand offsets decrease at strand ", i);
    if (!s.widths.empty() && s.widths.size() != P)
        throw Error(ErrorCode::InvalidArgument, "export: widths are not one per point");
    if (!s.bundleIds.empty() && s.bundleIds.size() != N)
        throw Error(ErrorCode::InvalidArgument, "export: bundle ids are not one per strand");
}

std::vector<int32_t> scalpTriangles(const HairMesh& mesh)
{
    std::vector<int32_t> out, tri;
    std::vector<Vec3> c3;
    std::vector<Vec2> c2;
    const Span<const Vec3> positions = mesh.positions();
    for (std::size_t b = 0; b < mesh.bundleCount(); ++b) {
        const int32_t n = mesh.bundleArity(int32_t(b));
        const int32_t* f = mesh.bundleFace(int32_t(b), 0).data();
        c3.assign(n, Vec3(0.0));
        for (int32_t i = 0; i < n; ++i)
            c3[i] = positions[f[i]];
        PolygonPlane pl = polygonPlane(c3.data(), c3.size());
        c2.resize(n);
        for (int32_t i = 0; i < n; ++i)
            c2[i] = pl.project(c3[i]);
        tri.clear();
        triangulatePolygon(tri, c2.data(), c2.size());
        for (int32_t t : tri)
            out.push_back(f[t]);
    }
    return out;
}

} // namespace

void exportFile(const PluginRef& ref, const std::string& path, const Strands* strands,
                const HairMesh* mesh, const ExportOptions& options)
{
    std::shared_ptr<Plugin> p = ref.get(); // keeps the library loaded for the whole call
    if (!p) throw Error(ErrorCode::InvalidArgument, "export: no plugin given");
    const std::string who = "exporter '" + p->info.id + "'";
    if (path.empty()) throw Error(ErrorCode::InvalidArgument, who + ": empty output path");
    if ((p->info.flags & HM_PLUGIN_FLAG_NEEDS_STRANDS) && !strands)
        throw Error(ErrorCode::InvalidArgument, who + " needs strands to write " + path);
    if ((p->info.flags & HM_PLUGIN_FLAG_NEEDS_MESH) && !mesh)
        throw Error(ErrorCode::InvalidArgument, who + " needs a hair mesh to write " + path);

    HMStrandsView sv{};
    if (strands) {
        checkStrands(*strands);
        sv.byteSize = sizeof(sv);
        sv.strandCount = strands->strandCount();
        sv.pointCount = strands->pointCount();
        sv.offsets = strands->offsets.data();
        sv.points = strands->points.data();
        sv.pointStride = 3 * sizeof(float);
        sv.widths = strands->widths.empty() ? nullptr : strands->widths.data();
        sv.widthStride = sizeof(float);
        sv.bundleIds = strands->bundleIds.empty() ? nullptr : strands->bundleIds.data();
        sv.bundleIdStride = sizeof(int32_t);
    }
    HMMeshView mv{};
    std::vector<int32_t> triangles;
    std::vector<const char*> groupNames;
    if (mesh) {
        triangles = scalpTriangles(*mesh);
        mv.byteSize = sizeof(mv);
        mv.vertexCount = mesh->vertexCount();
        mv.positions = reinterpret_cast<const double*>(mesh->positions().data());
        mv.positionStride = sizeof(Vec3);
        mv.parents = mesh->vertexParents().data();
        mv.bundleCount = mesh->bundleCount();
        mv.bundleArity = mesh->bundleArities().data();
        mv.bundleTip = mesh->bundleTips().data();
        mv.cornerCount = mesh->cornerCount();
        mv.corners = mesh->corners().data();
        mv.scalpTriangleCount = triangles.size() / 3;
        mv.scalpTriangles = triangles.data();
        mv.units = uint32_t(mesh->units());
        mv.metersPerUnit = metresPerUnit(mesh->units());
        for (const std::string& g : mesh->groupNames()) groupNames.push_back(g.c_str());
        mv.groupCount = groupNames.size();
        mv.groupNames = groupNames.empty() ? nullptr : groupNames.data();
        mv.bundleGroups = mesh->bundleGroups().empty() ? nullptr : mesh->bundleGroups().data();
    }
    std::vector<HMPluginOption> opts;
    for (auto& kv : options.options)
        opts.push_back({kv.first.c_str(), kv.second.c_str()});
    HMExportRequest req{};
    req.byteSize = sizeof(req);
    req.path = path.c_str();
    req.strands = strands ? &sv : nullptr;
    req.mesh = mesh ? &mv : nullptr;
    req.options = opts.data();
    req.optionCount = opts.size();
    // The caller's callback, and whether it ever asked to cancel: an exporter that goes on
    // and returns success after a cancel is reported as cancelled all the same.
    struct Progress {
        const ProgressFn* fn;
        bool cancelled;
    } progress{&options.progress, false};
    if (options.progress) {
        req.progress = [](void* data, double f) -> int {
            Progress* p = static_cast<Progress*>(data);
            bool go = false;
            try {
                go = (*p->fn)(f);
            } catch (...) {
                // a throwing callback cancels; nothing may unwind through the plugin
            }
            if (!go) p->cancelled = true;
            return go ? 1 : 0;
        };
        req.progressData = &progress;
    }
    char message[1024] = {};
    int rc;
    if (p->info.flags & HM_PLUGIN_FLAG_SERIAL) {
        std::lock_guard<std::mutex> lock(p->serial);
        rc = p->desc->exportFile(&req, message, sizeof(message));
    } else {
        rc = p->desc->exportFile(&req, message, sizeof(message));
    }
    message[sizeof(message) - 1] = '\0';
    if (rc != HM_PLUGIN_OK) {
        ErrorCode code = (rc >= 1 && rc <= 8) ? ErrorCode(rc) : ErrorCode::Unknown;
        throw Error(code, who + " failed to write " + path +
                              (message[0] ? std::string(": ") + message : std::string()));
    }
    if (progress.cancelled)
        throw Error(ErrorCode::Cancelled,
                    who + ": the export of " + path +
                        " was cancelled, but the exporter finished the file anyway");
}

void exportFile(const std::string& path, const Strands* strands, const HairMesh* mesh,
                const ExportOptions& options)
{
    PluginRegistry::global().exportFile(path, strands, mesh, options);
}

std::string pluginFolder()
{
    Dl_info info{};
    if (::dladdr(reinterpret_cast<void*>(&pluginFolder), &info) && info.dli_fname &&
        info.dli_fname[0]) {
        std::string lib = info.dli_fname;
        char* real = ::realpath(lib.c_str(), nullptr);
        if (real) {
            lib = real;
            std::free(real);
        }
        auto slash = lib.rfind('/');
        if (slash != std::string::npos) return lib.substr(0, slash) + "/hairmesh/plugins";
    }
    return HAIRMESH_INSTALL_PLUGIN_DIR;
}

} // namespace hairmesh

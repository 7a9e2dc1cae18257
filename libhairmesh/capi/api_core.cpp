// SPDX-License-Identifier: Apache-2.0
// C API: version, threads, contexts, plugins and export.
#include "capi/handles.hpp"

#include <cstring>

using namespace hairmesh;
using namespace hairmesh::capi;

namespace {

HMPlugin wrap(HMContextTy* c, PluginRef r, const std::string& missing)
{
    if (!r) fail(HM_ERROR_INVALID_ARGUMENT, missing);
    return publish(std::make_unique<HMPluginTy>(c, std::move(r)));
}

void addRejections(HMContextTy* c, const std::vector<std::string>& r)
{
    std::lock_guard<std::mutex> lock(c->mutex);
    c->rejections.insert(c->rejections.end(), r.begin(), r.end());
}

} // namespace

extern "C" {

HM_API int hmGetVersion(int* major, int* minor, int* patch)
{
    if (major) *major = HM_VERSION_MAJOR;
    if (minor) *minor = HM_VERSION_MINOR;
    if (patch) *patch = HM_VERSION_PATCH;
    return HM_VERSION_NUMBER;
}

HM_API const char* hmGetVersionString(void)
{
    return HM_VERSION_STRING;
}

HM_API HMError hmSetMaxThreads(int count)
{
    HM_CATCH_BEGIN
    if (count < 0)
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmSetMaxThreads: count must be >= 0, not "),
             count);
    setMaxThreads(count);
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API int hmGetMaxThreads(void)
{
    HM_CATCH_BEGIN
    return maxThreads();
    HM_CATCH_END
    return 0;
}

HM_API HMContext hmNewContext(const HMContextArguments* args)
{
    HM_CATCH_BEGIN
    HMContextArguments a;
    hmInitContextArguments(&a);
    if (args) {
        needArguments(args, sizeof(HMContextArguments), "hmNewContext: args");
        a = *args;
    }
    if (a.flags & ~uint32_t(HM_CONTEXT_FLAG_NO_DEFAULT_PLUGINS))
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmNewContext: unknown flags "), a.flags);
    auto c = std::make_unique<HMContextTy>();
    c->errorFunction = a.errorFunction;
    c->errorUserData = a.errorUserData;
    if (!(a.flags & HM_CONTEXT_FLAG_NO_DEFAULT_PLUGINS)) {
        auto r = c->registry.loadDefaultFolders();
        c->rejections.assign(r.begin(), r.end());
    }
    return publish(std::move(c));
    HM_CATCH_END
    return nullptr;
}

HM_API HMError hmSetContextReadLimits(HMContext context, const HMReadLimits* limits)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmSetContextReadLimits: context");
    HM_SET_CONTEXT(c.get());
    HMReadLimits l;
    hmInitReadLimits(&l);
    if (limits) {
        needArguments(limits, sizeof(HMReadLimits), "hmSetContextReadLimits: limits");
        l = *limits;
    }
    ReadLimits r;
    r.maxFileBytes = l.maxFileBytes;
    r.maxTextBytes = l.maxTextBytes;
    r.maxVertices = l.maxVertices;
    r.maxFaces = l.maxFaces;
    r.maxCorners = l.maxCorners;
    r.maxStrands = l.maxStrands;
    r.maxPoints = l.maxPoints;
    r.maxValues = l.maxValues;
    r.maxDepth = l.maxDepth;
    std::lock_guard<std::mutex> g(c->mutex);
    c->limits = r;
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmRetainContext(HMContext context)
{
    HM_CATCH_BEGIN
    retain(context, Kind::Context, "hmRetainContext: context");
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmReleaseContext(HMContext context)
{
    HM_CATCH_BEGIN
    release(context, Kind::Context, "hmReleaseContext: context");
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmSetContextErrorFunction(HMContext context, HMErrorFunction function,
                                         void* userData)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmSetContextErrorFunction: context");
    std::lock_guard<std::mutex> lock(c->mutex);
    c->errorFunction = function;
    c->errorUserData = userData;
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMPlugin hmLoadPlugin(HMContext context, const char* path)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmLoadPlugin: context");
    HM_SET_CONTEXT(c.get());
    needString(path, "hmLoadPlugin: path");
    return wrap(c.get(), c->registry.load(path), "");
    HM_CATCH_END
    return nullptr;
}

HM_API HMError hmLoadPluginFolder(HMContext context, const char* folder, size_t* loadedCount,
                                  size_t* rejectedCount)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmLoadPluginFolder: context");
    HM_SET_CONTEXT(c.get());
    needString(folder, "hmLoadPluginFolder: folder");
    std::size_t before = c->registry.plugins().size();
    auto rejected = c->registry.loadDirectory(folder);
    addRejections(c.get(), rejected);
    if (loadedCount) *loadedCount = c->registry.plugins().size() - before;
    if (rejectedCount) *rejectedCount = rejected.size();
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API size_t hmGetPluginRejectionCount(HMContext context)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmGetPluginRejectionCount: context");
    std::lock_guard<std::mutex> lock(c->mutex);
    return c->rejections.size();
    HM_CATCH_END
    return 0;
}

HM_API const char* hmGetPluginRejection(HMContext context, size_t index)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmGetPluginRejection: context");
    HM_SET_CONTEXT(c.get());
    std::lock_guard<std::mutex> lock(c->mutex);
    if (index >= c->rejections.size())
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmGetPluginRejection: index "), index, " of ",
             c->rejections.size());
    // Rejections are only appended, so the string stays put while the context lives.
    return c->rejections[index].c_str();
    HM_CATCH_END
    return nullptr;
}

HM_API size_t hmGetPluginCount(HMContext context)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmGetPluginCount: context");
    return c->registry.plugins().size();
    HM_CATCH_END
    return 0;
}

HM_API HMPlugin hmGetPlugin(HMContext context, size_t index)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmGetPlugin: context");
    HM_SET_CONTEXT(c.get());
    auto all = c->registry.plugins();
    if (index >= all.size())
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmGetPlugin: index "), index, " of ",
             all.size());
    return wrap(c.get(), all[index], "");
    HM_CATCH_END
    return nullptr;
}

HM_API HMPlugin hmFindPlugin(HMContext context, const char* id)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmFindPlugin: context");
    HM_SET_CONTEXT(c.get());
    needString(id, "hmFindPlugin: id");
    return wrap(c.get(), c->registry.find(id),
                std::string("hmFindPlugin: no plugin with id '") + id + "'");
    HM_CATCH_END
    return nullptr;
}

HM_API HMPlugin hmFindPluginForPath(HMContext context, const char* path)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmFindPluginForPath: context");
    HM_SET_CONTEXT(c.get());
    needString(path, "hmFindPluginForPath: path");
    return wrap(c.get(), c->registry.findByExtension(path),
                std::string("hmFindPluginForPath: no exporter handles the extension of ") + path);
    HM_CATCH_END
    return nullptr;
}

HM_API HMError hmUnregisterPlugin(HMContext context, const char* id)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmUnregisterPlugin: context");
    HM_SET_CONTEXT(c.get());
    needString(id, "hmUnregisterPlugin: id");
    if (!c->registry.unregister(id))
        fail(HM_ERROR_INVALID_ARGUMENT,
             std::string("hmUnregisterPlugin: no plugin with id '") + id + "'");
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmRetainPlugin(HMPlugin plugin)
{
    HM_CATCH_BEGIN
    retain(plugin, Kind::Plugin, "hmRetainPlugin: plugin");
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmReleasePlugin(HMPlugin plugin)
{
    HM_CATCH_BEGIN
    release(plugin, Kind::Plugin, "hmReleasePlugin: plugin");
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API const char* hmGetPluginId(HMPlugin plugin)
{
    HM_CATCH_BEGIN
    Use<HMPluginTy> p(plugin, "hmGetPluginId: plugin");
    return p->ref.info().id.c_str();
    HM_CATCH_END
    return nullptr;
}

HM_API const char* hmGetPluginName(HMPlugin plugin)
{
    HM_CATCH_BEGIN
    Use<HMPluginTy> p(plugin, "hmGetPluginName: plugin");
    return p->ref.info().name.c_str();
    HM_CATCH_END
    return nullptr;
}

HM_API const char* hmGetPluginPath(HMPlugin plugin)
{
    HM_CATCH_BEGIN
    Use<HMPluginTy> p(plugin, "hmGetPluginPath: plugin");
    return p->ref.info().path.c_str();
    HM_CATCH_END
    return nullptr;
}

HM_API const char* hmGetPluginOptionHelp(HMPlugin plugin)
{
    HM_CATCH_BEGIN
    Use<HMPluginTy> p(plugin, "hmGetPluginOptionHelp: plugin");
    return p->ref.info().optionHelp.c_str();
    HM_CATCH_END
    return nullptr;
}

HM_API size_t hmGetPluginExtensionCount(HMPlugin plugin)
{
    HM_CATCH_BEGIN
    Use<HMPluginTy> p(plugin, "hmGetPluginExtensionCount: plugin");
    return p->ref.info().extensions.size();
    HM_CATCH_END
    return 0;
}

HM_API const char* hmGetPluginExtension(HMPlugin plugin, size_t index)
{
    HM_CATCH_BEGIN
    Use<HMPluginTy> p(plugin, "hmGetPluginExtension: plugin");
    HM_SET_CONTEXT(p->context);
    const auto& e = p->ref.info().extensions;
    if (index >= e.size())
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmGetPluginExtension: index "), index, " of ",
             e.size());
    return e[index].c_str();
    HM_CATCH_END
    return nullptr;
}

HM_API uint32_t hmGetPluginFlags(HMPlugin plugin)
{
    HM_CATCH_BEGIN
    Use<HMPluginTy> p(plugin, "hmGetPluginFlags: plugin");
    const PluginInfo& i = p->ref.info();
    return i.flags | (i.builtIn ? HM_PLUGIN_BUILT_IN : 0u);
    HM_CATCH_END
    return 0;
}

} // extern "C"

namespace {

ExportOptions exportOptions(const HMExportArguments* args)
{
    ExportOptions o;
    if (!args) return o;
    needArguments(args, sizeof(HMExportArguments), "export: args");
    if (args->pluginId) o.pluginId = args->pluginId;
    if (args->optionCount > 4096)
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("export: optionCount "), args->optionCount,
             " is absurd");
    if (args->optionCount && (!args->optionKeys || !args->optionValues))
        fail(HM_ERROR_INVALID_ARGUMENT, "export: optionKeys or optionValues is NULL");
    for (std::size_t i = 0; i < args->optionCount; ++i) {
        if (!args->optionKeys[i] || !args->optionValues[i])
            fail(HM_ERROR_INVALID_ARGUMENT, std::string("export: option "), i,
                 " has a NULL key or value");
        o.options.emplace_back(args->optionKeys[i], args->optionValues[i]);
    }
    o.progress = progressFn(args->progress, args->progressUserData);
    return o;
}

// Temporary references to the optional inputs of an export.
struct ExportInputs {
    ExportInputs(HMStrands strands, HMMesh mesh)
    {
        if (!strands && !mesh)
            fail(HM_ERROR_INVALID_ARGUMENT, "export: both strands and mesh are NULL");
        if (strands) s = std::make_unique<Use<HMStrandsTy>>(strands, "export: strands");
        if (mesh) m = std::make_unique<Use<HMMeshTy>>(mesh, "export: mesh");
    }
    const Strands* strands() const { return s ? &(*s)->strands : nullptr; }
    const HairMesh* mesh() const { return m ? &(*m)->mesh : nullptr; }
    std::unique_ptr<Use<HMStrandsTy>> s;
    std::unique_ptr<Use<HMMeshTy>> m;
};

} // namespace

extern "C" {

HM_API HMError hmExport(HMContext context, const char* path, HMStrands strands, HMMesh mesh,
                        const HMExportArguments* args)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmExport: context");
    HM_SET_CONTEXT(c.get());
    needString(path, "hmExport: path");
    ExportInputs in(strands, mesh);
    c->registry.exportFile(path, in.strands(), in.mesh(), exportOptions(args));
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmExportWithPlugin(HMPlugin plugin, const char* path, HMStrands strands, HMMesh mesh,
                                  const HMExportArguments* args)
{
    HM_CATCH_BEGIN
    Use<HMPluginTy> p(plugin, "hmExportWithPlugin: plugin");
    HM_SET_CONTEXT(p->context);
    needString(path, "hmExportWithPlugin: path");
    ExportInputs in(strands, mesh);
    exportFile(p->ref, path, in.strands(), in.mesh(), exportOptions(args));
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

} // extern "C"

// SPDX-License-Identifier: Apache-2.0
// Exporters: the built-in ones (.hair, native .hmesh) and plugins loaded from shared libraries
// (hairmesh_plugin.h), all in one registry. See docs/plugins.md.
#pragma once

#include <hairmesh/mesh.hpp>
#include <hairmesh/strands.hpp>

#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace hairmesh {

namespace internal {
struct Plugin;
}

struct PluginInfo {
    std::string id;
    std::string name;
    std::string path;                    // the shared library; empty for a built-in
    std::vector<std::string> extensions; // lower case with the dot
    std::string optionHelp;
    uint32_t flags = 0; // HMPluginFlags
    bool builtIn = false;
};

// A registered exporter. Holding one keeps its shared library loaded, even after it was
// unregistered (a plugin whose objects are alive is never unloaded).
class HAIRMESH_API PluginRef {
public:
    PluginRef() = default;
    explicit PluginRef(std::shared_ptr<internal::Plugin> p) : mPlugin(std::move(p)) {}
    explicit operator bool() const { return bool(mPlugin); }
    const PluginInfo& info() const;
    const std::shared_ptr<internal::Plugin>& get() const { return mPlugin; }

private:
    std::shared_ptr<internal::Plugin> mPlugin;
};

struct ExportOptions {
    std::string pluginId; // empty: choose by the path's extension
    std::vector<std::pair<std::string, std::string>> options; // passed to the exporter
    ProgressFn progress;
};

// Thread-safe. A fresh registry holds the built-in exporters only.
class HAIRMESH_API PluginRegistry {
public:
    PluginRegistry();
    ~PluginRegistry();
    PluginRegistry(const PluginRegistry&) = delete;
    PluginRegistry& operator=(const PluginRegistry&) = delete;

    // The process-wide registry used by exportFile(): built-ins plus the plugins found in the
    // default folders, loaded on first use (rejections are kept in defaultRejections()).
    static PluginRegistry& global();

    // Loads one plugin. Throws Error(InvalidOperation) with a message naming the file when it
    // has no entry symbol, a wrong ABI version or descriptor size, a bad or duplicate id, or a
    // failing init; Error(Io) when dlopen fails. Nothing is registered on error.
    PluginRef load(const std::string& path);
    // Loads every *.so in a folder (sorted by name); returns one message per rejected file.
    std::vector<std::string> loadDirectory(const std::string& folder);
    // Loads the folders of HAIRMESH_PLUGIN_PATH (':'-separated) and then the install's plugin
    // folder (pluginFolder()); returns the rejections.
    std::vector<std::string> loadDefaultFolders();
    const std::vector<std::string>& defaultRejections() const;

    std::vector<PluginRef> plugins() const; // registration order, built-ins first
    PluginRef find(const std::string& id) const;
    PluginRef findByExtension(const std::string& path) const; // by the path's extension
    // Removes a plugin from the registry; its library stays loaded while a PluginRef or an
    // export holds it. Returns false when no plugin has that id.
    bool unregister(const std::string& id);

    // Exports strands and/or a mesh (either may be null, as the exporter's flags allow) through
    // the plugin named in options.pluginId or chosen by extension.
    void exportFile(const std::string& path, const Strands* strands, const HairMesh* mesh,
                    const ExportOptions& options = {}) const;

private:
    void add(std::shared_ptr<internal::Plugin> p);
    mutable std::mutex mMutex;
    std::vector<std::shared_ptr<internal::Plugin>> mPlugins;
    std::vector<std::string> mDefaultRejections;
};

// The folder of installed plugins: <libdir>/hairmesh/plugins next to the loaded library (the
// build tree's build/lib/hairmesh/plugins, or the install's).
HAIRMESH_API std::string pluginFolder();

// Exports through PluginRegistry::global(), e.g. exportFile("out.pov", &strands, &scalp).
HAIRMESH_API void exportFile(const std::string& path, const Strands* strands, const HairMesh* mesh,
                             const ExportOptions& options = {});
// Calls one plugin directly (what PluginRegistry::exportFile does once it chose it).
HAIRMESH_API void exportFile(const PluginRef& plugin, const std::string& path,
                             const Strands* strands, const HairMesh* mesh,
                             const ExportOptions& options = {});

} // namespace hairmesh

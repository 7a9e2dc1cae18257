// SPDX-License-Identifier: Apache-2.0
// Private pieces of the exporter registry shared with the C API.
#pragma once

#include <hairmesh/hairmesh_plugin.h>
#include <hairmesh/plugins.hpp>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace hairmesh {
namespace internal {

// A loaded shared library, shared by every registration of it in the process (several
// registries may load the same file): init() ran once when it was first loaded, shutdown() and
// dlclose run once when the last owner lets go.
struct Library {
    void* handle = nullptr;
    const HMPluginDescriptor* desc = nullptr;
    bool initialised = false;
    ~Library();
};

// One registered exporter. Its library (null for a built-in) stays loaded while any owner
// (registry, PluginRef, C handle or running export) holds it.
struct Plugin {
    PluginInfo info;
    const HMPluginDescriptor* desc = nullptr;
    std::shared_ptr<Library> library;
    std::mutex serial; // held around exportFile when the plugin asks for HM_PLUGIN_FLAG_SERIAL
};

// The built-in exporters' descriptors (builtin.cpp), registered by every PluginRegistry.
const HMPluginDescriptor* hairExporter();
const HMPluginDescriptor* nativeExporter();

// Checks a descriptor as the loader does; returns an empty string when it is acceptable.
std::string checkDescriptor(const HMPluginDescriptor* d);

} // namespace internal
} // namespace hairmesh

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

// One registered exporter. The shared library (null for a built-in) is closed only when the last
// owner (registry, PluginRef, C handle or running export) lets go, after shutdown().
struct Plugin {
    PluginInfo info;
    const HMPluginDescriptor* desc = nullptr;
    std::shared_ptr<void> library;
    std::mutex serial;  // held around exportFile when the plugin asks for HM_PLUGIN_FLAG_SERIAL
    ~Plugin();
};

// The built-in exporters' descriptors (builtin.cpp), registered by every PluginRegistry.
const HMPluginDescriptor* hairExporter();
const HMPluginDescriptor* nativeExporter();

// Checks a descriptor as the loader does; returns an empty string when it is acceptable.
std::string checkDescriptor(const HMPluginDescriptor* d);

} // namespace internal
} // namespace hairmesh

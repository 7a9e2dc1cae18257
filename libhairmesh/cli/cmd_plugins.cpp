// SPDX-License-Identifier: Apache-2.0
// hairmesh plugins: the exporters of the registry (built-in and loaded), the folders searched,
// and the plugins that were refused, with why.
#include "cli/cli.hpp"

#include <hairmesh/hairmesh_plugin.h>
#include <hairmesh/plugins.hpp>

using namespace hairmesh;
using namespace hairmesh::cli;

namespace {

int cmdPlugins(int argc, char** argv)
{
    Args a = parse(argc, argv, 2, {}, {});
    if (a.has("help")) {
        std::printf(
            "usage: hairmesh plugins [ID]\n"
            "  Lists the exporters: the built-in ones and the plugins found in "
            "HAIRMESH_PLUGIN_PATH\n"
            "  (':'-separated folders or .so files) and in the install's plugin folder. With ID,\n"
            "  shows that exporter's options (pass them as grow --options \"K=V;K=V\").\n");
        return 0;
    }
    PluginRegistry& reg = PluginRegistry::global();
    if (a.positional.size() > 1) throw Usage("plugins takes at most one ID");
    if (a.positional.size() == 1) {
        PluginRef p = reg.find(a.positional[0]);
        if (!p) throw Usage("no exporter with id '" + a.positional[0] + "'");
        const PluginInfo& i = p.info();
        std::printf("id:         %s\nname:       %s\nfile:       %s\nextensions:", i.id.c_str(),
                    i.name.c_str(), i.builtIn ? "(built in)" : i.path.c_str());
        for (auto& e : i.extensions)
            std::printf(" %s", e.c_str());
        std::printf("\nwrites:     %s%s\n",
                    (i.flags & HM_PLUGIN_FLAG_NEEDS_STRANDS) ? "strands " : "",
                    (i.flags & HM_PLUGIN_FLAG_NEEDS_MESH) ? "hair mesh" : "");
        std::printf("options:\n%s", i.optionHelp.empty() ? "  (none)\n" : "");
        std::size_t start = 0;
        while (start < i.optionHelp.size()) {
            std::size_t end = i.optionHelp.find('\n', start);
            if (end == std::string::npos) end = i.optionHelp.size();
            std::printf("  %s\n", i.optionHelp.substr(start, end - start).c_str());
            start = end + 1;
        }
        return 0;
    }
    for (auto& p : reg.plugins()) {
        const PluginInfo& i = p.info();
        std::string ext;
        for (auto& e : i.extensions)
            ext += (ext.empty() ? "" : " ") + e;
        std::printf("%-14s %-14s %s  [%s]\n", i.id.c_str(), ext.c_str(), i.name.c_str(),
                    i.builtIn ? "built in" : i.path.c_str());
    }
    std::printf("plugin folder: %s\n", pluginFolder().c_str());
    if (const char* env = std::getenv("HAIRMESH_PLUGIN_PATH"))
        std::printf("HAIRMESH_PLUGIN_PATH: %s\n", env);
    for (auto& r : reg.defaultRejections())
        std::printf("refused: %s\n", r.c_str());
    return 0;
}

Command registration("plugins", "list the exporters (built-in and plugins) and refused plugins",
                     cmdPlugins);

} // namespace

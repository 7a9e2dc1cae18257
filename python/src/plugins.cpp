// SPDX-License-Identifier: Apache-2.0
// The plugin module: the exporter registry (built-ins and plugins) and export of strands and
// meshes through it.
#include "bindings.hpp"

#include <hairmesh/plugins.hpp>

#include <optional>

namespace hairmesh {
namespace python {

namespace {

ExportOptions exportOptions(const py::object& plugin, const py::object& options)
{
    ExportOptions o;
    if (!plugin.is_none()) o.pluginId = plugin.cast<std::string>();
    if (!options.is_none()) {
        for (auto item : options.cast<py::dict>()) {
            std::string key = py::str(item.first);
            py::handle v = item.second;
            std::string value;
            if (py::isinstance<py::bool_>(v)) {
                value = v.cast<bool>() ? "1" : "0";
            } else if (py::isinstance<py::str>(v)) {
                value = v.cast<std::string>();
            } else if (py::isinstance<py::tuple>(v) || py::isinstance<py::list>(v)) {
                for (py::handle e : v)
                    value += (value.empty() ? "" : ",") +
                             std::string(
                                 py::str(py::reinterpret_borrow<py::object>(e).cast<py::float_>()));
            } else {
                value = py::str(v);
            }
            o.options.emplace_back(key, value);
        }
    }
    return o;
}

py::dict pluginDict(const PluginInfo& p)
{
    py::dict d;
    d["id"] = p.id;
    d["name"] = p.name;
    d["path"] = p.path;
    d["extensions"] = p.extensions;
    d["option_help"] = p.optionHelp;
    d["built_in"] = p.builtIn;
    d["needs_strands"] = (p.flags & 1u) != 0;
    d["needs_mesh"] = (p.flags & 2u) != 0;
    return d;
}

// plugins(), plugin_rejections(), plugin_folder() and load_plugin(): the registry itself.
void exportRegistry(py::module_& m)
{
    m.def(
        "plugins",
        [] {
            py::list out;
            for (const PluginRef& p : PluginRegistry::global().plugins())
                out.append(pluginDict(p.info()));
            return out;
        },
        "Every registered exporter as a dict (id, name, path, extensions, option_help, built_in, "
        "needs_strands, needs_mesh): the built-ins (.hair, .hmesh) and the plugins found on "
        "HAIRMESH_PLUGIN_PATH and in the package's plugin folder.");
    m.def(
        "plugin_rejections", [] { return PluginRegistry::global().defaultRejections(); },
        "Why plugin files in the default folders were rejected (one message each).");
    m.def("plugin_folder", &pluginFolder, "The folder of installed plugins next to the library.");
    m.def(
        "load_plugin",
        [](py::object path) {
            return pluginDict(PluginRegistry::global().load(pathString(path)).info());
        },
        py::arg("path"),
        "Load one exporter plugin (a shared library built against hairmesh_plugin.h) into the "
        "registry; returns its description. Raises InvalidOperationError with the reason when it "
        "is refused (missing entry symbol, ABI mismatch, duplicate id, failing init).");
}

// Strands.export and HairMesh.export.
void defineExports(py::module_& m)
{
    py::class_<PyStrands> strands = m.attr("Strands");
    strands.def(
        "export",
        [](PyStrands& s, py::object path, py::object plugin, py::object meshObj, py::object options,
           py::object progress) {
            std::string p = pathString(path);
            ReadGuard g(s.busy, "Strands.export");
            PyMesh* mp = meshObj.is_none() ? nullptr : &meshObj.cast<PyMesh&>();
            std::optional<ReadGuard> mg;
            if (mp) mg.emplace(mp->busy, "Strands.export");
            ExportOptions o = exportOptions(plugin, options);
            Progress pr(progress);
            o.progress = pr.fn();
            withoutGil(pr, [&] { exportFile(p, &s.strands, mp ? &mp->mesh : nullptr, o); });
        },
        py::arg("path"), py::arg("plugin") = py::none(), py::kw_only(),
        py::arg("mesh") = py::none(), py::arg("options") = py::none(),
        py::arg("progress") = py::none(),
        "Export through the exporter registry: by the path's extension (.hair, .pov, ...) or by "
        "plugin id. mesh: the hair mesh, for exporters that also write the scalp; options: a dict "
        "passed to the exporter (values become strings: True -> '1', (r, g, b) -> 'r,g,b'); see "
        "hairmesh.plugins() for each one's option_help. The GIL is released.");
    py::class_<PyMesh> mesh = m.attr("HairMesh");
    mesh.def(
        "export",
        [](PyMesh& s, py::object path, py::object plugin, py::object options) {
            std::string p = pathString(path);
            ReadGuard g(s.busy, "HairMesh.export");
            ExportOptions o = exportOptions(plugin, options);
            Progress pr{py::none()};
            o.progress = pr.fn();
            withoutGil(pr, [&] { exportFile(p, nullptr, &s.mesh, o); });
        },
        py::arg("path"), py::arg("plugin") = py::none(), py::kw_only(),
        py::arg("options") = py::none(),
        "Export the mesh alone through the exporter registry (e.g. the built-in .hmesh).");
}

} // namespace

void exportPlugins(py::module_& m)
{
    exportRegistry(m);
    defineExports(m);
}

} // namespace python
} // namespace hairmesh

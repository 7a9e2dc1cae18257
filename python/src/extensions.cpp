// Operations that landed after the foundation: topology (paper 3.2), subdivision, the internal
// vertex solver (3.3), styling (3.4) and the exporter registry. Each part is compiled when its
// library module is in the checkout (python/CMakeLists.txt defines HAIRMESH_PY_HAS_*).
#include "bindings.hpp"

namespace hairmesh {
namespace python {

void applyStyleOption(GrowOptions&, py::object)
{
    throw py::type_error("grow(style=...) needs the styling module, which this build does not have");
}

void bindExtensions(py::module_& m)
{
    py::list features;
    m.attr("features") = features;
}

} // namespace python
} // namespace hairmesh

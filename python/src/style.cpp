// Styling (paper 3.4): styles from JSON (docs/styling.md), styled growth. Compiled in full when
// the style module is in the checkout (HAIRMESH_PY_HAS_STYLE).
#include "bindings.hpp"

#if HAIRMESH_PY_HAS_STYLE
#include <hairmesh/style.hpp>
#endif

namespace hairmesh {
namespace python {

#if HAIRMESH_PY_HAS_STYLE
#else
std::function<Strands()> prepareGrow(const HairMesh& mesh, const GrowOptions& options, const py::object& style)
{
    if (!style.is_none())
        throw py::type_error("grow(style=...) needs the styling module, which this build does not have");
    return [&mesh, options] { return grow(mesh, options); };
}

void bindStyle(py::module_&) {}
#endif

} // namespace python
} // namespace hairmesh

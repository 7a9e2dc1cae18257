// SPDX-License-Identifier: Apache-2.0
// The shared pieces declared in bindings.hpp: busy guards, progress callbacks, numpy helpers,
// the strands' view slots, and hairmesh._Buffer (the owner of every numpy view).
#include "bindings.hpp"

#include <cstdint>
#include <cstring>

namespace hairmesh {
namespace python {

// --- guards --------------------------------------------------------------------------------

ReadGuard::ReadGuard(BusyState& s, const char* what) : mState(s)
{
    if (s.writer)
        throw std::runtime_error(std::string(what) +
                                 ": another thread is changing this object right now");
    ++s.readers;
}

WriteGuard::WriteGuard(BusyState& s, const char* what) : mState(s)
{
    if (s.writer || s.readers)
        throw std::runtime_error(std::string(what) +
                                 ": another thread is using this object right now");
    s.writer = true;
}

void checkNotWriting(const BusyState& s, const char* what)
{
    if (s.writer)
        throw std::runtime_error(std::string(what) +
                                 ": another thread is changing this object right now");
}

// --- progress ------------------------------------------------------------------------------

ProgressFn Progress::fn()
{
    // The lambda may outlive nothing here, but it must not touch Python objects without the GIL.
    py::object* callback = &mCallback;
    auto error = mError;
    return [callback, error](double fraction) -> bool {
        py::gil_scoped_acquire gil;
        if (error->has_value()) return false;
        try {
            if (PyErr_CheckSignals() != 0) throw py::error_already_set(); // Ctrl-C cancels
            if (!callback->is_none()) {
                py::object r = (*callback)(fraction);
                if (!r.is_none() && !r.cast<bool>()) return false;
            }
            return true;
        } catch (py::error_already_set& e) {
            error->emplace(std::move(e));
            return false;
        } catch (const py::cast_error&) {
            PyErr_SetString(PyExc_TypeError, "progress callback must return a bool or None");
            error->emplace(py::error_already_set());
            return false;
        }
    };
}

void Progress::rethrowCallbackError()
{
    if (mError->has_value()) {
        py::error_already_set e = std::move(**mError);
        mError->reset();
        throw e;
    }
}

// --- helpers -------------------------------------------------------------------------------

py::array readOnly(py::array a)
{
    a.attr("flags").attr("writeable") = false;
    return a;
}

std::vector<Vec3> toVec3List(py::handle obj, const char* what)
{
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
    if (!a || (!(a.ndim() == 2 && a.shape(1) == 3) && !(a.ndim() == 1 && a.shape(0) == 3)))
        throw py::value_error(std::string(what) + " must be an array of shape (n, 3)");
    std::size_t n = a.ndim() == 2 ? std::size_t(a.shape(0)) : 1;
    std::vector<Vec3> out(n);
    if (n) std::memcpy(out.data(), a.data(), n * sizeof(Vec3));
    return out;
}

std::vector<int32_t> toIndexList(py::handle obj, const char* what)
{
    py::array arr = py::array::ensure(obj);
    if (!arr) throw py::value_error(std::string(what) + " must be a sequence of integers");
    if (arr.size() > 0 && arr.dtype().kind() != 'i' && arr.dtype().kind() != 'u')
        throw py::type_error(std::string(what) + " must hold integers, not " +
                             std::string(py::str(arr.dtype())));
    auto a = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(arr);
    if (a.ndim() > 1) throw py::value_error(std::string(what) + " must be one-dimensional");
    std::vector<int32_t> out(std::size_t(a.size()));
    const int64_t* d = a.data();
    for (std::size_t i = 0; i < out.size(); ++i) {
        if (d[i] < INT32_MIN || d[i] > INT32_MAX)
            throw py::value_error(std::string(what) + ": index " + std::to_string(d[i]) +
                                  " is out of range");
        out[i] = int32_t(d[i]);
    }
    return out;
}

std::string pathString(py::handle path)
{
    py::object os = py::module_::import("os");
    py::object p = os.attr("fspath")(path);
    if (py::isinstance<py::bytes>(p)) return p.cast<std::string>();
    return p.cast<std::string>();
}

void PyStrands::detachAll()
{
    points.detach(strands.points);
    widths.detach(strands.widths);
    offsets.detach(strands.offsets);
    bundleIds.detach(strands.bundleIds);
    groupIds.detach(strands.groupIds);
    weightOffsets.detach(strands.weightOffsets);
    weights.detach(strands.weights);
    rootPoints.detach(strands.rootPoints);
}

void PyStrands::settleAll(bool keep)
{
    points.settle(strands.points, keep);
    widths.settle(strands.widths, keep);
    offsets.settle(strands.offsets, keep);
    bundleIds.settle(strands.bundleIds, keep);
    groupIds.settle(strands.groupIds, keep);
    weightOffsets.settle(strands.weightOffsets, keep);
    weights.settle(strands.weights, keep);
    rootPoints.settle(strands.rootPoints, keep);
}

void exportViews(py::module_& m)
{
    py::class_<ViewAnchor>(m, "_Buffer",
                           "Owner of the memory behind the numpy views hairmesh hands out (the "
                           "views' ``base``). It keeps the mesh or strands alive while a view "
                           "exists; after an edit that reallocates their memory it keeps the old "
                           "buffer and the views become read-only snapshots.")
        .def_property_readonly(
            "attached", [](const ViewAnchor& a) { return a.owner && !a.owner.is_none(); },
            "True while the views follow their object; False once detached.")
        .def_property_readonly(
            "owner", [](const ViewAnchor& a) { return a.owner ? a.owner : py::none(); },
            "The HairMesh or Strands the views belong to, or None once detached.");
}

} // namespace python
} // namespace hairmesh

// SPDX-License-Identifier: Apache-2.0
// Template bodies of ViewSlot (bindings.hpp).
#pragma once

#include <algorithm>
#include <cstring>

namespace hairmesh {
namespace python {

template <typename T> ViewAnchor* ViewSlot<T>::anchor(py::object& holder) const
{
    if (!mAnchor || mAnchor.is_none()) return nullptr;
    holder = mAnchor(); // a weakref: None once the anchor died with its last view
    if (holder.is_none()) return nullptr;
    return holder.cast<ViewAnchor*>();
}

template <typename T> bool ViewSlot<T>::hasViews() const
{
    py::object holder;
    return anchor(holder) != nullptr;
}

template <typename T>
py::array ViewSlot<T>::view(py::handle owner, T* vecData, std::size_t count,
                            const py::dtype& dtype, std::vector<py::ssize_t> shape, bool writable)
{
    py::object holder;
    ViewAnchor* a = anchor(holder);
    if (!a || !a->owner || a->owner.is_none()) {
        holder = py::cast(ViewAnchor{}, py::return_value_policy::move);
        a = holder.cast<ViewAnchor*>();
        a->owner = py::reinterpret_borrow<py::object>(owner);
        mAnchor = py::weakref(holder);
    }
    a->arrays.erase(std::remove_if(a->arrays.begin(), a->arrays.end(),
                                   [](const py::weakref& w) { return w().is_none(); }),
                    a->arrays.end());
    std::vector<py::ssize_t> strides(shape.size());
    py::ssize_t stride = dtype.itemsize();
    for (std::size_t i = shape.size(); i-- > 0;) {
        strides[i] = stride;
        stride *= shape[i];
    }
    // numpy needs a non-null pointer even for zero elements; any aligned address will do.
    static T empty[1] = {};
    void* data = count == 0 ? static_cast<void*>(empty) : static_cast<void*>(vecData);
    py::array arr(dtype, shape, strides, data, holder);
    if (!writable) arr = readOnly(arr);
    a->arrays.emplace_back(arr);
    return arr;
}

template <typename T>
template <typename Storage, typename SwapFn>
void ViewSlot<T>::detachWith(const T* values, std::size_t count, SwapFn&& swapStorage)
{
    mPending = false;
    py::object holder;
    ViewAnchor* a = anchor(holder);
    if (!a || !a->owner || a->owner.is_none()) return;
    // The object goes on with a copy the operation may reallocate; the views' buffer now
    // belongs to the anchor.
    auto keep = std::make_shared<Storage>(values, values + count);
    swapStorage(*keep);
    a->detached = keep;
    mPending = true;
}

template <typename T>
template <typename Storage, typename SwapFn>
void ViewSlot<T>::settleWith(const T* values, std::size_t count, bool keep, SwapFn&& swapStorage)
{
    if (!mPending) return;
    mPending = false;
    try {
        py::object holder;
        ViewAnchor* a = anchor(holder);
        if (!a) return; // every view died meanwhile
        auto old = std::static_pointer_cast<Storage>(a->detached);
        if (keep && old && old->size() == count) {
            std::copy(values, values + count, old->begin());
            swapStorage(*old); // the views' buffer is the object's again
            a->detached.reset();
            return;
        }
        // The views keep the old values, read-only, and no longer keep the owner alive.
        a->owner = py::none();
        for (auto& w : a->arrays) {
            py::object arr = w();
            if (!arr.is_none()) arr.attr("flags").attr("writeable") = false;
        }
        a->writable = false;
        mAnchor = py::none();
    } catch (...) {
        // Never throw from here (it runs while unwinding); the views stay valid regardless.
        PyErr_Clear();
    }
}

} // namespace python
} // namespace hairmesh

// SPDX-License-Identifier: Apache-2.0
// A contiguous array of trivially copyable values with the part of std::vector's API the library
// uses, made for storage that is refilled every frame (strands):
// - resize() never writes the new elements (no serial zero fill of fresh memory: the caller
//   writes them, in parallel where it likes); resize(n, value) fills them as std::vector does;
// - the memory stays put while the size stays within the capacity: resize to the same or a
//   smaller size, clear() and refilling up to capacity() never reallocate, so pointers and numpy
//   views on data() stay valid;
// - wrap() makes the buffer use caller-owned memory (pointer, size, capacity) without owning
//   it; growing a wrapped buffer beyond its capacity throws Error(InvalidArgument) and leaves it
//   as it was, it never moves to memory of its own behind the caller's back.
// A copy is always deep and owns its memory. Assignment copies the values into the buffer's own
// storage (so a wrapped buffer stays wrapped); a move takes the other's storage only when this
// buffer owns its memory. swap() and wrap() are the only ways a wrapped buffer changes storage.
#pragma once

#include <hairmesh/common.hpp>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <initializer_list>
#include <new>
#include <string>
#include <type_traits>

namespace hairmesh {

template <typename T> class Buffer {
    static_assert(std::is_trivially_copyable<T>::value, "Buffer holds trivially copyable values");

public:
    using value_type = T;
    using size_type = std::size_t;
    using reference = T&;
    using const_reference = const T&;
    using pointer = T*;
    using const_pointer = const T*;
    using iterator = T*;
    using const_iterator = const T*;

    Buffer() noexcept = default;
    Buffer(std::size_t count, const T& value) { assign(count, value); }
    Buffer(std::initializer_list<T> values) { assign(values.begin(), values.end()); }
    Buffer(const T* first, const T* last) { assign(first, last); }
    Buffer(const Buffer& other) { assign(other.begin(), other.end()); }
    Buffer(Buffer&& other) noexcept { swap(other); }
    ~Buffer() { release(); }

    Buffer& operator=(const Buffer& other)
    {
        if (this != &other) assign(other.begin(), other.end());
        return *this;
    }
    Buffer& operator=(Buffer&& other)
    {
        if (this == &other) return *this;
        if (!mOwned) {
            assign(other.begin(), other.end());  // a wrapped buffer keeps the caller's memory
            return *this;
        }
        Buffer taken(std::move(other));
        swap(taken);
        return *this;
    }
    Buffer& operator=(std::initializer_list<T> values)
    {
        assign(values.begin(), values.end());
        return *this;
    }

    // Use caller-owned memory: data holds size values and room for capacity. The buffer never
    // frees it and never grows beyond it; the previous contents are released.
    void wrap(T* data, std::size_t size, std::size_t capacity)
    {
        if (size > capacity || (!data && capacity > 0))
            throw Error(ErrorCode::InvalidArgument, "Buffer::wrap: " + std::to_string(size) +
                                                        " values do not fit a capacity of " +
                                                        std::to_string(capacity) +
                                                        (data ? "" : " at a null pointer"));
        release();
        mData = data;
        mSize = size;
        mCapacity = capacity;
        mOwned = false;
    }
    // False while the buffer uses caller-owned memory (wrap()).
    bool ownsMemory() const noexcept { return mOwned; }

    std::size_t size() const noexcept { return mSize; }
    std::size_t capacity() const noexcept { return mCapacity; }
    bool empty() const noexcept { return mSize == 0; }
    T* data() noexcept { return mData; }
    const T* data() const noexcept { return mData; }
    T& operator[](std::size_t i) noexcept { return mData[i]; }
    const T& operator[](std::size_t i) const noexcept { return mData[i]; }
    T& front() noexcept { return mData[0]; }
    const T& front() const noexcept { return mData[0]; }
    T& back() noexcept { return mData[mSize - 1]; }
    const T& back() const noexcept { return mData[mSize - 1]; }
    T* begin() noexcept { return mData; }
    T* end() noexcept { return mData + mSize; }
    const T* begin() const noexcept { return mData; }
    const T* end() const noexcept { return mData + mSize; }
    const T* cbegin() const noexcept { return mData; }
    const T* cend() const noexcept { return mData + mSize; }

    // Room for capacity values without moving again (a wrapped buffer only checks it).
    void reserve(std::size_t capacity)
    {
        if (capacity > mCapacity) reallocate(capacity);
    }
    // New elements are left unwritten (see the top of this file).
    void resize(std::size_t count)
    {
        if (count > mCapacity) reallocate(grownCapacity(count));
        mSize = count;
    }
    void resize(std::size_t count, const T& value)
    {
        const T v = value;  // value may live in this buffer
        const std::size_t old = mSize;
        resize(count);
        if (count > old) std::fill(mData + old, mData + count, v);
    }
    void clear() noexcept { mSize = 0; }

    void assign(std::size_t count, const T& value)
    {
        const T v = value;
        if (count > mCapacity) reallocate(grownCapacity(count), false);
        std::fill(mData, mData + count, v);
        mSize = count;
    }
    void assign(const T* first, const T* last)
    {
        const std::size_t count = std::size_t(last - first);
        if (count > mCapacity) {
            refuseIfWrapped(count);
            Buffer fresh;  // first..last may be this buffer's own values
            fresh.reallocate(count);
            copyValues(fresh.mData, first, count);
            fresh.mSize = count;
            swap(fresh);
            return;
        }
        if (count) std::memmove(static_cast<void*>(mData), first, count * sizeof(T));
        mSize = count;
    }
    void assign(std::initializer_list<T> values) { assign(values.begin(), values.end()); }

    void push_back(const T& value)
    {
        const T v = value;
        if (mSize == mCapacity) reallocate(grownCapacity(mSize + 1));
        mData[mSize++] = v;
    }
    void pop_back() noexcept { --mSize; }
    // Insert values before pos (any position; appending is the common case).
    T* insert(const T* pos, const T* first, const T* last)
    {
        const std::size_t at = std::size_t(pos - mData), count = std::size_t(last - first);
        if (count == 0) return mData + at;
        if (overlaps(first, last)) {  // the values move under the memmove below: copy them
            const Buffer values(first, last);
            return insert(pos, values.begin(), values.end());
        }
        if (mSize + count > mCapacity) {
            refuseIfWrapped(mSize + count);
            Buffer fresh;
            fresh.reallocate(grownCapacity(mSize + count));
            copyValues(fresh.mData, mData, at);
            copyValues(fresh.mData + at, first, count);
            copyValues(fresh.mData + at + count, mData + at, mSize - at);
            fresh.mSize = mSize + count;
            swap(fresh);
            return mData + at;
        }
        if (at < mSize)
            std::memmove(static_cast<void*>(mData + at + count), mData + at,
                         (mSize - at) * sizeof(T));
        copyValues(mData + at, first, count);
        mSize += count;
        return mData + at;
    }
    T* insert(const T* pos, std::size_t count, const T& value)
    {
        const T v = value;
        const std::size_t at = std::size_t(pos - mData);
        if (count == 0) return mData + at;
        if (mSize + count > mCapacity) reallocate(grownCapacity(mSize + count));
        if (at < mSize)
            std::memmove(static_cast<void*>(mData + at + count), mData + at,
                         (mSize - at) * sizeof(T));
        std::fill(mData + at, mData + at + count, v);
        mSize += count;
        return mData + at;
    }
    T* insert(const T* pos, std::initializer_list<T> values)
    {
        return insert(pos, values.begin(), values.end());
    }

    void swap(Buffer& other) noexcept
    {
        std::swap(mData, other.mData);
        std::swap(mSize, other.mSize);
        std::swap(mCapacity, other.mCapacity);
        std::swap(mOwned, other.mOwned);
    }

    friend bool operator==(const Buffer& a, const Buffer& b)
    {
        return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
    }
    friend bool operator!=(const Buffer& a, const Buffer& b) { return !(a == b); }

private:
    // The growth std::vector uses: at least double, so repeated push_back stays linear.
    std::size_t grownCapacity(std::size_t needed) const
    {
        return std::max(needed, 2 * mCapacity);
    }
    // Move to owned memory of the given capacity (keeping the values when keep is true). A
    // wrapped buffer refuses: the caller's memory is all it may use.
    void reallocate(std::size_t capacity, bool keep = true)
    {
        refuseIfWrapped(capacity);
        if (capacity > std::size_t(-1) / sizeof(T)) throw std::bad_alloc();
        T* fresh = static_cast<T*>(::operator new(capacity * sizeof(T), kAlignment));
        if (keep) copyValues(fresh, mData, mSize);
        ::operator delete(static_cast<void*>(mData), kAlignment);
        mData = fresh;
        mCapacity = capacity;
    }
    void refuseIfWrapped(std::size_t needed) const
    {
        if (!mOwned)
            throw Error(ErrorCode::InvalidArgument, "Buffer: " + std::to_string(needed) +
                                                        " values do not fit the capacity of " +
                                                        std::to_string(mCapacity) +
                                                        " of the caller's memory it wraps");
    }
    bool overlaps(const T* first, const T* last) const
    {
        return mData && first < mData + mCapacity && last > mData;
    }
    static void copyValues(T* dst, const T* src, std::size_t count)
    {
        if (count) std::memcpy(static_cast<void*>(dst), src, count * sizeof(T));
    }
    void release() noexcept
    {
        if (mOwned) ::operator delete(static_cast<void*>(mData), kAlignment);
        mData = nullptr;
        mSize = mCapacity = 0;
        mOwned = true;
    }

    // A cache line, so SIMD loops over the values start aligned.
    static constexpr std::align_val_t kAlignment{64};

    T* mData = nullptr;
    std::size_t mSize = 0;
    std::size_t mCapacity = 0;
    bool mOwned = true;
};

} // namespace hairmesh

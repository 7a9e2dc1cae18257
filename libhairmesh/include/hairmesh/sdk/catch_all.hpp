// SPDX-License-Identifier: Apache-2.0
// Plugin SDK: the catch-all around a callback body, so that no C++ exception ever crosses the
// plugin boundary into the host (docs/plugins.md), and the message-buffer convention of the
// callbacks. Header-only; part of hairmesh::plugin_sdk.
#ifndef HAIRMESH_SDK_CATCH_ALL_HPP
#define HAIRMESH_SDK_CATCH_ALL_HPP

#include <hairmesh/hairmesh_plugin.h>

#include <cstdio>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>

namespace hairmesh {
namespace sdk {

// Writes what into the callback's message buffer (truncated, always NUL-terminated; message may
// be NULL when messageSize is 0) and returns code, so a callback can 'return setError(...)'.
inline int setError(char* message, std::size_t messageSize, int code, const char* what)
{
    if (message && messageSize > 0) std::snprintf(message, messageSize, "%s", what);
    return code;
}
inline int setError(char* message, std::size_t messageSize, int code, const std::string& what)
{
    return setError(message, messageSize, code, what.c_str());
}

// An error with its HMPluginStatus, thrown from deep inside a callback and turned into a return
// code and message by catchAll.
class Failure : public std::runtime_error {
public:
    Failure(int code, const std::string& what) : std::runtime_error(what), mCode(code) {}
    int code() const { return mCode; }

private:
    int mCode;
};

// Runs body() (which returns an HMPluginStatus) and catches everything it throws: Failure gives
// its code, std::bad_alloc HM_PLUGIN_ERROR_OUT_OF_MEMORY, anything else HM_PLUGIN_ERROR_UNKNOWN,
// each with its message in the buffer. Wrap the whole body of every callback in it.
template <typename Body> int catchAll(char* message, std::size_t messageSize, Body&& body) noexcept
{
    try {
        return body();
    } catch (const Failure& e) {
        return setError(message, messageSize, e.code(), e.what());
    } catch (const std::bad_alloc&) {
        return setError(message, messageSize, HM_PLUGIN_ERROR_OUT_OF_MEMORY, "out of memory");
    } catch (const std::exception& e) {
        return setError(message, messageSize, HM_PLUGIN_ERROR_UNKNOWN, e.what());
    } catch (...) {
        return setError(message, messageSize, HM_PLUGIN_ERROR_UNKNOWN, "unknown error");
    }
}

} // namespace sdk
} // namespace hairmesh

#endif // HAIRMESH_SDK_CATCH_ALL_HPP

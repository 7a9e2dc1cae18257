// SPDX-License-Identifier: Apache-2.0
#include "io/atomic_file.hpp"
#include "util/error.hpp"

#include <hairmesh/common.hpp>
#include <hairmesh/io.hpp>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace hairmesh {
namespace internal {

AtomicFile::AtomicFile(const std::string& path)
{
    if (!mWriter.open(path)) throw Error(ErrorCode::Io, mWriter.error());
}

void AtomicFile::write(const void* data, std::size_t size)
{
    if (!mWriter.write(data, size)) throw Error(ErrorCode::Io, mWriter.error());
}

void AtomicFile::commit()
{
    if (!mWriter.commit()) throw Error(ErrorCode::Io, mWriter.error());
}

} // namespace internal

void checkOutputPath(const std::string& output, const std::vector<std::string>& inputs)
{
    std::string why = sdk::checkReplaceable(output);
    if (why.empty()) why = sdk::checkNotInput(output, inputs);
    if (!why.empty()) throw Error(ErrorCode::Io, why);
}

} // namespace hairmesh

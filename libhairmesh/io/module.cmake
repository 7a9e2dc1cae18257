# SPDX-License-Identifier: Apache-2.0
# Readers and writers: OBJ scalps, the native .hmesh format, .hair strands, atomic saves.
hairmesh_module(io
    SOURCES atomic_file.cpp obj.cpp layered_obj.cpp native.cpp hairfile.cpp
    DEPENDS util geometry core strands
    HEADERS io.hpp sdk/atomic_write.hpp)

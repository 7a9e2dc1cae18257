# SPDX-License-Identifier: Apache-2.0
hairmesh_add_plugin(hairmesh_povray OUTPUT_NAME povray SOURCES povray.cpp)

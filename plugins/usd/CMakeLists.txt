# SPDX-License-Identifier: Apache-2.0
hairmesh_add_plugin(hairmesh_usd OUTPUT_NAME usd SOURCES usd.cpp)

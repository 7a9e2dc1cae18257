# SPDX-License-Identifier: Apache-2.0
hairmesh_add_plugin(hairmesh_mitsuba OUTPUT_NAME mitsuba SOURCES mitsuba.cpp)

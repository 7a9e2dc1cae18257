# SPDX-License-Identifier: Apache-2.0
# Bundled plugins, each made by hairmesh_add_plugin() (cmake/hairmeshPlugin.cmake) against the
# plugin SDK alone, exactly as a third party builds one after find_package(hairmesh). Built
# plugins land in build/lib/hairmesh/plugins (where the library looks, next to itself) and
# install into ${CMAKE_INSTALL_LIBDIR}/hairmesh/plugins.
add_subdirectory(povray)
add_subdirectory(usd)
add_subdirectory(mitsuba)

# The CLI finds plugins at run time; build them with it so 'hairmesh grow -o x.pov' works.
get_property(plugins GLOBAL PROPERTY HAIRMESH_PLUGIN_TARGETS)
if(plugins)
    add_dependencies(hairmesh_cli ${plugins})
endif()

# SPDX-License-Identifier: Apache-2.0
# FindOpenSubdiv: Debian's OpenSubdivConfig.cmake names libosdCPU.a, which the package does not
# ship, so find the headers and the shared CPU library directly.
#   OpenSubdiv_FOUND, OpenSubdiv_INCLUDE_DIR, OpenSubdiv_LIBRARY, target OpenSubdiv::osdCPU
find_path(OpenSubdiv_INCLUDE_DIR opensubdiv/far/topologyRefiner.h)
find_library(OpenSubdiv_LIBRARY NAMES osdCPU)
if(OpenSubdiv_INCLUDE_DIR AND EXISTS ${OpenSubdiv_INCLUDE_DIR}/opensubdiv/version.h)
    file(STRINGS ${OpenSubdiv_INCLUDE_DIR}/opensubdiv/version.h _osd_ver
         REGEX "^#define OPENSUBDIV_VERSION_NUMBER")
    string(REGEX MATCH "[0-9]+" _osd_num "${_osd_ver}")
    if(_osd_num)
        math(EXPR _maj "${_osd_num} / 10000")
        math(EXPR _min "(${_osd_num} / 100) % 100")
        math(EXPR _pat "${_osd_num} % 100")
        set(OpenSubdiv_VERSION "${_maj}.${_min}.${_pat}")
    endif()
endif()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenSubdiv
    REQUIRED_VARS OpenSubdiv_LIBRARY OpenSubdiv_INCLUDE_DIR
    VERSION_VAR OpenSubdiv_VERSION)
if(OpenSubdiv_FOUND AND NOT TARGET OpenSubdiv::osdCPU)
    add_library(OpenSubdiv::osdCPU SHARED IMPORTED)
    set_target_properties(OpenSubdiv::osdCPU PROPERTIES
        IMPORTED_LOCATION ${OpenSubdiv_LIBRARY}
        INTERFACE_INCLUDE_DIRECTORIES ${OpenSubdiv_INCLUDE_DIR})
endif()
mark_as_advanced(OpenSubdiv_INCLUDE_DIR OpenSubdiv_LIBRARY)

target_sources(hairmesh PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/json.cpp
    ${CMAKE_CURRENT_LIST_DIR}/cylinders.cpp
    ${CMAKE_CURRENT_LIST_DIR}/frame.cpp
    ${CMAKE_CURRENT_LIST_DIR}/op_table.cpp
    ${CMAKE_CURRENT_LIST_DIR}/style.cpp
    ${CMAKE_CURRENT_LIST_DIR}/style_json.cpp
    ${CMAKE_CURRENT_LIST_DIR}/wisps.cpp)
# The styling kernels (kernels.hpp) vectorise only without errno (sqrt) and without trapping
# math (selects on compares), neither of which changes a value; they keep one result on every
# instruction set (style.cpp dispatches to AVX2 / AVX-512) only without contraction into FMA.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/cylinders.cpp
        ${CMAKE_CURRENT_LIST_DIR}/frame.cpp ${CMAKE_CURRENT_LIST_DIR}/style.cpp
        ${CMAKE_CURRENT_LIST_DIR}/wisps.cpp
        PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
endif()

# SPDX-License-Identifier: Apache-2.0
add_executable(make_examples make_examples.cpp)
target_link_libraries(make_examples PRIVATE hairmesh hairmesh_fixtures)

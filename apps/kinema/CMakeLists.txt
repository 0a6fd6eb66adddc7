# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
add_executable(kinema main.cpp anim_command.cpp curve_command.cpp mesh_command.cpp mocap_command.cpp parse.cpp run_command.cpp skeleton_command.cpp)
target_include_directories(kinema PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${KINEMA_CLI11_DIR})
target_link_libraries(kinema PRIVATE kinema::anim kinema::skeleton kinema::mocap kinema::particles kinema::sph kinema::surface)
# Two translation units instead of six: each parsed CLI11 and nlohmann/json and instantiated the same
# templates again (docs/build.md).
set_target_properties(kinema PROPERTIES UNITY_BUILD ${KINEMA_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 3)

if(KINEMA_BUILD_TESTS)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/cli_test_files)
  add_test(NAME cli_tests
           COMMAND ${CMAKE_COMMAND} -DKINEMA=$<TARGET_FILE:kinema> -DCOMPARE=$<TARGET_FILE:kinema_compare_samples>
                   -DSCENES=${PROJECT_SOURCE_DIR}/scenes -DSHARED=${KINEMA_SHARED_DATA_DIR} -DTMP=${CMAKE_BINARY_DIR}/cli_test_files
                   -P ${PROJECT_SOURCE_DIR}/tests/cli/cli_test.cmake)
endif()

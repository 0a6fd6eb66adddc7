# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
add_executable(kinema main.cpp curve_command.cpp parse.cpp)
target_include_directories(kinema PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${KINEMA_CLI11_DIR})
target_link_libraries(kinema PRIVATE kinema::curve)

if(KINEMA_BUILD_TESTS)
  add_test(NAME cli_tests
           COMMAND ${CMAKE_COMMAND} -DKINEMA=$<TARGET_FILE:kinema> -P ${PROJECT_SOURCE_DIR}/tests/cli/cli_test.cmake)
endif()

# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
# Third-party libraries, all from Debian's packages (see docs/dependencies.md).
#
# Natively the header-only libraries are found in /usr/include. Under Emscripten that folder must not
# be on the include path (it holds glibc's headers, which break em++), so the wasm build gets a
# folder of links to just the libraries it needs.
set(KINEMA_HEADER_LIBRARIES glm nlohmann tl fast_float)
set(KINEMA_HEADER_FILES tiny_gltf.h nanoflann.hpp)

add_library(kinema_third_party INTERFACE)
if(EMSCRIPTEN)
  set(_links ${CMAKE_BINARY_DIR}/third_party_include)
  file(MAKE_DIRECTORY ${_links})
  foreach(lib IN LISTS KINEMA_HEADER_LIBRARIES)
    if(NOT EXISTS /usr/include/${lib})
      message(FATAL_ERROR "/usr/include/${lib} is missing: run scripts/install-deps.sh")
    endif()
    if(NOT EXISTS ${_links}/${lib})
      file(CREATE_LINK /usr/include/${lib} ${_links}/${lib} SYMBOLIC)
    endif()
  endforeach()
  foreach(header IN LISTS KINEMA_HEADER_FILES)
    if(NOT EXISTS /usr/include/${header})
      message(FATAL_ERROR "/usr/include/${header} is missing: run scripts/install-deps.sh")
    endif()
    if(NOT EXISTS ${_links}/${header})
      file(CREATE_LINK /usr/include/${header} ${_links}/${header} SYMBOLIC)
    endif()
  endforeach()
  target_include_directories(kinema_third_party SYSTEM INTERFACE ${_links})
else()
  foreach(header glm/glm.hpp nlohmann/json.hpp tl/expected.hpp tiny_gltf.h nanoflann.hpp fast_float/fast_float.h)
    find_path(_found ${header})
    if(NOT _found)
      message(FATAL_ERROR "${header} not found: run scripts/install-deps.sh")
    endif()
    unset(_found CACHE)
  endforeach()
endif()
# GLM: radians everywhere, and its experimental extensions (quaternion helpers) allowed.
target_compile_definitions(kinema_third_party INTERFACE GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL
                           GLM_FORCE_CTOR_INIT)

if(KINEMA_BUILD_TESTS)
  if(EMSCRIPTEN)
    set(gtest_disable_pthreads ON CACHE BOOL "" FORCE)
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
    add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
  else()
    find_package(GTest REQUIRED)
  endif()
endif()

if(NOT EMSCRIPTEN)
  if(KINEMA_BUILD_APPS)
    find_path(KINEMA_CLI11_DIR CLI/CLI.hpp REQUIRED)
  endif()
  if(KINEMA_BUILD_BENCH)
    find_package(benchmark REQUIRED)
  endif()
endif()

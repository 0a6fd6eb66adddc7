# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
cmake_minimum_required(VERSION 3.25)
project(kinema VERSION 0.1.0 DESCRIPTION "Animation and physically based motion for native and the web" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(KINEMA_BUILD_TESTS "Build the unit tests" ON)
option(KINEMA_BUILD_APPS "Build the kinema command-line tool (native only)" ON)
option(KINEMA_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(KINEMA_BUILD_WEB "Build the embind module for the browser studio (wasm only)" ON)
option(KINEMA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KINEMA_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(KINEMA_UNITY_BUILD "Compile each test executable and the kinema tool as one or a few translation units (faster builds)" ON)
option(KINEMA_UNITY_LIBRARIES "Compile the libraries' sources four to a translation unit (the sanitizer and wasm presets: faster builds)" OFF)
option(KINEMA_WASM_SIMD "Let the wasm build use 128-bit SIMD (without the SLP vectoriser, see docs/build.md)" ON)
option(KINEMA_WASM_THREADS "Build the wasm libraries with -pthread (the studio's threaded fluid module, kinema_fluid_mt)" OFF)
set(KINEMA_WASM_BUILD_DIR "" CACHE PATH "A wasm build folder whose results the native tests compare with")

include(cmake/KinemaSettings.cmake)
include(cmake/KinemaDependencies.cmake)

add_subdirectory(src)

if(KINEMA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(KINEMA_BUILD_APPS AND NOT EMSCRIPTEN)
  add_subdirectory(apps/kinema)
endif()

if(KINEMA_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(KINEMA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(KINEMA_BUILD_WEB AND EMSCRIPTEN)
  add_subdirectory(web/bindings)
endif()

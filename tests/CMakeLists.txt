# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
# One test executable per module. Natively each test case is its own CTest test; under Emscripten
# the executable is a .cjs script that ctest runs under node (CMAKE_CROSSCOMPILING_EMULATOR).
include(GoogleTest)

function(kinema_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(KINEMA_UNITY_BUILD)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
  if(EMSCRIPTEN)
    set_target_properties(${name} PROPERTIES SUFFIX ".cjs")
    # -O1 at link: the objects are compiled at -O3 as everywhere; -O3 at link adds binaryen's wasm-opt
    # passes, which took 15-45 s per test executable (5 minutes of CI) for a few percent of speed.
    target_link_options(${name} PRIVATE -sENVIRONMENT=node -sEXIT_RUNTIME=1 -sNODERAWFS=1 -O1)
    add_test(NAME ${name} COMMAND ${name})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

kinema_add_test_suite(kinema_core_tests
  SOURCES core/assert_test.cpp core/portable_math_test.cpp core/random_test.cpp core/result_test.cpp core/task_test.cpp
          core/triangle_mesh_test.cpp
  DEPENDS kinema::core)

kinema_add_test_suite(kinema_curve_tests
  SOURCES curve/arc_length_test.cpp curve/bezier_test.cpp curve/bspline_test.cpp curve/catmull_rom_test.cpp
          curve/convert_test.cpp curve/frames_test.cpp curve/hermite_test.cpp curve/linear_test.cpp
          curve/polynomial_test.cpp curve/spline_test.cpp
  DEPENDS kinema::curve)

# The same curve samples hashed by the native and the wasm build: the two must agree bit for bit.
add_executable(kinema_sample_hash tools/sample_hash.cpp tools/curve_sample_hash.cpp)
target_link_libraries(kinema_sample_hash PRIVATE kinema::curve)
if(EMSCRIPTEN)
  set_target_properties(kinema_sample_hash PROPERTIES SUFFIX ".cjs")
  target_link_options(kinema_sample_hash PRIVATE -sENVIRONMENT=node -sEXIT_RUNTIME=1)
elseif(KINEMA_WASM_BUILD_DIR)
  add_test(NAME native_and_wasm_give_identical_curve_samples
           COMMAND ${CMAKE_COMMAND} -DNATIVE=$<TARGET_FILE:kinema_sample_hash>
                   -DWASM=${KINEMA_WASM_BUILD_DIR}/tests/kinema_sample_hash.cjs
                   -P ${PROJECT_SOURCE_DIR}/tests/tools/compare_hashes.cmake)
endif()

kinema_add_test_suite(kinema_anim_tests
  SOURCES anim/clip_json_test.cpp anim/color_rotation_test.cpp anim/easing_test.cpp anim/gltf_test.cpp
          anim/path_motion_test.cpp anim/playback_test.cpp anim/track_test.cpp
  DEPENDS kinema::anim)
# The glTF reference samples live in ../shared/data beside the checkout (never copied in).
set(KINEMA_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "The shared test data (glTF, BVH)")
target_compile_definitions(kinema_anim_tests PRIVATE KINEMA_SHARED_DATA_DIR="${KINEMA_SHARED_DATA_DIR}"
                                                   KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Compares `kinema sample` output with a three.js reference file (used by the command-line tests).
if(NOT EMSCRIPTEN)
  add_executable(kinema_compare_samples tools/compare_samples.cpp)
  target_link_libraries(kinema_compare_samples PRIVATE kinema_third_party)
endif()

kinema_add_test_suite(kinema_particles_tests
  SOURCES particles/collide_test.cpp particles/forces_test.cpp particles/integrate_test.cpp particles/scene_test.cpp
          particles/store_test.cpp particles/system_test.cpp
  DEPENDS kinema::particles)
target_compile_definitions(kinema_particles_tests PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Every shipped particle scene run by the native and the wasm build: the same particles, bit for bit.
add_executable(kinema_particle_hash tools/particle_hash.cpp)
target_link_libraries(kinema_particle_hash PRIVATE kinema::particles)
set(KINEMA_HASHED_SCENES cloth fire fireworks fountain rope smoke snow)
list(TRANSFORM KINEMA_HASHED_SCENES PREPEND "${PROJECT_SOURCE_DIR}/scenes/")
list(TRANSFORM KINEMA_HASHED_SCENES APPEND ".json")
if(EMSCRIPTEN)
  set_target_properties(kinema_particle_hash PROPERTIES SUFFIX ".cjs")
  target_link_options(kinema_particle_hash PRIVATE -sENVIRONMENT=node -sEXIT_RUNTIME=1 -sNODERAWFS=1 -sALLOW_MEMORY_GROWTH=1)
elseif(KINEMA_WASM_BUILD_DIR)
  string(REPLACE ";" "," scene_list "${KINEMA_HASHED_SCENES}")
  add_test(NAME native_and_wasm_give_identical_particles
           COMMAND ${CMAKE_COMMAND} -DNATIVE=$<TARGET_FILE:kinema_particle_hash>
                   -DWASM=${KINEMA_WASM_BUILD_DIR}/tests/kinema_particle_hash.cjs -DARGS=${scene_list} -DWHAT=particles
                   -P ${PROJECT_SOURCE_DIR}/tests/tools/compare_hashes.cmake)
endif()

kinema_add_test_suite(kinema_sph_tests
  SOURCES sph/fluid_test.cpp sph/kernels_test.cpp sph/neighbours_test.cpp sph/scene_test.cpp
  DEPENDS kinema::sph)
target_compile_definitions(kinema_sph_tests PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

kinema_add_test_suite(kinema_surface_tests
  SOURCES surface/marching_cubes_test.cpp surface/particle_surface_test.cpp
  DEPENDS kinema::surface)

kinema_add_test_suite(kinema_skeleton_tests
  SOURCES skeleton/ik_test.cpp skeleton/skeleton_test.cpp skeleton/skin_test.cpp
  DEPENDS kinema::skeleton)
target_compile_definitions(kinema_skeleton_tests PRIVATE KINEMA_SHARED_DATA_DIR="${KINEMA_SHARED_DATA_DIR}" KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

kinema_add_test_suite(kinema_mocap_tests
  SOURCES mocap/bvh_test.cpp mocap/cleanup_test.cpp mocap/retarget_test.cpp mocap/walk_test.cpp
  DEPENDS kinema::mocap)
target_compile_definitions(kinema_mocap_tests PRIVATE KINEMA_SHARED_DATA_DIR="${KINEMA_SHARED_DATA_DIR}" KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

kinema_add_test_suite(kinema_morph_tests
  SOURCES morph/blend_shapes_test.cpp morph/live_link_test.cpp morph/markers_test.cpp morph/solve_test.cpp
  DEPENDS kinema::morph)
target_compile_definitions(kinema_morph_tests PRIVATE KINEMA_SHARED_DATA_DIR="${KINEMA_SHARED_DATA_DIR}" KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

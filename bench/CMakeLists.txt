# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
# Micro-benchmarks (Google Benchmark, native only). The wasm side is web/bench/, which runs the same
# loops in the studio's module beside the bezier-js peer; scripts/bench.sh runs both.
if(EMSCRIPTEN)
  return()
endif()
add_executable(kinema_curve_bench curve_bench.cpp)
target_link_libraries(kinema_curve_bench PRIVATE kinema::curve benchmark::benchmark)
add_executable(kinema_anim_bench anim_bench.cpp)
target_link_libraries(kinema_anim_bench PRIVATE kinema::anim benchmark::benchmark)
add_executable(kinema_anim_probe anim_probe.cpp)
target_link_libraries(kinema_anim_probe PRIVATE kinema::anim)
add_executable(kinema_skeleton_bench skeleton_bench.cpp)
target_link_libraries(kinema_skeleton_bench PRIVATE kinema::skeleton benchmark::benchmark)
add_executable(kinema_mocap_bench mocap_bench.cpp)
target_link_libraries(kinema_mocap_bench PRIVATE kinema::mocap benchmark::benchmark)
set(KINEMA_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "The shared test data (glTF, BVH)")
target_compile_definitions(kinema_mocap_bench PRIVATE KINEMA_SHARED_DATA_DIR="${KINEMA_SHARED_DATA_DIR}" KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(kinema_morph_bench morph_bench.cpp)
target_link_libraries(kinema_morph_bench PRIVATE kinema::morph benchmark::benchmark)
target_compile_definitions(kinema_morph_bench PRIVATE KINEMA_SHARED_DATA_DIR="${KINEMA_SHARED_DATA_DIR}")
add_executable(kinema_particles_bench particles_bench.cpp)
target_link_libraries(kinema_particles_bench PRIVATE kinema::particles benchmark::benchmark)
target_compile_definitions(kinema_particles_bench PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(kinema_integrator_error integrator_error.cpp)
target_link_libraries(kinema_integrator_error PRIVATE kinema::particles)
add_executable(kinema_sph_bench sph_bench.cpp)
target_link_libraries(kinema_sph_bench PRIVATE kinema::sph benchmark::benchmark)

# The fluid's validation runs (dam break against Martin and Moyce, hydrostatic column); CSV for
# scripts/plot-sph-validation.mjs. Not a test: minutes per run.
add_executable(kinema_sph_validation sph_validation.cpp)
target_link_libraries(kinema_sph_validation PRIVATE kinema::sph)
add_executable(kinema_surface_bench surface_bench.cpp)
target_link_libraries(kinema_surface_bench PRIVATE kinema::surface benchmark::benchmark)
# Its peers, VTK and OpenVDB from Debian (benchmark-only: apt-get install libvtk9-dev libopenvdb-dev),
# compiled in with -DKINEMA_BENCH_PEERS=ON where installed (docs/benchmarks.md, "Fluid surfaces"); off by
# default, so that CI and users never compile them (a few minutes of two cores).
option(KINEMA_BENCH_PEERS "Build the surface benchmark's VTK and OpenVDB peers where they are installed" OFF)
if(KINEMA_BENCH_PEERS)
  find_package(VTK 9 QUIET COMPONENTS CommonCore CommonDataModel FiltersCore)
  if(VTK_FOUND)
    target_sources(kinema_surface_bench PRIVATE surface_peers_vtk.cpp)
    # VTK 9.1's vtkSMPTools.h declares a constructor by its template-id, which C++20 refuses.
    set_source_files_properties(surface_peers_vtk.cpp PROPERTIES COMPILE_OPTIONS -std=c++17)
    target_link_libraries(kinema_surface_bench PRIVATE ${VTK_LIBRARIES})
    target_compile_definitions(kinema_surface_bench PRIVATE KINEMA_BENCH_VTK=1)
  endif()
  # (the library directly: Debian's FindOpenVDB.cmake also wants Boost's iostreams package)
  find_library(KINEMA_OPENVDB_LIBRARY openvdb)
  find_path(KINEMA_OPENVDB_INCLUDE openvdb/openvdb.h)
  find_package(TBB QUIET)
  find_library(KINEMA_IMATH_LIBRARY NAMES Imath-3_1 Imath)  # its half type, used by OpenVDB's headers
  if(KINEMA_OPENVDB_LIBRARY AND KINEMA_OPENVDB_INCLUDE AND KINEMA_IMATH_LIBRARY AND TBB_FOUND)
    set(OpenVDB_FOUND TRUE)
    target_sources(kinema_surface_bench PRIVATE surface_peers_openvdb.cpp)
    target_include_directories(kinema_surface_bench SYSTEM PRIVATE ${KINEMA_OPENVDB_INCLUDE})
    target_link_libraries(kinema_surface_bench PRIVATE ${KINEMA_OPENVDB_LIBRARY} ${KINEMA_IMATH_LIBRARY} TBB::tbb)
    target_compile_definitions(kinema_surface_bench PRIVATE KINEMA_BENCH_OPENVDB=1)
  endif()
  message(STATUS "Surface benchmark peers: VTK ${VTK_FOUND}, OpenVDB ${OpenVDB_FOUND}")
endif()

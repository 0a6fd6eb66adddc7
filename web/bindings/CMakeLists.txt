# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
# The engine for JavaScript: one ES module (kinema_web.mjs + kinema_web.wasm) that the studio, the
# node binding tests and the wasm benchmarks all load.
if(KINEMA_WASM_THREADS)
  # The studio's fluid page on a cross-origin isolated page: the fluid bindings alone, on threads.
  # A pool of 3 workers is started with the module (a thread started later would need the browser's
  # event loop, which a blocked caller never returns to), so a world takes at most 4 threads.
  # Built from the sources the fluid needs (core, the particle store, sph, surface), not by linking kinema::sph:
  # its dependencies (particles, anim with tinygltf, curve) would be compiled a second time, with
  # atomics, for nothing the fluid calls (about 5 minutes of the CI's 2 cores).
  set(_fluid_sources fluid_bindings.cpp ${PROJECT_SOURCE_DIR}/src/particles/store.cpp)
  foreach(_lib kinema_core kinema_sph kinema_surface)
    get_target_property(_src ${_lib} SOURCES)
    get_target_property(_dir ${_lib} SOURCE_DIR)
    list(TRANSFORM _src PREPEND ${_dir}/)
    list(APPEND _fluid_sources ${_src})
  endforeach()
  add_executable(kinema_fluid_mt ${_fluid_sources})
  target_include_directories(kinema_fluid_mt PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(kinema_fluid_mt PRIVATE kinema_settings kinema_third_party)
  set_target_properties(kinema_fluid_mt PROPERTIES SUFFIX ".mjs" RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/web)
  target_link_options(kinema_fluid_mt PRIVATE --bind -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createKinemaFluid
                      -sALLOW_MEMORY_GROWTH=1 -sENVIRONMENT=web,worker,node -sFILESYSTEM=0 -sPTHREAD_POOL_SIZE=3
                      -Wno-pthreads-mem-growth)
  # Into web/public/mt/ (ignored by git), which Vite serves and copies as they are: bundled, the
  # module's own URL would be the page's chunk, and its workers would load the whole page.
  add_custom_command(TARGET kinema_fluid_mt POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_SOURCE_DIR}/web/public/mt
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_BINARY_DIR}/web/kinema_fluid_mt.mjs ${CMAKE_BINARY_DIR}/web/kinema_fluid_mt.wasm
            ${CMAKE_BINARY_DIR}/web/kinema_fluid_mt.worker.js ${PROJECT_SOURCE_DIR}/web/public/mt/
    VERBATIM)
  return()
endif()

add_executable(kinema_web anim_bindings.cpp curve_bindings.cpp particles_bindings.cpp fluid_bindings.cpp skeleton_bindings.cpp mocap_bindings.cpp morph_bindings.cpp bench_bindings.cpp ${PROJECT_SOURCE_DIR}/tests/tools/curve_sample_hash.cpp)
target_include_directories(kinema_web PRIVATE ${PROJECT_SOURCE_DIR}/tests/tools ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(kinema_web PRIVATE kinema::anim kinema::particles kinema::skeleton kinema::mocap kinema::morph kinema::sph kinema::surface)
set_target_properties(kinema_web PROPERTIES SUFFIX ".mjs" RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/web)
target_link_options(kinema_web PRIVATE --bind -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createKinema
                    -sALLOW_MEMORY_GROWTH=1 -sENVIRONMENT=web,worker,node -sFILESYSTEM=0)

# The studio imports the module from web/src/generated/ (ignored by git), where Vite finds both files.
# A second wasm build (the benchmarks' one without SIMD) turns the copy off.
option(KINEMA_WEB_TO_STUDIO "Copy the web module into web/src/generated for the studio" ON)
if(KINEMA_WEB_TO_STUDIO)
  add_custom_command(TARGET kinema_web POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_SOURCE_DIR}/web/src/generated
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_BINARY_DIR}/web/kinema_web.mjs ${CMAKE_BINARY_DIR}/web/kinema_web.wasm
            ${PROJECT_SOURCE_DIR}/web/src/generated/
    VERBATIM)
endif()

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

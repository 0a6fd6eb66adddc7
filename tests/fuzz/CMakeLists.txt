# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
# libFuzzer targets (built by the sanitize preset; scripts/fuzz.sh runs them over a seed corpus).
add_executable(kinema_anim_fuzz anim_fuzz.cpp)
target_link_libraries(kinema_anim_fuzz PRIVATE kinema::anim kinema::skeleton kinema::mocap kinema::morph)
target_link_options(kinema_anim_fuzz PRIVATE -fsanitize=fuzzer)
add_executable(kinema_particles_fuzz particles_fuzz.cpp)
target_link_libraries(kinema_particles_fuzz PRIVATE kinema::particles kinema::sph)
target_link_options(kinema_particles_fuzz PRIVATE -fsanitize=fuzzer)

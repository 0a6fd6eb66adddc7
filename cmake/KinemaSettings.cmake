# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
# Compiler settings shared by every target.

# Native and wasm results must agree bit for bit: no fused multiply-add contraction natively
# (wasm has no FMA), and no fast-math anywhere.
add_library(kinema_settings INTERFACE)
# -fno-math-errno lets sqrt compile to one instruction (and vectorise); no result changes.
target_compile_options(kinema_settings INTERFACE -ffp-contract=off -fno-math-errno -Wall -Wextra -Wpedantic -Wshadow)
# Asserts are on in Debug and RelWithDebInfo (CMake defines NDEBUG for RelWithDebInfo too).
target_compile_definitions(kinema_settings INTERFACE
  $<$<CONFIG:Debug,RelWithDebInfo>:KINEMA_ENABLE_ASSERTS=1>)

if(KINEMA_SANITIZE)
  target_compile_options(kinema_settings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(kinema_settings INTERFACE -fsanitize=address,undefined)
endif()

if(KINEMA_FUZZ)
  # Coverage for libFuzzer in every library; the fuzz targets link the fuzzer's main.
  target_compile_options(kinema_settings INTERFACE -fsanitize=fuzzer-no-link)
endif()

if(EMSCRIPTEN)
  # Native wasm exception handling (zero cost when nothing throws), for every target, GoogleTest
  # included: Result<T> is the error path, but the task system and the tests rely on exceptions.
  add_compile_options(-fwasm-exceptions)
  add_link_options(-fwasm-exceptions)
  if(KINEMA_WASM_SIMD)
    # clang 14 SLP-vectorises a Gauss-Legendre sum over de Casteljau evaluations wrongly (docs/build.md);
    # the loop vectoriser is kept.
    target_compile_options(kinema_settings INTERFACE -msimd128 -fno-slp-vectorize)
    # Saturating float-to-int conversions (every engine since 2019): without them each conversion
    # is a range-checked call sequence.
    target_compile_options(kinema_settings INTERFACE -mnontrapping-fptoint)
    target_link_options(kinema_settings INTERFACE -msimd128)
  endif()
  target_link_options(kinema_settings INTERFACE -sALLOW_MEMORY_GROWTH=1)
  if(KINEMA_WASM_THREADS)
    # Threads in wasm: shared memory and Web Workers, so every object file needs atomics (-pthread);
    # the module then loads only on a cross-origin isolated page (docs/build.md).
    target_compile_options(kinema_settings INTERFACE -pthread)
    target_link_options(kinema_settings INTERFACE -pthread)
  endif()
else()
  find_package(Threads REQUIRED)
  target_link_libraries(kinema_settings INTERFACE Threads::Threads)
endif()

# Every library target gets the same shape: kinema_<module> with the alias kinema::<module>.
function(kinema_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(kinema_${name} STATIC ${ARG_SOURCES})
  add_library(kinema::${name} ALIAS kinema_${name})
  target_include_directories(kinema_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include
                             PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(kinema_${name} PUBLIC kinema_settings ${ARG_DEPENDS})
  if(KINEMA_UNITY_LIBRARIES)
    set_target_properties(kinema_${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
  endif()
endfunction()

# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
# Runs a hash program of the native build (NATIVE) and of the wasm build (WASM, under node), with
# the comma-separated ARGS if given, and fails unless both print the same (WHAT names the results).
if(NOT EXISTS "${WASM}")
  message(FATAL_ERROR "the wasm build's ${WASM} is missing: build the wasm preset first")
endif()
if(NOT DEFINED WHAT)
  set(WHAT "curve samples")
endif()
string(REPLACE "," ";" args "${ARGS}")
execute_process(COMMAND "${NATIVE}" ${args} OUTPUT_VARIABLE native_hash RESULT_VARIABLE native_rc OUTPUT_STRIP_TRAILING_WHITESPACE)
execute_process(COMMAND node --no-experimental-fetch "${WASM}" ${args} OUTPUT_VARIABLE wasm_hash RESULT_VARIABLE wasm_rc OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT native_rc EQUAL 0 OR NOT wasm_rc EQUAL 0)
  message(FATAL_ERROR "a hash program failed (native ${native_rc}, wasm ${wasm_rc})")
endif()
message(STATUS "native:\n${native_hash}\nwasm:\n${wasm_hash}")
if(NOT native_hash STREQUAL wasm_hash OR native_hash STREQUAL "")
  message(FATAL_ERROR "native and wasm ${WHAT} differ:\nnative:\n${native_hash}\nwasm:\n${wasm_hash}")
endif()

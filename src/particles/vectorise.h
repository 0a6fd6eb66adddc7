// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Attributes for the particle kernels (loops over columns that the compiler vectorises).
//
// KINEMA_WIDE_CLONES: natively on x86-64 Linux with GCC, each kernel is compiled twice, for the
// x86-64 baseline (SSE2, 4 floats) and for AVX2 (8 floats), and the loader picks the one the CPU
// runs (GCC's target_clones, an ifunc). The results are the same bits: every operation is a
// separately rounded IEEE +, -, *, / or sqrt (the build has -ffp-contract=off, so no FMA), only
// more of them at once. Elsewhere (clang, wasm) it is empty.
//
// KINEMA_SELECTS_VECTORISE: GCC keeps a branch for a select between computed floats under
// trapping-math (the default), which no result here depends on; clang vectorises the selects as they are.
// A function with it does not inline functions without it (std::sqrt, lambdas): keep such kernels
// to plain arithmetic.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define KINEMA_WIDE_CLONES __attribute__((target_clones("avx2", "default")))
#define KINEMA_SELECTS_VECTORISE __attribute__((optimize("no-trapping-math")))
#elif defined(__GNUC__) && !defined(__clang__)
#define KINEMA_WIDE_CLONES
#define KINEMA_SELECTS_VECTORISE __attribute__((optimize("no-trapping-math")))
#else
#define KINEMA_WIDE_CLONES
#define KINEMA_SELECTS_VECTORISE
#endif

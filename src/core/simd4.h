// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Four float lanes for the hot loops that clang 14's wasm vectoriser leaves scalar (it is switched
// off for a miscompile, docs/build.md): SSE natively, SIMD128 in wasm, and a scalar fallback. Only
// add and multiply, each lane one IEEE operation, so a loop written lane by lane in the scalar
// form's order gives the same bits in every build (internal).
#if defined(__wasm_simd128__)
#include <wasm_simd128.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace kinema::simd {

#if defined(__wasm_simd128__)
using F4 = v128_t;
inline F4 load4(const float* p) noexcept { return wasm_v128_load(p); }
inline void store4(float* p, F4 v) noexcept { wasm_v128_store(p, v); }
inline F4 add4(F4 a, F4 b) noexcept { return wasm_f32x4_add(a, b); }
inline F4 mul4(F4 a, F4 b) noexcept { return wasm_f32x4_mul(a, b); }
inline F4 splat4(float x) noexcept { return wasm_f32x4_splat(x); }
#elif defined(__SSE2__)
using F4 = __m128;
inline F4 load4(const float* p) noexcept { return _mm_loadu_ps(p); }
inline void store4(float* p, F4 v) noexcept { _mm_storeu_ps(p, v); }
inline F4 add4(F4 a, F4 b) noexcept { return _mm_add_ps(a, b); }
inline F4 mul4(F4 a, F4 b) noexcept { return _mm_mul_ps(a, b); }
inline F4 splat4(float x) noexcept { return _mm_set1_ps(x); }
#else
struct F4 {
  float v[4];
};
inline F4 load4(const float* p) noexcept { return {{p[0], p[1], p[2], p[3]}}; }
inline void store4(float* p, F4 a) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = a.v[i];
}
inline F4 add4(F4 a, F4 b) noexcept { return {{a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2], a.v[3] + b.v[3]}}; }
inline F4 mul4(F4 a, F4 b) noexcept { return {{a.v[0] * b.v[0], a.v[1] * b.v[1], a.v[2] * b.v[2], a.v[3] * b.v[3]}}; }
inline F4 splat4(float x) noexcept { return {{x, x, x, x}}; }
#endif

}  // namespace kinema::simd

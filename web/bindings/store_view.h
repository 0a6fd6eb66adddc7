// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// A particle store's column by name as a Float32Array view over the store's own memory (capacity()
// floats, the live particles first), or null for an unknown name: the particle and fluid worlds'
// column() for the studio. A view is valid until the store's buffers move (a sort that swaps them, a
// wasm memory growth): ask again after every step.
#include <emscripten/val.h>

#include <string>

#include "kinema/particles/store.h"

namespace kinema::web {

inline emscripten::val store_column_view(const particles::ParticleStore& store, const std::string& name) {
  const int index = store.find_column(name);
  if (index < 0) return emscripten::val::null();
  return emscripten::val(emscripten::typed_memory_view(store.capacity(), store.column_data(static_cast<std::size_t>(index))));
}

}  // namespace kinema::web

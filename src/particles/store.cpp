// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/particles/store.h"

#include <limits>
#include <new>

#include "kinema/core/assert.h"

namespace kinema::particles {
namespace {
const char* const kNames[] = {"position_x", "position_y", "position_z", "velocity_x", "velocity_y",
                              "velocity_z", "age",        "lifetime",   "mass",       "color_r",
                              "color_g",    "color_b",    "color_a",    "size",       "rotation"};
static_assert(sizeof(kNames) / sizeof(kNames[0]) == static_cast<std::size_t>(Column::Count));
}  // namespace

Result<ParticleStore> ParticleStore::create(std::size_t capacity) {
  if (capacity < 1 || capacity > (std::size_t{1} << 28)) {
    return fail("capacity: expected 1 to 268435456 particles, found " + std::to_string(capacity));
  }
  ParticleStore s;
  s.capacity_ = capacity;
  try {
    for (const char* name : kNames) {
      s.columns_.emplace_back(capacity, 0.0F);
      s.names_.emplace_back(name);
    }
  } catch (const std::bad_alloc&) {
    return fail("capacity: not enough memory for " + std::to_string(capacity) + " particles (" +
                std::to_string(capacity * 4 * s.names_.size() / (1024 * 1024)) + " MB of columns so far)");
  }
  return s;
}

Result<std::size_t> ParticleStore::add_column(const std::string& name) {
  if (size_ > 0) return fail("columns: " + name + " must be added before the first particle");
  if (name.empty() || find_column(name) >= 0) return fail("columns: \"" + name + "\" is empty or taken");
  columns_.emplace_back(capacity_, 0.0F);
  names_.push_back(name);
  return columns_.size() - 1;
}

int ParticleStore::find_column(const std::string& name) const noexcept {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::pair<std::size_t, std::size_t> ParticleStore::spawn(std::size_t n) noexcept {
  const std::size_t first = size_;
  const std::size_t count = std::min(n, capacity_ - size_);
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    float fill = 0.0F;
    if (c == static_cast<std::size_t>(Column::Mass) || c == static_cast<std::size_t>(Column::ColorR) ||
        c == static_cast<std::size_t>(Column::ColorG) || c == static_cast<std::size_t>(Column::ColorB) ||
        c == static_cast<std::size_t>(Column::ColorA)) {
      fill = 1.0F;
    }
    if (c == static_cast<std::size_t>(Column::Lifetime)) fill = std::numeric_limits<float>::infinity();
    std::fill(columns_[c].begin() + static_cast<std::ptrdiff_t>(first),
              columns_[c].begin() + static_cast<std::ptrdiff_t>(first + count), fill);
  }
  size_ += count;
  return {first, count};
}

void ParticleStore::permute(std::span<const std::uint32_t> order) {
  KINEMA_ASSERT(order.size() == size_, "permute needs one index per live particle");
  scratch_.resize(capacity_);
  for (auto& col : columns_) {
    const float* from = col.data();
    float* to = scratch_.data();
    for (std::size_t k = 0; k < size_; ++k) to[k] = from[order[k]];
    col.swap(scratch_);  // the old column becomes the next column's scratch
  }
}

void ParticleStore::kill(std::size_t i) noexcept {
  if (i >= size_) return;
  const std::size_t last = size_ - 1;
  for (auto& col : columns_) col[i] = col[last];
  size_ = last;
}

void ParticleStore::kill_all(std::span<const std::uint32_t> ascending) noexcept {
  // The same moves as kill() from the highest index down, planned once and then applied column by
  // column: each column's writes stay within one array instead of touching every column per particle.
  moves_.clear();
  std::size_t size = size_;
  for (auto it = ascending.rbegin(); it != ascending.rend(); ++it) {
    if (*it >= size) continue;
    const std::size_t last = size - 1;
    if (*it != last) moves_.push_back({*it, static_cast<std::uint32_t>(last)});
    size = last;
  }
  for (auto& col : columns_) {
    float* c = col.data();
    for (const auto& [to, from] : moves_) c[to] = c[from];
  }
  size_ = size;
}

std::size_t ParticleStore::kill_expired() noexcept {
  const float* age = columns_[static_cast<std::size_t>(Column::Age)].data();
  const float* life = columns_[static_cast<std::size_t>(Column::Lifetime)].data();
  std::size_t died = 0;
  for (std::size_t i = 0; i < size_;) {
    if (age[i] >= life[i]) {
      kill(i);
      ++died;
    } else {
      ++i;
    }
  }
  return died;
}

}  // namespace kinema::particles

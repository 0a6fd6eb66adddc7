// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// The particle store: one structure of arrays per system with a fixed capacity. Live particles are
// packed at the front (indices 0 .. size() - 1); a particle that dies is replaced by the last live
// one, so every column stays dense and nothing is allocated after construction. Every column,
// built-in or added by a user, is permuted together (kill, and later the spatial sort), so no
// module can forget to move its own data.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "kinema/core/result.h"

namespace kinema::particles {

/// The built-in columns, each a float per particle.
enum class Column : std::uint8_t {
  PositionX, PositionY, PositionZ,  ///< World space, metres.
  VelocityX, VelocityY, VelocityZ,  ///< Metres per second.
  Age,                              ///< Seconds since birth.
  Lifetime,                         ///< Seconds; the particle dies when age >= lifetime.
  Mass,                             ///< Kilograms (> 0).
  ColorR, ColorG, ColorB, ColorA,   ///< Linear RGB and alpha.
  Size,                             ///< Metres (sprite diameter).
  Rotation,                         ///< Radians (sprite rotation).
  Count
};

/// Raw pointers to the six position and velocity columns (valid until particles are added or removed).
struct Kinematics {
  float *px, *py, *pz, *vx, *vy, *vz;
};

class ParticleStore {
 public:
  /// A store for at most `capacity` particles (1 .. 2^28).
  static Result<ParticleStore> create(std::size_t capacity);

  /// Adds a user column (a float per particle, zero for new particles); returns its index, to be
  /// used with column(). Only before the first particle is added.
  Result<std::size_t> add_column(const std::string& name);
  /// The index of a column by name ("position_x", ..., or a user column), or -1.
  [[nodiscard]] int find_column(const std::string& name) const noexcept;

  /// Adds up to n particles (fewer when the store is full) with every column zero, except mass 1,
  /// lifetime infinite and colour opaque white; returns the index of the first and how many.
  std::pair<std::size_t, std::size_t> spawn(std::size_t n) noexcept;
  /// Removes particle i, moving the last live particle into its place (every column).
  void kill(std::size_t i) noexcept;
  /// Removes every particle with age >= lifetime; returns how many died.
  std::size_t kill_expired() noexcept;
  /// Removes the particles at these indices (ascending, distinct, below size()), from the highest
  /// down: each is replaced by the last live particle, which is never one of those still to go, so
  /// the cost is one move per removed particle and no scan of the store.
  void kill_all(std::span<const std::uint32_t> ascending) noexcept;
  void clear() noexcept { size_ = 0; }
  /// Reorders the live particles, every column together: afterwards particle k is the one that was
  /// at order[k]. `order` must be a permutation of 0 .. size() - 1 (a spatial sort's result).
  void permute(std::span<const std::uint32_t> order);

  [[nodiscard]] std::span<float> column(Column c) noexcept { return column(static_cast<std::size_t>(c)); }
  [[nodiscard]] std::span<const float> column(Column c) const noexcept { return column(static_cast<std::size_t>(c)); }
  [[nodiscard]] std::span<float> column(std::size_t index) noexcept { return {columns_[index].data(), size_}; }
  [[nodiscard]] std::span<const float> column(std::size_t index) const noexcept { return {columns_[index].data(), size_}; }
  [[nodiscard]] Kinematics kinematics() noexcept {
    return {column(Column::PositionX).data(), column(Column::PositionY).data(), column(Column::PositionZ).data(),
            column(Column::VelocityX).data(), column(Column::VelocityY).data(), column(Column::VelocityZ).data()};
  }
  /// The whole allocation of a column (capacity() floats), for views that outlive a frame's size.
  [[nodiscard]] const float* column_data(std::size_t index) const noexcept { return columns_[index].data(); }

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] std::size_t column_count() const noexcept { return columns_.size(); }
  [[nodiscard]] const std::string& column_name(std::size_t index) const noexcept { return names_[index]; }

  ParticleStore() = default;

 private:
  std::size_t capacity_ = 0;
  std::size_t size_ = 0;
  std::vector<std::vector<float>> columns_;
  std::vector<std::string> names_;
  std::vector<float> scratch_;  // permute's gather target, swapped with each column in turn
  std::vector<std::pair<std::uint32_t, std::uint32_t>> moves_;  // kill_all's plan (to, from); grows to the largest removal, then stays
};

}  // namespace kinema::particles

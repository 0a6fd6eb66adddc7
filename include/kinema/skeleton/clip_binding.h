// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Key-frame clips on skeletons: the anim module samples a clip (or blends a Mixer's layers) into a
// flat buffer of floats; a ClipBinding, made once, says which of those floats are which joint's
// translation, rotation or scale, and writes them into a Pose.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "kinema/anim/clip.h"
#include "kinema/anim/player.h"
#include "kinema/skeleton/skeleton.h"

namespace kinema::skeleton {

/// Which values of a sampled clip or mixer go to which joint. Targets bind by the source file's
/// node index where both have one, else by the joint's name; the property must be "translation",
/// "rotation" or "scale" with 3, 4 and 3 components. Other targets are left out and listed.
class ClipBinding {
 public:
  /// Binds the tracks of a clip (values as Clip::sample writes them).
  static ClipBinding bind(const Skeleton& skeleton, const anim::Clip& clip);
  /// Binds the slots of a mixer (values as Mixer::pose() holds them).
  static ClipBinding bind(const Skeleton& skeleton, const anim::Mixer& mixer);

  /// Writes the bound values into the pose (joints no track animates keep their values: start from
  /// the rest pose). `values` is the buffer the clip or mixer filled.
  void apply(std::span<const float> values, Pose& pose) const noexcept;

  [[nodiscard]] std::size_t bound_count() const noexcept { return entries_.size(); }
  /// The targets that matched no joint or property (morph weights, a node outside the skeleton).
  [[nodiscard]] std::span<const anim::Target> unbound() const noexcept { return unbound_; }

 private:
  struct Entry {
    std::uint32_t offset = 0;  // into the values
    std::uint32_t joint = 0;
    std::uint8_t channel = 0;  // 0 translation, 1 rotation, 2 scale
  };
  std::vector<Entry> entries_;
  std::vector<anim::Target> unbound_;
  void add(const Skeleton& skeleton, const anim::Target& target, std::size_t offset, int components);
};

/// Samples one clip into poses during forward playback: owns the clip's cursor and value buffer,
/// so sample() allocates nothing. The clip and skeleton must outlive it.
class ClipSampler {
 public:
  ClipSampler(const Skeleton& skeleton, const anim::Clip& clip);
  /// The pose at time t (s): the rest pose with every bound track's value.
  void sample(double t, Pose& out);
  [[nodiscard]] const ClipBinding& binding() const noexcept { return binding_; }

 private:
  const Skeleton* skeleton_;
  const anim::Clip* clip_;
  ClipBinding binding_;
  anim::ClipCursor cursor_;
  std::vector<float> values_;
};

}  // namespace kinema::skeleton

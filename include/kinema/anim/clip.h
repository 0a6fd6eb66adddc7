// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Clips: named tracks bound to targets, sampled all at once into one flat buffer of floats.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "kinema/anim/track.h"

namespace kinema::anim {

/// What a track animates: a node (by name, and by index where the file has one) and a property path
/// ("translation", "rotation", "scale", "weights", "color", "alpha", or any name a user picks, such as
/// "material.roughness").
struct Target {
  std::string node;      ///< Node name ("" when the node has none).
  int node_index = -1;   ///< Index in the source file's node list, -1 when there is none.
  std::string property;  ///< Property path.

  friend bool operator==(const Target&, const Target&) = default;
};

/// A named time in a clip, reported by the player when playback crosses it.
struct Marker {
  double time = 0.0;  ///< Seconds from the clip's start.
  std::string name;
};

struct RawChannel {
  Target target;
  RawTrack track;
};

/// An editable clip.
struct RawClip {
  std::string name;
  std::vector<RawChannel> channels;
  std::vector<Marker> markers;
  double duration = -1.0;  ///< Seconds; negative: the last key time of any track.
};

/// A cursor per track, for forward playback of one clip.
struct ClipCursor {
  std::vector<TrackCursor> tracks;
};

/// An immutable clip. Track i writes components(i) floats at offset(i) of the output buffer.
class Clip {
 public:
  /// Builds every track (errors name the channel: "channels[2] (Cube/rotation): keys[1].time: ...").
  static Result<Clip> build(const RawClip& raw);

  /// Samples every track at time t (s) into out (value_count() floats), by binary search.
  void sample(double t, std::span<float> out) const noexcept;
  /// Samples every track at time t, from the cursors of the previous call (forward playback).
  void sample(double t, ClipCursor& cursor, std::span<float> out) const noexcept;

  [[nodiscard]] ClipCursor make_cursor() const { return ClipCursor{std::vector<TrackCursor>(tracks_.size())}; }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] double duration() const noexcept { return duration_; }
  [[nodiscard]] std::size_t track_count() const noexcept { return tracks_.size(); }
  [[nodiscard]] const Track& track(std::size_t i) const noexcept { return tracks_[i]; }
  [[nodiscard]] const Target& target(std::size_t i) const noexcept { return targets_[i]; }
  [[nodiscard]] std::size_t offset(std::size_t i) const noexcept { return offsets_[i]; }
  [[nodiscard]] std::size_t value_count() const noexcept { return offsets_.empty() ? 0 : offsets_.back(); }
  [[nodiscard]] std::span<const Marker> markers() const noexcept { return markers_; }
  /// The track bound to that node name and property, or -1.
  [[nodiscard]] int find(const std::string& node, const std::string& property) const noexcept;

  Clip() = default;

 private:
  std::string name_;
  double duration_ = 0.0;
  std::vector<Track> tracks_;
  std::vector<Target> targets_;
  std::vector<std::size_t> offsets_;  // tracks + 1 entries
  std::vector<Marker> markers_;       // sorted by time
};

}  // namespace kinema::anim

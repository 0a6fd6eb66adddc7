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

/// The current segments of four tracks side by side (structure of arrays, ozz-animation's SoA
/// layout), so that one SIMD instruction interpolates the same component of all four.
struct HotBlock {
  double start[4] = {1.0, 1.0, 1.0, 1.0};  ///< start > end: no segment (the lane takes the slow path).
  double end[4] = {0.0, 0.0, 0.0, 0.0};
  double inv_dt[4] = {0.0, 0.0, 0.0, 0.0};
  double latest_start = 1.0;  ///< max(start): the four lanes are all inside their segments for
  double earliest_end = 0.0;  ///< latest_start <= t < earliest_end (one test instead of eight).
  alignas(16) std::uint32_t cubic[4] = {};     ///< All ones where the lane's segment is a cubic.
  alignas(16) std::uint32_t linear[4] = {};    ///< All ones where it is a straight line.
  alignas(16) std::uint32_t constant[4] = {};  ///< All ones where it is constant.
  alignas(16) std::uint32_t slerp[4] = {};     ///< All ones where it is a rotation's great arc.
  alignas(16) float omega[4] = {};             ///< Slerp: the arc's angle.
  alignas(16) float inv_sin[4] = {};           ///< Slerp: 1 / sin(omega).
  bool normalise[4] = {};                      ///< Normalise the lane's result (rotations).
  alignas(16) float p[4][4][4] = {};           ///< [component][Bernstein value][lane].
};

/// Where forward playback of one clip is: a cursor per track, the current segments of the tracks in
/// blocks of four, and the position in the clip's time-ordered stream of segments.
struct ClipCursor {
  std::vector<TrackCursor> tracks;
  std::vector<HotBlock> blocks;
  std::size_t next = static_cast<std::size_t>(-1);  ///< Next segment record to take; -1: not started.
  double last = 0.0;                                ///< The previous sample time.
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

  [[nodiscard]] ClipCursor make_cursor() const { return ClipCursor{}; }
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
  // Every plain segment of every blocked track as a HotSegment, ordered by start time (the layout of
  // ozz-animation's runtime keys): forward playback takes the records it passes in one sequential
  // sweep, so a track that enters a new segment costs a copy into its block lane, not a search.
  std::vector<HotSegment> records_;
  std::vector<std::size_t> record_base_;  // per track: its first entry in record_of_
  std::vector<std::uint32_t> record_of_;  // per track and segment: index in records_, or -1
  std::vector<std::uint32_t> lane_track_;     // per block lane: the track, or -1 for padding
  std::vector<std::uint8_t> block_components_;  // per block
  std::vector<std::uint32_t> lane_of_track_;  // per track: its block lane, or -1
  std::vector<std::int64_t> lane_offset_;     // per block lane: where its values go, or -1
  std::vector<std::uint8_t> block_contiguous_;  // per block: four full lanes with consecutive outputs
  std::vector<std::uint32_t> unblocked_;      // tracks always sampled one by one

  void restart(double t, ClipCursor& cursor) const noexcept;
};

}  // namespace kinema::anim

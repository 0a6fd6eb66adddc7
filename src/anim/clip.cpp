// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/anim/clip.h"

#include <algorithm>
#include <cmath>

#include "kinema/core/format.h"

namespace kinema::anim {

Result<Clip> Clip::build(const RawClip& raw) {
  Clip clip;
  clip.name_ = raw.name;
  clip.offsets_.push_back(0);
  double end = 0.0;
  for (std::size_t i = 0; i < raw.channels.size(); ++i) {
    const RawChannel& ch = raw.channels[i];
    const std::string where = "channels[" + std::to_string(i) + "] (" +
                              (ch.target.node.empty() ? "node " + std::to_string(ch.target.node_index) : ch.target.node) +
                              "/" + ch.target.property + ")";
    if (ch.target.property.empty()) return fail(where + ": the target has no property");
    for (std::size_t j = 0; j < i; ++j) {
      if (raw.channels[j].target == ch.target) {
        return fail(where + ": channels[" + std::to_string(j) + "] animates the same target");
      }
    }
    auto track = Track::build(ch.track);
    if (!track) return tl::unexpected(track.error().within(where));
    end = std::max(end, track->end_time());
    clip.offsets_.push_back(clip.offsets_.back() + static_cast<std::size_t>(track->components()));
    clip.tracks_.push_back(std::move(*track));
    clip.targets_.push_back(ch.target);
  }
  if (raw.duration >= 0.0 && !std::isfinite(raw.duration)) return fail("duration: not a finite number");
  clip.duration_ = raw.duration >= 0.0 ? raw.duration : end;
  for (std::size_t i = 0; i < raw.markers.size(); ++i) {
    if (!std::isfinite(raw.markers[i].time)) {
      return fail("markers[" + std::to_string(i) + "].time: expected a finite number, found " + to_text(raw.markers[i].time));
    }
  }
  clip.markers_ = raw.markers;
  std::stable_sort(clip.markers_.begin(), clip.markers_.end(), [](const Marker& a, const Marker& b) { return a.time < b.time; });
  return clip;
}

void Clip::sample(double t, std::span<float> out) const noexcept {
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    tracks_[i].sample(t, out.subspan(offsets_[i], offsets_[i + 1] - offsets_[i]));
  }
}

void Clip::sample(double t, ClipCursor& cursor, std::span<float> out) const noexcept {
  if (cursor.tracks.size() != tracks_.size()) cursor.tracks.assign(tracks_.size(), TrackCursor{});
  float* o = out.data();
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    tracks_[i].sample(t, cursor.tracks[i], std::span<float>(o + offsets_[i], offsets_[i + 1] - offsets_[i]));
  }
}

int Clip::find(const std::string& node, const std::string& property) const noexcept {
  for (std::size_t i = 0; i < targets_.size(); ++i) {
    if (targets_[i].node == node && targets_[i].property == property) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace kinema::anim

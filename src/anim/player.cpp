// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/anim/player.h"

#include <algorithm>
#include <cmath>

#include "kinema/anim/rotation.h"

namespace kinema::anim {

void Player::seek(double t) noexcept {
  time_ = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, clip_->duration());
  finished_ = false;
  include_start_ = true;
}

void Player::restart() noexcept {
  playing_ = false;
  finished_ = false;
  loop_ = 0;
  direction_ = 1;
  include_start_ = true;
  time_ = speed_ < 0.0 ? clip_->duration() : 0.0;
}

void Player::fire(double from, double to, bool forward, bool include_start, bool include_end) {
  const auto markers = clip_->markers();
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const std::size_t m = forward ? i : markers.size() - 1 - i;
    const double t = markers[m].time;
    const bool after_start = forward ? (t > from || (include_start && t == from)) : (t < from || (include_start && t == from));
    const bool before_end = forward ? (t < to || (include_end && t == to)) : (t > to || (include_end && t == to));
    if (after_start && before_end) events_.push_back(MarkerEvent{m, loop_});
  }
}

std::span<const MarkerEvent> Player::advance(double dt) {
  events_.clear();
  if (!playing_ || !std::isfinite(dt) || dt == 0.0 || speed_ == 0.0) return events_;
  const double duration = clip_->duration();
  double remaining = std::abs(dt * speed_);
  int dir = (dt * speed_ > 0.0 ? 1 : -1) * direction_;
  if (!(duration > 0.0)) {
    fire(0.0, 0.0, true, true, true);
    playing_ = false;
    finished_ = true;
    return events_;
  }
  // Bounded: a huge dt on a short looping clip stops after many loops instead of spinning.
  for (int guard = 0; guard < 100000 && remaining > 0.0; ++guard) {
    const double boundary = dir > 0 ? duration : 0.0;
    const double distance = std::abs(boundary - time_);
    if (remaining < distance) {
      const double next = time_ + dir * remaining;
      fire(time_, next, dir > 0, include_start_, false);
      include_start_ = false;
      time_ = next;
      break;
    }
    fire(time_, boundary, dir > 0, include_start_, true);
    remaining -= distance;
    time_ = boundary;
    const bool last = mode_ == LoopMode::Once || (repetitions_ >= 0 && loop_ + 1 >= repetitions_);
    if (last) {
      playing_ = false;
      finished_ = true;
      break;
    }
    ++loop_;
    if (mode_ == LoopMode::Repeat) {
      time_ = dir > 0 ? 0.0 : duration;
      include_start_ = true;  // a marker at the start fires again as the next play begins
    } else {
      direction_ = -direction_;
      dir = -dir;
      include_start_ = false;  // the turning point's marker fired on arrival
    }
  }
  return events_;
}

Result<int> Mixer::add(const Clip& clip, double weight, BlendMode mode) {
  Layer layer(clip);
  layer.weight = weight;
  layer.mode = mode;
  layer.values.assign(clip.value_count(), 0.0F);
  for (std::size_t i = 0; i < clip.track_count(); ++i) {
    const Target& target = clip.target(i);
    const Track& track = clip.track(i);
    std::size_t slot = slots_.size();
    for (std::size_t s = 0; s < slots_.size(); ++s) {
      const Target& known = slots_[s].target;
      const bool index_ok = known.node_index < 0 || target.node_index < 0 || known.node_index == target.node_index;
      if (known.node == target.node && known.property == target.property && index_ok) {
        slot = s;
        break;
      }
    }
    if (slot == slots_.size()) {
      Slot made{target, track.type(), track.components(), pose_.size()};
      slots_.push_back(made);
      const bool rotation = track.type() == ValueType::Rotation;
      for (int c = 0; c < track.components(); ++c) {
        const float rest = rotation && c == 3 ? 1.0F : (track.type() == ValueType::Scale ? 1.0F : 0.0F);
        rest_.push_back(rest);
        pose_.push_back(rest);
      }
      accumulated_weight_.push_back(0.0F);
    } else if (slots_[slot].components != track.components() ||
               (slots_[slot].type == ValueType::Rotation) != (track.type() == ValueType::Rotation)) {
      return fail("clip " + clip.name() + ": " + target.node + "/" + target.property + " is a " + to_string(track.type()) +
                  " of " + std::to_string(track.components()) + " components here but a " + to_string(slots_[slot].type) +
                  " of " + std::to_string(slots_[slot].components) + " in an earlier layer");
    }
    layer.slot_of_track.push_back(slot);
  }
  if (mode == BlendMode::Additive) {
    layer.reference.assign(clip.value_count(), 0.0F);
    clip.sample(0.0, layer.reference);
  }
  layers_.push_back(std::move(layer));
  return static_cast<int>(layers_.size() - 1);
}

void Mixer::cross_fade(int from, int to, double duration) {
  fades_.erase(std::remove_if(fades_.begin(), fades_.end(),
                              [&](const Fade& f) { return f.layer == from || f.layer == to; }),
               fades_.end());
  if (!(duration > 0.0)) {
    set_weight(from, 0.0);
    set_weight(to, 1.0);
    return;
  }
  fades_.push_back(Fade{from, weight(from), 0.0, 0.0, duration});
  fades_.push_back(Fade{to, weight(to), 1.0, 0.0, duration});
  player(to).play();
}

std::span<const LayerEvent> Mixer::advance(double dt) {
  events_.clear();
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    for (const MarkerEvent& e : layers_[i].player.advance(dt)) events_.push_back(LayerEvent{static_cast<int>(i), e});
  }
  for (Fade& f : fades_) {
    f.elapsed = std::min(f.duration, f.elapsed + std::abs(dt));
    set_weight(f.layer, f.from + (f.to - f.from) * (f.elapsed / f.duration));
  }
  fades_.erase(std::remove_if(fades_.begin(), fades_.end(), [](const Fade& f) { return f.elapsed >= f.duration; }),
               fades_.end());
  return events_;
}

void Mixer::set_rest(std::size_t slot, std::span<const float> value) noexcept {
  const Slot& s = slots_[slot];
  const std::size_t n = std::min<std::size_t>(value.size(), static_cast<std::size_t>(s.components));
  std::copy(value.begin(), value.begin() + static_cast<std::ptrdiff_t>(n), rest_.begin() + static_cast<std::ptrdiff_t>(s.offset));
}

namespace {
Quat quat_at(const float* q) { return from_xyzw(q[0], q[1], q[2], q[3]); }
void store(const Quat& q, float* out) {
  out[0] = static_cast<float>(q.x);
  out[1] = static_cast<float>(q.y);
  out[2] = static_cast<float>(q.z);
  out[3] = static_cast<float>(q.w);
}
}  // namespace

void Mixer::evaluate() noexcept {
  std::fill(accumulated_weight_.begin(), accumulated_weight_.end(), 0.0F);
  // Override layers: a running weighted average (three.js's PropertyMixer accumulates the same way,
  // lerp for vectors and slerp for quaternions with weight w / (W + w)).
  for (Layer& layer : layers_) {
    if (layer.mode != BlendMode::Override || !(layer.weight > 0.0)) continue;
    layer.player.sample(layer.values);
    const Clip& clip = layer.player.clip();
    for (std::size_t i = 0; i < clip.track_count(); ++i) {
      const Slot& slot = slots_[layer.slot_of_track[i]];
      float& w_acc = accumulated_weight_[layer.slot_of_track[i]];
      const float* v = &layer.values[clip.offset(i)];
      float* out = &pose_[slot.offset];
      const float w = static_cast<float>(layer.weight);
      const float f = w / (w_acc + w);
      if (slot.type == ValueType::Rotation) {
        store(w_acc == 0.0F ? quat_at(v) : slerp_shortest(quat_at(out), quat_at(v), f), out);
      } else {
        for (int c = 0; c < slot.components; ++c) out[c] = w_acc == 0.0F ? v[c] : out[c] + (v[c] - out[c]) * f;
      }
      w_acc += w;
    }
  }
  // Where the override weight is below 1, the rest pose fills it up.
  for (std::size_t s = 0; s < slots_.size(); ++s) {
    const Slot& slot = slots_[s];
    const float w = std::min(accumulated_weight_[s], 1.0F);
    float* out = &pose_[slot.offset];
    const float* rest = &rest_[slot.offset];
    if (w >= 1.0F) continue;
    if (w <= 0.0F) {
      std::copy(rest, rest + slot.components, out);
    } else if (slot.type == ValueType::Rotation) {
      store(slerp_shortest(quat_at(rest), quat_at(out), w), out);
    } else {
      for (int c = 0; c < slot.components; ++c) out[c] = rest[c] + (out[c] - rest[c]) * w;
    }
  }
  // Additive layers on top: v += w (sample - reference); q = q * slerp(1, reference^-1 sample, w).
  for (Layer& layer : layers_) {
    if (layer.mode != BlendMode::Additive || !(layer.weight > 0.0)) continue;
    layer.player.sample(layer.values);
    const Clip& clip = layer.player.clip();
    for (std::size_t i = 0; i < clip.track_count(); ++i) {
      const Slot& slot = slots_[layer.slot_of_track[i]];
      const float* v = &layer.values[clip.offset(i)];
      const float* r = &layer.reference[clip.offset(i)];
      float* out = &pose_[slot.offset];
      if (slot.type == ValueType::Rotation) {
        const Quat delta = glm::inverse(quat_at(r)) * quat_at(v);
        store(glm::normalize(quat_at(out) * slerp_shortest(Quat(1.0, 0.0, 0.0, 0.0), delta, layer.weight)), out);
      } else {
        for (int c = 0; c < slot.components; ++c) out[c] += static_cast<float>(layer.weight) * (v[c] - r[c]);
      }
    }
  }
}

}  // namespace kinema::anim

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Playback of clips: a Player moves one clip's time (play, pause, seek, speed, loops, markers) and a
// Mixer blends several players by weight, cross-fades between them and stacks additive layers, into
// one pose with a slot per target. Results of a step come out as flat event arrays, not callbacks.
#include <cstdint>
#include <span>
#include <vector>

#include "kinema/anim/clip.h"

namespace kinema::anim {

/// What happens at the end of a clip.
enum class LoopMode : std::uint8_t {
  Once,      ///< Stop at the end (or at the start when playing backwards).
  Repeat,    ///< Jump back to the start.
  PingPong,  ///< Turn around.
};

/// A marker that playback crossed.
struct MarkerEvent {
  std::size_t marker = 0;  ///< Index into Clip::markers().
  int loop = 0;            ///< Which repetition (0 for the first play).
};

/// Plays one clip. The clip must outlive the player.
class Player {
 public:
  explicit Player(const Clip& clip) : clip_(&clip), cursor_(clip.make_cursor()) {}

  void play() noexcept {
    if (finished_) restart();
    playing_ = true;
  }
  void pause() noexcept { playing_ = false; }
  /// Back to the first play at time 0 (the end when the speed is negative), paused.
  void restart() noexcept;
  /// Moves to clip time t (clamped to [0, duration]); fires no markers.
  void seek(double t) noexcept;
  /// Playback rate: 1 is real time, 2 twice as fast, negative backwards.
  void set_speed(double speed) noexcept { speed_ = speed; }
  /// Loop behaviour; `repetitions` is how many times the clip plays in all (-1: forever).
  void set_loop(LoopMode mode, int repetitions = -1) noexcept { mode_ = mode; repetitions_ = repetitions; }

  /// Advances by dt seconds of wall time and returns the markers crossed, in order. A marker at the
  /// start fires when a play begins there, one at the end when the play reaches it.
  std::span<const MarkerEvent> advance(double dt);
  /// Samples the clip at the current time into out (clip().value_count() floats), with cursors.
  void sample(std::span<float> out) noexcept { clip_->sample(time_, cursor_, out); }

  [[nodiscard]] double time() const noexcept { return time_; }
  [[nodiscard]] double speed() const noexcept { return speed_; }
  [[nodiscard]] bool playing() const noexcept { return playing_; }
  /// True once a finite number of repetitions has been played out.
  [[nodiscard]] bool finished() const noexcept { return finished_; }
  [[nodiscard]] int loop() const noexcept { return loop_; }
  [[nodiscard]] const Clip& clip() const noexcept { return *clip_; }

 private:
  void fire(double from, double to, bool forward, bool include_start, bool include_end);

  const Clip* clip_;
  ClipCursor cursor_;
  double time_ = 0.0;
  double speed_ = 1.0;
  int direction_ = 1;  // PingPong: -1 on the way back
  LoopMode mode_ = LoopMode::Once;
  int repetitions_ = -1;
  int loop_ = 0;
  bool playing_ = false;
  bool finished_ = false;
  bool include_start_ = true;  // the next interval fires a marker at its start time
  std::vector<MarkerEvent> events_;
};

/// How a mixer layer combines with the layers before it.
enum class BlendMode : std::uint8_t {
  Override,  ///< Weighted average of the override layers, filled up to weight 1 by the rest pose.
  Additive,  ///< Adds (its value at t) - (its value at the clip's start), times its weight.
};

/// A marker event of one mixer layer.
struct LayerEvent {
  int layer = 0;
  MarkerEvent event;
};

/// Blends several clips into one pose. Every distinct target of the added clips gets a slot;
/// targets match by node name and property (and node index, when both have one).
class Mixer {
 public:
  /// Adds a layer playing `clip` (which must outlive the mixer); returns its index. Fails when the
  /// clip animates a target already known with a different number of components or type.
  Result<int> add(const Clip& clip, double weight = 1.0, BlendMode mode = BlendMode::Override);

  [[nodiscard]] Player& player(int layer) { return layers_[static_cast<std::size_t>(layer)].player; }
  void set_weight(int layer, double weight) noexcept { layers_[static_cast<std::size_t>(layer)].weight = weight; }
  [[nodiscard]] double weight(int layer) const noexcept { return layers_[static_cast<std::size_t>(layer)].weight; }
  /// Fades `from` out to weight 0 and `to` in to weight 1, linearly over `duration` seconds.
  void cross_fade(int from, int to, double duration);

  /// Advances every player and every fade by dt seconds; returns the layers' marker events.
  std::span<const LayerEvent> advance(double dt);
  /// Blends the layers at their players' times into the pose.
  void evaluate() noexcept;

  /// Sets the rest value of a slot (the value where no override layer has full weight).
  void set_rest(std::size_t slot, std::span<const float> value) noexcept;
  [[nodiscard]] std::size_t slot_count() const noexcept { return slots_.size(); }
  [[nodiscard]] const Target& slot_target(std::size_t slot) const noexcept { return slots_[slot].target; }
  [[nodiscard]] std::size_t slot_offset(std::size_t slot) const noexcept { return slots_[slot].offset; }
  [[nodiscard]] int slot_components(std::size_t slot) const noexcept { return slots_[slot].components; }
  /// Every slot's value, at slot_offset(slot); valid after evaluate().
  [[nodiscard]] std::span<const float> pose() const noexcept { return pose_; }
  [[nodiscard]] std::size_t layer_count() const noexcept { return layers_.size(); }

 private:
  struct Slot {
    Target target;
    ValueType type = ValueType::Float;
    int components = 1;
    std::size_t offset = 0;
  };
  struct Layer {
    explicit Layer(const Clip& clip) : player(clip) {}
    Player player;
    double weight = 1.0;
    BlendMode mode = BlendMode::Override;
    std::vector<std::size_t> slot_of_track;
    std::vector<float> values;     // the clip's sample
    std::vector<float> reference;  // additive: the clip at its start
  };
  struct Fade {
    int layer = 0;
    double from = 0.0;
    double to = 0.0;
    double elapsed = 0.0;
    double duration = 0.0;
  };

  std::vector<Layer> layers_;
  std::vector<Slot> slots_;
  std::vector<Fade> fades_;
  std::vector<float> rest_;
  std::vector<float> pose_;
  std::vector<float> accumulated_weight_;  // per slot
  std::vector<LayerEvent> events_;
};

}  // namespace kinema::anim

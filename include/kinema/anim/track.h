// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Key-frame tracks. A RawTrack is the editable list of keys (times, values, the interpolation towards
// the next key, handles and tangents); Track::build validates it once and compiles it into an
// immutable runtime track that samples without allocating (the asset / evaluation split of
// ozz-animation's RawAnimation and Animation).
//
// Runtime values are float32, as in glTF and ozz-animation: 7 significant digits, half the memory and
// bandwidth of doubles. Times are seconds, kept in double.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/anim/color.h"
#include "kinema/anim/easing.h"
#include "kinema/core/math.h"
#include "kinema/core/result.h"

namespace kinema::anim {

/// What a track animates; it fixes the number of components and how they are interpolated.
enum class ValueType : std::uint8_t {
  Float,     ///< Any number (1 component).
  Vec2,      ///< 2 components.
  Vec3,      ///< 3 components (a translation, in metres, for a node).
  Vec4,      ///< 4 components.
  Color3,    ///< Linear RGB, interpolated in the track's ColorSpace.
  Color4,    ///< Linear RGB plus alpha (alpha is interpolated linearly, never re-encoded).
  Alpha,     ///< Opacity, 1 component, sampled values clamped to [0, 1].
  Rotation,  ///< Unit quaternion (x, y, z, w); linear keys slerp along the shorter arc, curved keys
             ///< interpolate the components and normalise (glTF's rule for CUBICSPLINE).
  Scale,     ///< 3 components, scale factors.
  Weights,   ///< Morph-target weights, any number of components.
};

const char* to_string(ValueType t) noexcept;
std::optional<ValueType> value_type_from_string(std::string_view name) noexcept;
/// Components of a value of that type (Weights: 0, meaning "as many as the track says").
int component_count(ValueType t) noexcept;

/// How a segment goes from its key to the next.
enum class Interpolation : std::uint8_t {
  Step,         ///< Holds the key's value until the next key (glTF STEP).
  Linear,       ///< The lecture's formula: v = v0 (t1 - t) / (t1 - t0) + v1 (t - t0) / (t1 - t0).
  Bezier,       ///< A cubic Bezier in (time, value) per component through the keys' handles, as a
                ///< Blender F-curve: the time x(u) = t is solved, then the value read at u.
  Hermite,      ///< Cubic Hermite with the keys' tangents (value units per second).
  CatmullRom,   ///< Cubic Hermite with tangents from the neighbouring keys (non-uniform Catmull-Rom).
  CubicSpline,  ///< glTF CUBICSPLINE: Hermite with in/out tangents per second, scaled by the segment
                ///< duration (the same curve as Hermite; the name says where the keys came from).
};

const char* to_string(Interpolation i) noexcept;
std::optional<Interpolation> interpolation_from_string(std::string_view name) noexcept;

/// How a Bezier key's handle is placed (Blender's handle types).
enum class HandleType : std::uint8_t {
  Free,         ///< Exactly as given.
  Aligned,      ///< As given in length, turned to be collinear with the other handle.
  Vector,       ///< A third of the way towards the neighbouring key (a corner).
  Auto,         ///< Smooth: the slope is the mean of the two neighbouring chords' slopes.
  AutoClamped,  ///< Auto, but flat at extremes and limited so that the curve never overshoots the
                ///< keys' values (Fritsch-Carlson), Blender's default.
};

const char* to_string(HandleType h) noexcept;
std::optional<HandleType> handle_type_from_string(std::string_view name) noexcept;

/// What a track does before its first key and after its last key.
enum class Extrapolation : std::uint8_t {
  Clamp,            ///< The end key's value (glTF's rule).
  Linear,           ///< Continues along the end slope (rotations clamp).
  Cycle,            ///< Repeats the keys.
  CycleWithOffset,  ///< Repeats, each cycle shifted by (last value - first value) (rotations: Cycle).
  PingPong,         ///< Plays the keys forwards, then backwards, and so on.
};

const char* to_string(Extrapolation e) noexcept;
std::optional<Extrapolation> extrapolation_from_string(std::string_view name) noexcept;

/// A Bezier handle: a point in (time in s, value) of one component's F-curve.
struct Handle {
  double time = 0.0;
  double value = 0.0;
};

/// One editable key. Vectors hold one entry per component.
struct RawKey {
  double time = 0.0;                                ///< Seconds.
  std::vector<double> value;                        ///< The key's value.
  Interpolation interpolation = Interpolation::Linear;  ///< Of the segment to the next key.
  Ease easing = Ease::Linear;                       ///< Applied to the segment's progress first.
  HandleType left_type = HandleType::AutoClamped;   ///< Bezier: how the left handle is placed.
  HandleType right_type = HandleType::AutoClamped;  ///< Bezier: how the right handle is placed.
  std::vector<Handle> left_handle;   ///< Bezier, Free/Aligned handles: absolute (time, value).
  std::vector<Handle> right_handle;  ///< Bezier, Free/Aligned handles: absolute (time, value).
  std::vector<double> in_tangent;    ///< Hermite/CubicSpline: slope arriving (value per second).
  std::vector<double> out_tangent;   ///< Hermite/CubicSpline: slope leaving (value per second).
};

/// An editable track: validated and compiled by Track::build.
struct RawTrack {
  ValueType type = ValueType::Float;
  int components = 0;  ///< 0: from the type (required for Weights).
  std::vector<RawKey> keys;
  Extrapolation before = Extrapolation::Clamp;
  Extrapolation after = Extrapolation::Clamp;
  ColorSpace color_space = ColorSpace::Linear;  ///< Colour tracks only.
};

/// Where forward playback is in a track: the segment last sampled. One per track per player.
struct TrackCursor {
  std::uint32_t segment = 0;
};

/// A copy of the segment that forward playback is in, kept by ClipCursor in one contiguous array
/// so that sampling a clip reads 96 bytes per track from a hot, sequential buffer instead of chasing
/// each track's key arrays (ozz-animation keeps the same kind of per-track cache in its sampling
/// context). Only plain segments qualify: Constant, Linear or Cubic, no easing, at most 4
/// components, nothing to do after interpolation but a rotation's normalisation.
struct HotSegment {
  double start = 1.0;  ///< Segment start time; start > end marks an empty record.
  double end = 0.0;    ///< Segment end time (exclusive).
  double inv_dt = 0.0;
  std::uint32_t track = 0;    ///< Which track of the clip.
  std::uint32_t segment = 0;  ///< Which segment of the track.
  std::uint8_t kind = 0;      ///< 1 Constant, 2 Linear, 3 Cubic, 4 Slerp.
  std::uint8_t components = 0;
  std::uint8_t normalise = 0;  ///< 1: normalise the result (rotations).
  float omega = 0.0F;          ///< Slerp: the arc's angle.
  float inv_sin = 0.0F;        ///< Slerp: 1 / sin(omega).
  float p[16] = {};  ///< 4 Bernstein values per component.
};

/// sin(x) for x in [0, pi/2] in float, by its Taylor polynomial to x^11 (error below 6e-8): the
/// same operations in the scalar and the SIMD slerp, so that both give the same bits.
inline float slerp_sin(float x) noexcept {
  const float x2 = x * x;
  return x * (1.0F + x2 * (-1.0F / 6.0F + x2 * (1.0F / 120.0F + x2 * (-1.0F / 5040.0F + x2 * (1.0F / 362880.0F + x2 * (-1.0F / 39916800.0F))))));
}

/// An immutable, compiled track. Sampling is a pure function of the track and the time, allocates
/// nothing and is thread-safe; `out` must hold components() floats.
class Track {
 public:
  /// Validates the keys (at least one; times finite and not decreasing, equal only after a Step key;
  /// values finite and of the right size; handles and tangents where the interpolation needs them) and
  /// compiles them. Errors name the key: "keys[3].time: ...".
  static Result<Track> build(const RawTrack& raw);

  /// The value at time t (s), finding the segment by binary search.
  void sample(double t, std::span<float> out) const noexcept;
  /// The value at time t, starting the search from the cursor's segment and updating it: O(1) for
  /// forward playback.
  void sample(double t, TrackCursor& cursor, std::span<float> out) const noexcept;

  [[nodiscard]] ValueType type() const noexcept { return type_; }
  [[nodiscard]] int components() const noexcept { return components_; }
  [[nodiscard]] std::size_t key_count() const noexcept { return times_.size(); }
  [[nodiscard]] double start_time() const noexcept { return times_.front(); }
  [[nodiscard]] double end_time() const noexcept { return times_.back(); }
  [[nodiscard]] std::span<const double> key_times() const noexcept { return times_; }
  [[nodiscard]] Extrapolation before() const noexcept { return before_; }
  [[nodiscard]] Extrapolation after() const noexcept { return after_; }
  /// The resolved Bezier handles of component c at key k (auto handles computed), as (time, value)
  /// pairs {left, right}; for the studio's graph editor.
  [[nodiscard]] std::pair<Handle, Handle> handles(std::size_t k, int c) const noexcept;

  /// The shape of a compiled segment, for exporters: Constant (a step or zero length), Linear
  /// (a straight line), Cubic (a cubic in the segment's normalised time), Curved (a Bezier F-curve
  /// whose time must be solved) or Slerp (a rotation's great arc).
  enum class Kind : std::uint8_t { Constant, Linear, Cubic, Curved, Slerp };
  [[nodiscard]] std::size_t segment_count() const noexcept { return kind_.size(); }
  [[nodiscard]] Kind segment_kind(std::size_t s) const noexcept { return kind_[s]; }
  [[nodiscard]] Ease segment_easing(std::size_t s) const noexcept { return ease_[s]; }
  /// The four Bernstein values of component c of segment s over its normalised time (Linear: the
  /// ends at [0] and [3]; Constant: [0]), in the interpolation space.
  [[nodiscard]] std::array<float, 4> segment_controls(std::size_t s, int c) const noexcept;

  /// Fills `hot` with segment s, or marks it empty when the segment does not qualify.
  void make_hot(std::uint32_t s, HotSegment& hot) const noexcept;

  Track() = default;

 private:

  void evaluate(std::uint32_t segment, double t, float* out) const noexcept;
  void finish(float* out) const noexcept;
  void sample_in_range(double t, std::uint32_t& segment, float* out) const noexcept;
  void sample_extrapolated(double t, std::uint32_t& segment, float* out) const noexcept;

  ValueType type_ = ValueType::Float;
  int components_ = 1;
  Extrapolation before_ = Extrapolation::Clamp;
  Extrapolation after_ = Extrapolation::Clamp;
  ColorSpace color_space_ = ColorSpace::Linear;
  bool normalise_ = false;  // a rotation with curved segments
  // Times stay double: a key at 0.6 s must be hit by t = 0.6, which a float key (0.6000000238) is not.
  std::vector<double> times_;     // key times, s
  std::vector<double> inv_dt_;    // per segment, 1 / duration (0 for zero-length)
  double inv_step_ = 0.0;         // keys evenly spaced: 1 / spacing, for an O(1) seek; else 0
  std::vector<Kind> kind_;        // per segment
  std::vector<Ease> ease_;        // per segment
  std::vector<float> control_;    // per segment and component: 4 Bernstein values (Linear: p0, p3)
  std::vector<float> time_control_;  // Curved: per segment and component, inner time controls
                                     // (a, b) in [0, 1] of the normalised x(u), 2 floats
  std::vector<float> slerp_;      // Slerp: per segment, the arc angle and 1 / sin of it
  std::vector<float> first_;      // the first key's value (interpolation space)
  std::vector<float> last_;       // the last key's value (interpolation space)
  std::vector<float> slope_before_;  // per second, for linear extrapolation
  std::vector<float> slope_after_;
  std::vector<Handle> handles_;   // resolved Bezier handles, per key and component: left, right
};

}  // namespace kinema::anim

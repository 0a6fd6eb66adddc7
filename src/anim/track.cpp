// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/anim/track.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "kinema/anim/rotation.h"
#include "kinema/core/format.h"

namespace kinema::anim {
namespace {

template <class E, std::size_t N>
std::optional<E> from_names(const std::array<const char*, N>& names, std::string_view name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (name == names[i]) return static_cast<E>(i);
  }
  return std::nullopt;
}

constexpr std::array<const char*, 10> kValueTypes = {"float", "vec2",     "vec3",  "vec4",  "color3",
                                                     "color4", "alpha", "rotation", "scale", "weights"};
constexpr std::array<const char*, 6> kInterpolations = {"step",     "linear",     "bezier",
                                                        "hermite", "catmullRom", "cubicSpline"};
constexpr std::array<const char*, 5> kHandleTypes = {"free", "aligned", "vector", "auto", "autoClamped"};
constexpr std::array<const char*, 5> kExtrapolations = {"clamp", "linear", "cycle", "cycleWithOffset", "pingPong"};

bool is_color(ValueType t) { return t == ValueType::Color3 || t == ValueType::Color4; }

// Blender's BKE_fcurve_correct_bezpart: handles that reach past the other key in time are shortened
// (keeping their direction), so that x(u) is monotonic and the solve has one root.
void correct_bezier_part(double t0, double t1, Handle& h1, Handle& h2, double v0, double v1) {
  double len1 = h1.time - t0;
  double len2 = t1 - h2.time;
  if (len1 < 0.0) {
    h1.time = t0;
    len1 = 0.0;
  }
  if (len2 < 0.0) {
    h2.time = t1;
    len2 = 0.0;
  }
  const double len = t1 - t0;
  if (len1 + len2 > len && len1 + len2 > 0.0) {
    const double f = len / (len1 + len2);
    h1.time = t0 + f * (h1.time - t0);
    h1.value = v0 + f * (h1.value - v0);
    h2.time = t1 - f * (t1 - h2.time);
    h2.value = v1 - f * (v1 - h2.value);
  }
}

}  // namespace

const char* to_string(ValueType t) noexcept { return kValueTypes[static_cast<std::size_t>(t)]; }
std::optional<ValueType> value_type_from_string(std::string_view n) noexcept { return from_names<ValueType>(kValueTypes, n); }
const char* to_string(Interpolation i) noexcept { return kInterpolations[static_cast<std::size_t>(i)]; }
std::optional<Interpolation> interpolation_from_string(std::string_view n) noexcept {
  return from_names<Interpolation>(kInterpolations, n);
}
const char* to_string(HandleType h) noexcept { return kHandleTypes[static_cast<std::size_t>(h)]; }
std::optional<HandleType> handle_type_from_string(std::string_view n) noexcept { return from_names<HandleType>(kHandleTypes, n); }
const char* to_string(Extrapolation e) noexcept { return kExtrapolations[static_cast<std::size_t>(e)]; }
std::optional<Extrapolation> extrapolation_from_string(std::string_view n) noexcept {
  return from_names<Extrapolation>(kExtrapolations, n);
}

int component_count(ValueType t) noexcept {
  switch (t) {
    case ValueType::Float:
    case ValueType::Alpha: return 1;
    case ValueType::Vec2: return 2;
    case ValueType::Vec3:
    case ValueType::Color3:
    case ValueType::Scale: return 3;
    case ValueType::Vec4:
    case ValueType::Color4:
    case ValueType::Rotation: return 4;
    case ValueType::Weights: return 0;
  }
  return 0;
}

Result<Track> Track::build(const RawTrack& raw) {
  const int fixed = component_count(raw.type);
  const int C = fixed > 0 ? fixed : raw.components;
  if (fixed > 0 && raw.components != 0 && raw.components != fixed) {
    return fail("components: a " + std::string(to_string(raw.type)) + " track has " + std::to_string(fixed) +
                " components, not " + std::to_string(raw.components));
  }
  if (C < 1 || C > 256) return fail("components: expected 1 to 256, found " + std::to_string(C));
  if (raw.keys.empty()) return fail("keys: a track needs at least one key");
  const std::size_t n = raw.keys.size();
  const auto key_at = [](std::size_t k) { return "keys[" + std::to_string(k) + "]"; };

  // Values, checked, in the interpolation space.
  std::vector<double> v(n * C);
  for (std::size_t k = 0; k < n; ++k) {
    const RawKey& key = raw.keys[k];
    if (!std::isfinite(key.time)) return fail(key_at(k) + ".time: expected a finite number, found " + to_text(key.time));
    if (k > 0) {
      const double prev = raw.keys[k - 1].time;
      if (key.time < prev) {
        return fail(key_at(k) + ".time: keys must be in time order, but " + to_text(key.time) + " s comes after " +
                    to_text(prev) + " s");
      }
      if (key.time == prev && raw.keys[k - 1].interpolation != Interpolation::Step) {
        return fail(key_at(k) + ".time: " + to_text(key.time) +
                    " s repeats the previous key's time; only a step key may be followed by a key at the same time");
      }
    }
    if (key.value.size() != static_cast<std::size_t>(C)) {
      return fail(key_at(k) + ".value: expected " + std::to_string(C) + " components, found " +
                  std::to_string(key.value.size()));
    }
    for (int c = 0; c < C; ++c) {
      if (!std::isfinite(key.value[c])) {
        return fail(key_at(k) + ".value[" + std::to_string(c) + "]: expected a finite number, found " +
                    to_text(key.value[c]));
      }
      v[k * C + c] = key.value[c];
    }
    if (raw.type == ValueType::Rotation) {
      double* q = &v[k * C];
      const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!(len > 1e-9)) return fail(key_at(k) + ".value: a rotation quaternion must not be zero");
      for (int c = 0; c < 4; ++c) q[c] /= len;
    }
    if (is_color(raw.type)) {
      double* rgb = &v[k * C];
      if (raw.color_space == ColorSpace::Srgb) {
        for (int c = 0; c < 3; ++c) rgb[c] = linear_to_srgb(rgb[c]);
      } else if (raw.color_space == ColorSpace::Oklab) {
        const Vec3 lab = linear_srgb_to_oklab(Vec3(rgb[0], rgb[1], rgb[2]));
        rgb[0] = lab.x;
        rgb[1] = lab.y;
        rgb[2] = lab.z;
      }
    }
  }
  if (is_color(raw.type) && raw.color_space != ColorSpace::Linear) {
    for (std::size_t k = 0; k < n; ++k) {
      const RawKey& key = raw.keys[k];
      if (!key.in_tangent.empty() || !key.out_tangent.empty() || !key.left_handle.empty() || !key.right_handle.empty()) {
        return fail(key_at(k) + ": explicit tangents and handles are in linear RGB; use colorSpace linear with them");
      }
    }
  }

  Track track;
  track.type_ = raw.type;
  track.components_ = C;
  track.before_ = raw.before;
  track.after_ = raw.after;
  track.color_space_ = raw.color_space;
  track.times_.resize(n);
  for (std::size_t k = 0; k < n; ++k) track.times_[k] = raw.keys[k].time;
  if (n > 2) {
    const double step = (track.times_.back() - track.times_.front()) / static_cast<double>(n - 1);
    bool even = step > 0.0;
    for (std::size_t k = 0; even && k < n; ++k) {
      even = std::abs(track.times_[k] - (track.times_.front() + step * static_cast<double>(k))) <= 1e-6 * step;
    }
    if (even) track.inv_step_ = 1.0 / step;
  }
  track.first_.assign(v.begin(), v.begin() + C);
  track.last_.assign(v.end() - C, v.end());
  const std::size_t segments = n - 1;
  track.inv_dt_.assign(segments, 0.0);
  track.kind_.assign(segments, Kind::Constant);
  track.ease_.assign(segments, Ease::Linear);
  track.control_.assign(segments * 4 * C, 0.0F);
  track.slope_before_.assign(C, 0.0F);
  track.slope_after_.assign(C, 0.0F);

  const auto time = [&](std::size_t k) { return raw.keys[k].time; };
  const auto val = [&](std::size_t k, int c) { return v[k * C + c]; };

  // Tangents (value per second) for the Hermite family, per key and component.
  const auto needs_tangent = [&](std::size_t k, bool out) -> Result<void> {
    const RawKey& key = raw.keys[k];
    const auto& t = out ? key.out_tangent : key.in_tangent;
    if (t.size() != static_cast<std::size_t>(C)) {
      return fail(key_at(k) + (out ? ".outTangent" : ".inTangent") + ": a " +
                  to_string(raw.keys[out ? k : k - 1].interpolation) + " segment needs " + std::to_string(C) +
                  " tangent components, found " + std::to_string(t.size()));
    }
    for (int c = 0; c < C; ++c) {
      if (!std::isfinite(t[c])) {
        return fail(key_at(k) + (out ? ".outTangent[" : ".inTangent[") + std::to_string(c) + "]: not a finite number");
      }
    }
    return {};
  };
  const auto catmull_rom_slope = [&](std::size_t k, int c) {
    const std::size_t a = k > 0 ? k - 1 : k;
    const std::size_t b = k + 1 < n ? k + 1 : k;
    const double dt = time(b) - time(a);
    return dt > 0.0 ? (val(b, c) - val(a, c)) / dt : 0.0;
  };

  // Bezier handles, resolved per key and component (Blender's handle types).
  bool any_bezier = false;
  for (std::size_t k = 0; k + 1 < n; ++k) any_bezier |= raw.keys[k].interpolation == Interpolation::Bezier;
  if (any_bezier) {
    track.handles_.assign(n * C * 2, Handle{});
    for (std::size_t k = 0; k < n; ++k) {
      const RawKey& key = raw.keys[k];
      const double dt_prev = k > 0 ? time(k) - time(k - 1) : (k + 1 < n ? time(k + 1) - time(k) : 1.0);
      const double dt_next = k + 1 < n ? time(k + 1) - time(k) : dt_prev;
      for (int side = 0; side < 2; ++side) {
        const HandleType type = side == 0 ? key.left_type : key.right_type;
        const auto& given = side == 0 ? key.left_handle : key.right_handle;
        if ((type == HandleType::Free || type == HandleType::Aligned) && given.size() != static_cast<std::size_t>(C)) {
          return fail(key_at(k) + (side == 0 ? ".leftHandle" : ".rightHandle") + ": a " + to_string(type) +
                      " handle needs a (time, value) pair for each of the " + std::to_string(C) + " components, found " +
                      std::to_string(given.size()));
        }
      }
      for (int c = 0; c < C; ++c) {
        const double vk = val(k, c);
        const bool has_prev = k > 0;
        const bool has_next = k + 1 < n;
        const double s_a = has_prev && dt_prev > 0.0 ? (vk - val(k - 1, c)) / dt_prev : 0.0;
        const double s_b = has_next && dt_next > 0.0 ? (val(k + 1, c) - vk) / dt_next : 0.0;
        auto automatic = [&](bool clamped) {
          if (has_prev && has_next) {
            if (!clamped) return 0.5 * (s_a + s_b);
            if (s_a * s_b <= 0.0) return 0.0;
            const double m = 0.5 * (s_a + s_b);
            const double limit = 3.0 * std::min(std::abs(s_a), std::abs(s_b));
            return std::copysign(std::min(std::abs(m), limit), m);
          }
          if (clamped) return 0.0;
          return has_prev ? s_a : s_b;
        };
        Handle resolved[2];
        for (int side = 0; side < 2; ++side) {
          const HandleType type = side == 0 ? key.left_type : key.right_type;
          const double len = side == 0 ? dt_prev / 3.0 : dt_next / 3.0;
          const double dir = side == 0 ? -1.0 : 1.0;
          Handle h{time(k) + dir * len, vk};
          switch (type) {
            case HandleType::Free:
            case HandleType::Aligned: h = side == 0 ? key.left_handle[c] : key.right_handle[c]; break;
            case HandleType::Vector:
              if (side == 0 && has_prev) h.value = vk + (val(k - 1, c) - vk) / 3.0;
              if (side == 1 && has_next) h.value = vk + (val(k + 1, c) - vk) / 3.0;
              break;
            case HandleType::Auto: h.value = vk + dir * len * automatic(false); break;
            case HandleType::AutoClamped: h.value = vk + dir * len * automatic(true); break;
          }
          if (!std::isfinite(h.time) || !std::isfinite(h.value)) {
            return fail(key_at(k) + (side == 0 ? ".leftHandle[" : ".rightHandle[") + std::to_string(c) +
                        "]: not finite numbers");
          }
          resolved[side] = h;
        }
        // An aligned handle turns to be collinear with the other (the left follows when both are aligned).
        for (int side : {0, 1}) {
          const HandleType type = side == 0 ? key.left_type : key.right_type;
          if (type != HandleType::Aligned) continue;
          if (side == 1 && key.left_type == HandleType::Aligned) continue;
          const Handle& other = resolved[1 - side];
          const double ox = other.time - time(k);
          const double oy = other.value - vk;
          const double olen = std::hypot(ox, oy);
          const double mine = std::hypot(resolved[side].time - time(k), resolved[side].value - vk);
          if (olen > 0.0) resolved[side] = Handle{time(k) - ox / olen * mine, vk - oy / olen * mine};
        }
        track.handles_[(k * C + c) * 2 + 0] = resolved[0];
        track.handles_[(k * C + c) * 2 + 1] = resolved[1];
      }
    }
  }

  for (std::size_t s = 0; s < segments; ++s) {
    const RawKey& key = raw.keys[s];
    const double t0 = time(s);
    const double t1 = time(s + 1);
    const double dt = t1 - t0;
    float* p = &track.control_[s * 4 * C];
    if (!(dt > 0.0)) {
      for (int c = 0; c < C; ++c) p[4 * c] = static_cast<float>(val(s + 1, c));
      continue;
    }
    track.inv_dt_[s] = 1.0 / dt;
    track.ease_[s] = key.easing;
    Interpolation mode = key.interpolation;
    switch (mode) {
      case Interpolation::Step:
        track.kind_[s] = Kind::Constant;
        for (int c = 0; c < C; ++c) p[4 * c] = static_cast<float>(val(s, c));
        break;
      case Interpolation::Linear:
        if (raw.type == ValueType::Rotation) {
          Quat q0 = from_xyzw(val(s, 0), val(s, 1), val(s, 2), val(s, 3));
          Quat q1 = from_xyzw(val(s + 1, 0), val(s + 1, 1), val(s + 1, 2), val(s + 1, 3));
          if (glm::dot(q0, q1) < 0.0) q1 = -q1;
          const double omega = 2.0 * std::atan2(glm::length(q1 - q0), glm::length(q1 + q0));
          track.kind_[s] = Kind::Slerp;
          if (track.slerp_.empty()) track.slerp_.assign(segments * 2, 0.0F);
          track.slerp_[2 * s] = static_cast<float>(omega);
          track.slerp_[2 * s + 1] = omega > 1e-6 ? static_cast<float>(1.0 / std::sin(omega)) : 0.0F;
          // The Bernstein layout of a line (q0 at [4c], q1 at [4c + 3]), weighted by sines instead.
          const auto a = to_xyzw(q0);
          const auto b = to_xyzw(q1);
          for (int c = 0; c < 4; ++c) {
            p[4 * c] = static_cast<float>(a[c]);
            p[4 * c + 3] = static_cast<float>(b[c]);
          }
        } else {
          track.kind_[s] = Kind::Linear;
          for (int c = 0; c < C; ++c) {
            p[4 * c] = static_cast<float>(val(s, c));
            p[4 * c + 3] = static_cast<float>(val(s + 1, c));
          }
        }
        break;
      case Interpolation::Hermite:
      case Interpolation::CubicSpline:
      case Interpolation::CatmullRom: {
        std::vector<double> m0(C), m1(C);
        if (mode == Interpolation::CatmullRom) {
          for (int c = 0; c < C; ++c) {
            m0[c] = catmull_rom_slope(s, c);
            m1[c] = catmull_rom_slope(s + 1, c);
          }
        } else {
          if (auto ok = needs_tangent(s, true); !ok) return tl::unexpected(ok.error());
          if (auto ok = needs_tangent(s + 1, false); !ok) return tl::unexpected(ok.error());
          m0 = key.out_tangent;
          m1 = raw.keys[s + 1].in_tangent;
        }
        track.kind_[s] = Kind::Cubic;
        for (int c = 0; c < C; ++c) {
          p[4 * c] = static_cast<float>(val(s, c));
          p[4 * c + 1] = static_cast<float>(val(s, c) + m0[c] * dt / 3.0);
          p[4 * c + 2] = static_cast<float>(val(s + 1, c) - m1[c] * dt / 3.0);
          p[4 * c + 3] = static_cast<float>(val(s + 1, c));
        }
        break;
      }
      case Interpolation::Bezier: {
        bool time_is_linear = true;
        std::vector<float> tc(2 * C);
        for (int c = 0; c < C; ++c) {
          Handle h1 = track.handles_[(s * C + c) * 2 + 1];
          Handle h2 = track.handles_[((s + 1) * C + c) * 2 + 0];
          correct_bezier_part(t0, t1, h1, h2, val(s, c), val(s + 1, c));
          const double a = (h1.time - t0) / dt;
          const double b = (h2.time - t0) / dt;
          time_is_linear &= std::abs(a - 1.0 / 3.0) < 1e-9 && std::abs(b - 2.0 / 3.0) < 1e-9;
          tc[2 * c] = static_cast<float>(a);
          tc[2 * c + 1] = static_cast<float>(b);
          p[4 * c] = static_cast<float>(val(s, c));
          p[4 * c + 1] = static_cast<float>(h1.value);
          p[4 * c + 2] = static_cast<float>(h2.value);
          p[4 * c + 3] = static_cast<float>(val(s + 1, c));
        }
        // Handles a third of the way along in time make x(u) linear: no solve needed.
        if (time_is_linear) {
          track.kind_[s] = Kind::Cubic;
        } else {
          track.kind_[s] = Kind::Curved;
          if (track.time_control_.empty()) track.time_control_.assign(segments * 2 * C, 0.0F);
          std::copy(tc.begin(), tc.end(), track.time_control_.begin() + static_cast<std::ptrdiff_t>(s * 2 * C));
        }
        break;
      }
    }
    // Rotations leave interpolation unit-length after one normalisation (slerp's in float too).
    if (raw.type == ValueType::Rotation && track.kind_[s] != Kind::Constant) {
      track.normalise_ = true;
    }
  }

  // End slopes for linear extrapolation, from the end segments' derivatives.
  const auto end_slope = [&](std::size_t s, bool at_end, int c) -> double {
    const float* p = &track.control_[s * 4 * C + 4 * c];
    const double inv = track.inv_dt_[s];
    switch (track.kind_[s]) {
      case Kind::Linear: return (p[3] - p[0]) * inv;
      case Kind::Cubic: return at_end ? 3.0 * (p[3] - p[2]) * inv : 3.0 * (p[1] - p[0]) * inv;
      case Kind::Curved: {
        const float* tc = &track.time_control_[s * 2 * C + 2 * c];
        const double dx = at_end ? 1.0 - tc[1] : tc[0];
        const double dy = at_end ? p[3] - p[2] : p[1] - p[0];
        return dx > 1e-9 ? dy / dx * inv : (p[3] - p[0]) * inv;
      }
      default: return 0.0;
    }
  };
  if (segments > 0 && raw.type != ValueType::Rotation) {
    std::size_t first_seg = 0;
    while (first_seg + 1 < segments && track.inv_dt_[first_seg] == 0.0) ++first_seg;
    std::size_t last_seg = segments - 1;
    while (last_seg > 0 && track.inv_dt_[last_seg] == 0.0) --last_seg;
    for (int c = 0; c < C; ++c) {
      track.slope_before_[c] = static_cast<float>(end_slope(first_seg, false, c));
      track.slope_after_[c] = static_cast<float>(end_slope(last_seg, true, c));
    }
  }
  return track;
}

void Track::make_hot(std::uint32_t s, HotSegment& hot) const noexcept {
  hot.start = 1.0;
  hot.end = 0.0;
  if (s + 1 >= times_.size() || components_ > 4 || ease_[s] != Ease::Linear || type_ == ValueType::Alpha ||
      ((type_ == ValueType::Color3 || type_ == ValueType::Color4) && color_space_ != ColorSpace::Linear)) {
    return;
  }
  const Kind k = kind_[s];
  if (k == Kind::Curved) return;
  hot.segment = s;
  hot.kind = k == Kind::Constant ? 1 : (k == Kind::Linear ? 2 : (k == Kind::Cubic ? 3 : 4));
  hot.normalise = normalise_ ? 1 : 0;
  hot.omega = k == Kind::Slerp ? slerp_[2 * s] : 0.0F;
  hot.inv_sin = k == Kind::Slerp ? slerp_[2 * s + 1] : 0.0F;
  // A slerp over a tiny arc is the normalised line (the same weights 1 - u, u).
  if (k == Kind::Slerp && hot.inv_sin == 0.0F) hot.kind = 2;
  hot.components = static_cast<std::uint8_t>(components_);
  hot.inv_dt = inv_dt_[s];
  const float* p = &control_[static_cast<std::size_t>(s) * 4 * components_];
  std::copy(p, p + 4 * components_, hot.p);
  hot.start = times_[s];
  hot.end = times_[s + 1];
}

std::array<float, 4> Track::segment_controls(std::size_t s, int c) const noexcept {
  const float* p = &control_[s * 4 * components_ + 4 * static_cast<std::size_t>(c)];
  return {p[0], p[1], p[2], p[3]};
}

std::pair<Handle, Handle> Track::handles(std::size_t k, int c) const noexcept {
  if (handles_.empty() || k >= times_.size() || c < 0 || c >= components_) {
    const Handle at{k < times_.size() ? times_[k] : 0.0, 0.0};
    return {at, at};
  }
  return {handles_[(k * components_ + c) * 2], handles_[(k * components_ + c) * 2 + 1]};
}

void Track::evaluate(std::uint32_t s, double t, float* out) const noexcept {
  const int C = components_;
  const float* p = &control_[static_cast<std::size_t>(s) * 4 * C];
  double ud = (t - times_[s]) * inv_dt_[s];
  if (ease_[s] != Ease::Linear) ud = ease(ease_[s], ud);
  const float u = static_cast<float>(ud);
  switch (kind_[s]) {
    case Kind::Constant:
      for (int c = 0; c < C; ++c) out[c] = p[4 * c];
      return;
    case Kind::Linear: {
      const float w = 1.0F - u;
      for (int c = 0; c < C; ++c) out[c] = p[4 * c] * w + p[4 * c + 3] * u;
      return;
    }
    case Kind::Cubic: {
      const float a = 1.0F - u;
      const float b0 = a * a * a;
      const float b1 = 3.0F * a * a * u;
      const float b2 = 3.0F * a * u * u;
      const float b3 = u * u * u;
      for (int c = 0; c < C; ++c) out[c] = b0 * p[4 * c] + b1 * p[4 * c + 1] + b2 * p[4 * c + 2] + b3 * p[4 * c + 3];
      return;
    }
    case Kind::Curved: {
      const float* tc = &time_control_[static_cast<std::size_t>(s) * 2 * C];
      for (int c = 0; c < C; ++c) {
        const double w = solve_monotonic_bezier(tc[2 * c], tc[2 * c + 1], ud);
        const double a = 1.0 - w;
        out[c] = static_cast<float>(a * a * a * p[4 * c] + 3.0 * a * a * w * p[4 * c + 1] +
                                    3.0 * a * w * w * p[4 * c + 2] + w * w * w * p[4 * c + 3]);
      }
      return;
    }
    case Kind::Slerp: {
      // Sines by slerp_sin, in float: the same operations as the SIMD path of Clip::sample.
      const float omega = slerp_[2 * s];
      const float inv_sin = slerp_[2 * s + 1];
      const float a = 1.0F - u;
      const float b0 = inv_sin != 0.0F ? slerp_sin(a * omega) * inv_sin : a;
      const float b3 = inv_sin != 0.0F ? slerp_sin(u * omega) * inv_sin : u;
      for (int c = 0; c < 4; ++c) out[c] = b0 * p[4 * c] + b3 * p[4 * c + 3];
      return;
    }
  }
}

void Track::finish(float* out) const noexcept {
  if (normalise_) {
    const float len = std::sqrt(((out[0] * out[0] + out[1] * out[1]) + out[2] * out[2]) + out[3] * out[3]);
    if (len > 0.0F) {
      for (int c = 0; c < 4; ++c) out[c] /= len;
    }
  }
  if (is_color(type_) && color_space_ != ColorSpace::Linear) {
    if (color_space_ == ColorSpace::Srgb) {
      for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(srgb_to_linear(out[c]));
    } else {
      const Vec3 rgb = oklab_to_linear_srgb(Vec3(out[0], out[1], out[2]));
      out[0] = static_cast<float>(rgb.x);
      out[1] = static_cast<float>(rgb.y);
      out[2] = static_cast<float>(rgb.z);
    }
  }
  if (type_ == ValueType::Alpha) out[0] = std::clamp(out[0], 0.0F, 1.0F);
}

void Track::sample_in_range(double t, std::uint32_t& s, float* out) const noexcept {
  // times_[s] <= t < times_[s + 1]; forward playback moves on by a segment or two.
  const std::uint32_t last = static_cast<std::uint32_t>(times_.size() - 2);
  if (s > last || t < times_[s]) {
    if (inv_step_ > 0.0) {
      // Evenly spaced keys (baked clips, most glTF files): the segment by division, then a nudge.
      const double x = (t - times_[0]) * inv_step_;
      s = x <= 0.0 ? 0 : static_cast<std::uint32_t>(std::min(static_cast<double>(last), x));
      while (s > 0 && t < times_[s]) --s;
    } else {
      s = static_cast<std::uint32_t>(std::upper_bound(times_.begin(), times_.end() - 1, t) - times_.begin());
      s = s > 0 ? s - 1 : 0;
    }
  }
  while (s < last && t >= times_[s + 1]) ++s;
  evaluate(s, t, out);
}

void Track::sample_extrapolated(double t, std::uint32_t& s, float* out) const noexcept {
  const int C = components_;
  const double t0 = times_.front();
  const double t1 = times_.back();
  const bool before = t < t0;
  if (t == t1) {
    // Exactly on the last key: its value, whatever comes after (a clip played once ends on it).
    std::copy(last_.begin(), last_.end(), out);
    return;
  }
  Extrapolation mode = before ? before_ : after_;
  if (type_ == ValueType::Rotation) {
    if (mode == Extrapolation::Linear) mode = Extrapolation::Clamp;
    if (mode == Extrapolation::CycleWithOffset) mode = Extrapolation::Cycle;
  }
  const double span = t1 - t0;
  if (times_.size() == 1 || span <= 0.0) mode = Extrapolation::Clamp;
  switch (mode) {
    case Extrapolation::Clamp: {
      const float* v = before ? first_.data() : last_.data();
      std::copy(v, v + C, out);
      return;
    }
    case Extrapolation::Linear: {
      const float* v = before ? first_.data() : last_.data();
      const float* m = before ? slope_before_.data() : slope_after_.data();
      const double d = t - (before ? t0 : t1);
      for (int c = 0; c < C; ++c) out[c] = static_cast<float>(v[c] + m[c] * d);
      return;
    }
    case Extrapolation::Cycle:
    case Extrapolation::CycleWithOffset:
    case Extrapolation::PingPong: {
      const double cycles = std::floor((t - t0) / span);
      double local = t - cycles * span;
      if (!(local >= t0)) local = t0;
      if (!(local < t1)) local = t0;
      if (mode == Extrapolation::PingPong && std::fmod(std::abs(cycles), 2.0) == 1.0) {
        local = t1 - (local - t0);
        if (local >= t1) {
          std::copy(last_.begin(), last_.end(), out);
          return;
        }
      }
      sample_in_range(local, s, out);
      if (mode == Extrapolation::CycleWithOffset) {
        for (int c = 0; c < C; ++c) out[c] += static_cast<float>(cycles * (last_[c] - first_[c]));
      }
      return;
    }
  }
}

void Track::sample(double t, TrackCursor& cursor, std::span<float> out) const noexcept {
  float* o = out.data();
  if (times_.size() > 1 && t >= times_.front() && t < times_.back()) {
    sample_in_range(t, cursor.segment, o);
  } else if (times_.size() > 1 && std::isfinite(t)) {
    sample_extrapolated(t, cursor.segment, o);
  } else {
    const float* v = (times_.size() > 1 && t > times_.front()) || t != t ? last_.data() : first_.data();
    std::copy(v, v + components_, o);
  }
  finish(o);
}

void Track::sample(double t, std::span<float> out) const noexcept {
  TrackCursor cursor{static_cast<std::uint32_t>(-1)};
  sample(t, cursor, out);
}

}  // namespace kinema::anim

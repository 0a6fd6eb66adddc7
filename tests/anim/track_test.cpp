// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/anim/track.h"

#include <gtest/gtest.h>

#include <cmath>

#include "anim/anim_test_util.h"
#include "kinema/anim/rotation.h"
#include "kinema/core/random.h"
#include "kinema/curve/bezier.h"
#include "kinema/curve/hermite.h"
#include "kinema/curve/linear.h"

namespace kinema::anim {
namespace {
using testing::at;
using testing::at1;
using testing::build;
using testing::key;

// The lecture's ball: keyed at t = 0 to (2, 4) and at t = 1 to (3, 0), at t = 0.6 with linear keys.
// The formula gives (2.6, 1.6); the lecture's "2.4" for y is an arithmetic slip (see
// tests/curve/linear_test.cpp and docs/curves.md).
TEST(Track, LinearKeysReproduceTheLecturesBall) {
  const Track ball = build({ValueType::Vec2, 0, {key(0.0, {2, 4}), key(1.0, {3, 0})}});
  const auto p = at(ball, 0.6);
  EXPECT_NEAR(p[0], 2.6, 1e-6);
  EXPECT_NEAR(p[1], 1.6, 1e-6);
  const Vec2 formula = curve::lerp_keys(0.0, Vec2(2, 4), 1.0, Vec2(3, 0), 0.6);
  EXPECT_NEAR(p[0], formula.x, 1e-6);
  EXPECT_NEAR(p[1], formula.y, 1e-6);
}

TEST(Track, CurvedKeysPassThroughEveryKey) {
  for (Interpolation mode : {Interpolation::Bezier, Interpolation::CatmullRom}) {
    const Track path = build({ValueType::Vec2, 0,
                              {key(0.0, {2, 4}, mode), key(1.0, {3, 0}, mode), key(1.5, {5, 1}, mode), key(3.0, {4, 4}, mode)}});
    const double times[] = {0.0, 1.0, 1.5, 3.0};
    const double xs[] = {2, 3, 5, 4}, ys[] = {4, 0, 1, 4};
    for (int k = 0; k < 4; ++k) {
      const auto p = at(path, times[k]);
      EXPECT_NEAR(p[0], xs[k], 1e-6) << to_string(mode) << " key " << k;
      EXPECT_NEAR(p[1], ys[k], 1e-6) << to_string(mode) << " key " << k;
    }
    // ... and curves between them (not the straight line).
    const auto between = at(path, 0.25);
    EXPECT_GT(std::abs(between[1] - 3.0), 1e-2) << to_string(mode);
  }
}

TEST(Track, StepHoldsAndAStepMayJumpAtOneTime) {
  const Track t = build({ValueType::Float, 0,
                         {key(0.0, {1}, Interpolation::Step), key(1.0, {5}, Interpolation::Step), key(1.0, {7}), key(2.0, {9})}});
  EXPECT_EQ(at1(t, 0.0), 1.0F);
  EXPECT_EQ(at1(t, 0.999), 1.0F);
  EXPECT_EQ(at1(t, 1.0), 7.0F);
  EXPECT_NEAR(at1(t, 1.5), 8.0F, 1e-6);
  EXPECT_EQ(at1(t, 2.0), 9.0F);
}

TEST(Track, RejectsBadKeysNamingTheKey) {
  const auto error = [](RawTrack raw) {
    auto t = Track::build(raw);
    return t ? std::string("(built)") : t.error().message;
  };
  EXPECT_EQ(error({ValueType::Float, 0, {}}), "keys: a track needs at least one key");
  EXPECT_NE(error({ValueType::Float, 0, {key(1, {0}), key(0.5, {1})}}).find("keys[1].time: keys must be in time order"),
            std::string::npos);
  EXPECT_NE(error({ValueType::Float, 0, {key(0, {0}), key(0, {1})}}).find("keys[1].time"), std::string::npos);
  EXPECT_NE(error({ValueType::Vec3, 0, {key(0, {0, 1})}}).find("keys[0].value: expected 3 components, found 2"),
            std::string::npos);
  EXPECT_NE(error({ValueType::Float, 0, {key(0, {0}), key(1, {std::nan("")})}}).find("keys[1].value[0]"), std::string::npos);
  EXPECT_NE(error({ValueType::Float, 0, {key(std::nan(""), {0})}}).find("keys[0].time"), std::string::npos);
  EXPECT_NE(error({ValueType::Float, 0, {key(0, {0}, Interpolation::Hermite), key(1, {1})}}).find("keys[0].outTangent"),
            std::string::npos);
  EXPECT_NE(error({ValueType::Rotation, 0, {key(0, {0, 0, 0, 0})}}).find("keys[0].value"), std::string::npos);
  EXPECT_NE(error({ValueType::Weights, 0, {key(0, {0})}}).find("components"), std::string::npos);
  RawKey free = key(0, {0}, Interpolation::Bezier);
  free.right_type = HandleType::Free;
  EXPECT_NE(error({ValueType::Float, 0, {free, key(1, {1})}}).find("keys[0].rightHandle"), std::string::npos);
}

TEST(Track, HermiteIsTheCurveModulesHermiteScaledByTheDuration) {
  RawKey a = key(1.0, {2.0}, Interpolation::Hermite), b = key(3.0, {-1.0});
  a.out_tangent = {4.0};
  b.in_tangent = {-3.0};
  const Track t = build({ValueType::Float, 0, {a, b}});
  for (double time = 1.0; time <= 3.0; time += 0.125) {
    const double u = (time - 1.0) / 2.0;
    const auto h = curve::hermite_basis(u);
    const double expected = h[0] * 2.0 + h[1] * (4.0 * 2.0) + h[2] * -1.0 + h[3] * (-3.0 * 2.0);
    EXPECT_NEAR(at1(t, time), expected, 2e-6) << time;
  }
}

TEST(Track, CubicSplineFollowsGltfAppendixC) {
  // glTF 2.0 Appendix C: p(t) = (2t^3 - 3t^2 + 1) v_k + td (t^3 - 2t^2 + t) b_k + (-2t^3 + 3t^2) v_k+1
  //                             + td (t^3 - t^2) a_k+1, with td the segment duration.
  RawKey a = key(0.5, {1.0, 0.0, 2.0}, Interpolation::CubicSpline), b = key(1.25, {0.0, 3.0, 2.0});
  a.out_tangent = {1.0, -2.0, 0.5};
  b.in_tangent = {0.0, 5.0, -1.0};
  const Track t = build({ValueType::Vec3, 0, {a, b}});
  const double td = 0.75;
  for (double time = 0.5; time <= 1.25; time += 0.05) {
    const double s = (time - 0.5) / td;
    const auto v = at(t, time);
    for (int c = 0; c < 3; ++c) {
      const double expected = (2 * s * s * s - 3 * s * s + 1) * a.value[c] + td * (s * s * s - 2 * s * s + s) * a.out_tangent[c] +
                              (-2 * s * s * s + 3 * s * s) * b.value[c] + td * (s * s * s - s * s) * b.in_tangent[c];
      EXPECT_NEAR(v[c], expected, 2e-6);
    }
  }
}

TEST(Track, CatmullRomTangentsComeFromTheNeighbours) {
  // The same curve as Hermite keys whose tangents are the neighbour chords: (v[k+1] - v[k-1]) /
  // (t[k+1] - t[k-1]) inside, the one chord at the ends.
  const double times[] = {0, 1, 3, 4}, values[] = {0, 2, 1, 5};
  const double slopes[] = {2.0, 1.0 / 3.0, 1.0, 4.0};
  RawTrack cr{ValueType::Float, 0, {}}, hermite{ValueType::Float, 0, {}};
  for (int k = 0; k < 4; ++k) {
    cr.keys.push_back(key(times[k], {values[k]}, Interpolation::CatmullRom));
    RawKey h = key(times[k], {values[k]}, Interpolation::Hermite);
    h.in_tangent = h.out_tangent = {slopes[k]};
    hermite.keys.push_back(h);
  }
  const Track a = build(cr), b = build(hermite);
  for (double s = 0.0; s <= 4.0; s += 1.0 / 32) EXPECT_EQ(at1(a, s), at1(b, s)) << s;
}

TEST(Track, BezierFollowsTheFCurveThroughItsHandles) {
  // Free handles: the sampled value must lie on the cubic Bezier (0,0) (0.2,1) (0.9,1.5) (1,0) of
  // the curve module, read at the point whose time is t.
  RawKey a = key(0.0, {0.0}, Interpolation::Bezier), b = key(1.0, {0.0});
  a.right_type = HandleType::Free;
  a.right_handle = {{0.2, 1.0}};
  b.left_type = HandleType::Free;
  b.left_handle = {{0.9, 1.5}};
  const Track t = build({ValueType::Float, 0, {a, b}});
  const curve::CubicBezier<2> fcurve(Vec2(0, 0), Vec2(0.2, 1.0), Vec2(0.9, 1.5), Vec2(1, 0));
  for (double u = 0.0; u <= 1.0; u += 1.0 / 64) {
    const Vec2 p = fcurve.evaluate(u);
    EXPECT_NEAR(at1(t, p.x), p.y, 2e-6) << "u = " << u;
  }
}

TEST(Track, BezierHandlesThatOverlapInTimeAreShortenedAsInBlender) {
  // Handles that reach past the other key make x(u) fold back; like Blender, both are scaled so that
  // their time lengths sum to the segment's, and the curve stays a function of time.
  RawKey a = key(0.0, {0.0}, Interpolation::Bezier), b = key(1.0, {1.0});
  a.right_type = HandleType::Free;
  a.right_handle = {{1.5, 0.0}};
  b.left_type = HandleType::Free;
  b.left_handle = {{-0.5, 1.0}};
  const Track t = build({ValueType::Float, 0, {a, b}});
  float previous = -1.0F;
  for (double time = 0.0; time <= 1.0; time += 1.0 / 256) {
    const float v = at1(t, time);
    EXPECT_GE(v, previous - 1e-6F);
    EXPECT_TRUE(std::isfinite(v));
    previous = v;
  }
  EXPECT_NEAR(at1(t, 0.5), 0.5, 1e-6);  // the corrected curve is symmetric
}

TEST(Track, NearVerticalHandlesStillSolve) {
  RawKey a = key(0.0, {0.0}, Interpolation::Bezier), b = key(1.0, {1.0});
  a.right_type = HandleType::Free;
  a.right_handle = {{0.0, 5.0}};  // zero time length: vertical at the start
  b.left_type = HandleType::Free;
  b.left_handle = {{1.0, -4.0}};
  const Track t = build({ValueType::Float, 0, {a, b}});
  const curve::CubicBezier<2> fcurve(Vec2(0, 0), Vec2(0, 5), Vec2(1, -4), Vec2(1, 1));
  for (double u = 0.0; u <= 1.0; u += 1.0 / 64) {
    const Vec2 p = fcurve.evaluate(u);
    EXPECT_NEAR(at1(t, p.x), p.y, 5e-5) << "u = " << u;
  }
}

TEST(Track, AutoClampedHandlesNeverOvershootTheKeys) {
  Pcg32 rng(2024);
  for (int trial = 0; trial < 200; ++trial) {
    RawTrack raw{ValueType::Float, 0, {}};
    double time = 0.0;
    for (int k = 0; k < 6; ++k) {
      raw.keys.push_back(key(time, {rng.uniform(-1.0, 1.0)}, Interpolation::Bezier));
      time += rng.uniform(0.1, 2.0);
    }
    const Track t = build(raw);
    for (std::size_t k = 0; k + 1 < raw.keys.size(); ++k) {
      const double lo = std::min(raw.keys[k].value[0], raw.keys[k + 1].value[0]);
      const double hi = std::max(raw.keys[k].value[0], raw.keys[k + 1].value[0]);
      for (int i = 0; i <= 32; ++i) {
        const double s = raw.keys[k].time + (raw.keys[k + 1].time - raw.keys[k].time) * i / 32.0;
        const float v = at1(t, s);
        EXPECT_GE(v, lo - 1e-5);
        EXPECT_LE(v, hi + 1e-5);
      }
    }
  }
}

TEST(Track, AutoClampedIsFlatAtAnExtremeAndAutoIsSmooth) {
  const auto make = [](HandleType type) {
    RawTrack raw{ValueType::Float, 0, {key(0, {0}, Interpolation::Bezier), key(1, {2}, Interpolation::Bezier), key(3, {1}, Interpolation::Bezier), key(4, {4})}};
    for (auto& k : raw.keys) k.left_type = k.right_type = type;
    return build(raw);
  };
  const Track clamped = make(HandleType::AutoClamped);
  const auto [cl, cr] = clamped.handles(1, 0);  // key 1 is a maximum: both handles level with it
  EXPECT_EQ(cl.value, 2.0);
  EXPECT_EQ(cr.value, 2.0);
  // Auto: the slope at key 2 is the mean of the chord slopes (2 -> 1 over 2 s, 1 -> 4 over 1 s),
  // on both sides, with handles a third of the way to the neighbours in time.
  const Track smooth = make(HandleType::Auto);
  const auto [l, r] = smooth.handles(2, 0);
  const double mean = 0.5 * (-0.5 + 3.0);
  EXPECT_NEAR((1.0 - l.value) / (3.0 - l.time), mean, 1e-12);
  EXPECT_NEAR((r.value - 1.0) / (r.time - 3.0), mean, 1e-12);
  EXPECT_NEAR(l.time, 3.0 - 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.time, 3.0 + 1.0 / 3.0, 1e-12);
  // The sampled curve follows that slope (float values: a coarse difference is enough).
  const double h = 1e-2;
  EXPECT_NEAR((at1(smooth, 3 + h) - at1(smooth, 3 - h)) / (2 * h), mean, 0.02);
}

TEST(Track, VectorHandlesMakeACornerAndAlignedHandlesAreCollinear) {
  RawTrack raw{ValueType::Float, 0, {key(0, {0}, Interpolation::Bezier), key(1, {1}, Interpolation::Bezier), key(2, {0})}};
  raw.keys[1].left_type = raw.keys[1].right_type = HandleType::Vector;
  const Track corner = build(raw);
  const auto [l, r] = corner.handles(1, 0);
  EXPECT_NEAR(l.time, 1.0 - 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(l.value, 1.0 - 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.value, 1.0 - 1.0 / 3.0, 1e-12);
  raw.keys[1].left_type = HandleType::Aligned;
  raw.keys[1].left_handle = {{0.5, 3.0}};
  raw.keys[1].right_type = HandleType::Free;
  raw.keys[1].right_handle = {{1.5, 1.25}};
  const Track aligned = build(raw);
  const auto [al, ar] = aligned.handles(1, 0);
  const double cross = (al.time - 1.0) * (ar.value - 1.0) - (al.value - 1.0) * (ar.time - 1.0);
  EXPECT_NEAR(cross, 0.0, 1e-12);
  EXPECT_LT(al.time, 1.0);
  EXPECT_NEAR(std::hypot(al.time - 1.0, al.value - 1.0), std::hypot(0.5, 2.0), 1e-12);  // keeps its length
}

TEST(Track, LinearRotationsSlerpAlongTheShorterArc) {
  const Quat a = glm::angleAxis(0.0, Vec3(0, 1, 0));
  const Quat b = glm::angleAxis(glm::radians(90.0), Vec3(0, 1, 0));
  // The second key given as -b: the same rotation, and the track must still take the 90-degree way.
  const Track t = build({ValueType::Rotation, 0, {key(0, {a.x, a.y, a.z, a.w}), key(1, {-b.x, -b.y, -b.z, -b.w})}});
  for (double s = 0.0; s <= 1.0; s += 0.125) {
    const auto q = at(t, s);
    const Quat expected = glm::angleAxis(glm::radians(90.0 * s), Vec3(0, 1, 0));
    const double d = std::abs(q[0] * expected.x + q[1] * expected.y + q[2] * expected.z + q[3] * expected.w);
    EXPECT_NEAR(d, 1.0, 1e-6) << s;
  }
}

TEST(Track, CurvedRotationsAreNormalised) {
  const Quat b = quat_from_euler(Vec3(0.3, 1.2, -0.4), EulerOrder::XYZ);
  const Track t = build({ValueType::Rotation, 0,
                         {key(0, {0, 0, 0, 1}, Interpolation::CatmullRom), key(1, {b.x, b.y, b.z, b.w}, Interpolation::CatmullRom),
                          key(2, {0, 0, 0, 1})}});
  for (double s = 0.0; s <= 2.0; s += 0.1) {
    const auto q = at(t, s);
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-6);
  }
}

TEST(Track, ColoursInterpolateInTheirSpace) {
  // Red to green: in linear light the midpoint is (0.5, 0.5, 0); in sRGB the encoded values meet
  // halfway; in OKLab the midpoint is the OKLab mean.
  const auto make = [](ColorSpace space) {
    RawTrack raw{ValueType::Color3, 0, {key(0, {1, 0, 0}), key(1, {0, 1, 0})}};
    raw.color_space = space;
    return build(raw);
  };
  const auto lin = at(make(ColorSpace::Linear), 0.5);
  EXPECT_NEAR(lin[0], 0.5, 1e-6);
  EXPECT_NEAR(lin[1], 0.5, 1e-6);
  const auto srgb = at(make(ColorSpace::Srgb), 0.5);
  EXPECT_NEAR(srgb[0], srgb_to_linear(0.5), 1e-6);
  const auto lab = at(make(ColorSpace::Oklab), 0.5);
  const Vec3 mid = oklab_to_linear_srgb(0.5 * (linear_srgb_to_oklab(Vec3(1, 0, 0)) + linear_srgb_to_oklab(Vec3(0, 1, 0))));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(lab[c], mid[c], 1e-5);
  // The ends are exact in every space.
  const auto end = at(make(ColorSpace::Oklab), 1.0);
  EXPECT_NEAR(end[1], 1.0, 1e-6);
}

TEST(Track, AlphaIsClampedEvenWhenAnEasingOvershoots) {
  RawKey a = key(0, {0});
  a.easing = Ease::BackInOut;
  const Track t = build({ValueType::Alpha, 0, {a, key(1, {1})}});
  for (double s = 0.0; s <= 1.0; s += 0.01) {
    EXPECT_GE(at1(t, s), 0.0F);
    EXPECT_LE(at1(t, s), 1.0F);
  }
  RawKey b = key(0, {2});
  b.easing = Ease::QuadIn;
  const Track eased = build({ValueType::Float, 0, {b, key(2, {6})}});
  EXPECT_NEAR(at1(eased, 1.0), 2.0 + 4.0 * 0.25, 1e-6);
}

TEST(Track, ExtrapolatesByEachRule) {
  const auto make = [](Extrapolation before, Extrapolation after) {
    RawTrack raw{ValueType::Float, 0, {key(1, {0}), key(2, {2}), key(3, {3})}};
    raw.before = before;
    raw.after = after;
    return build(raw);
  };
  const Track clamp = make(Extrapolation::Clamp, Extrapolation::Clamp);
  EXPECT_EQ(at1(clamp, -5), 0.0F);
  EXPECT_EQ(at1(clamp, 9), 3.0F);
  const Track linear = make(Extrapolation::Linear, Extrapolation::Linear);
  EXPECT_NEAR(at1(linear, 0.5), -1.0, 1e-6);  // slope 2 before
  EXPECT_NEAR(at1(linear, 4.0), 4.0, 1e-6);   // slope 1 after
  const Track cycle = make(Extrapolation::Cycle, Extrapolation::Cycle);
  EXPECT_EQ(at1(cycle, 3.0), 3.0F);  // on the last key: its value, not the first key's
  EXPECT_NEAR(at1(cycle, 3.5), at1(cycle, 1.5), 1e-6);
  EXPECT_NEAR(at1(cycle, 0.5), at1(cycle, 2.5), 1e-6);
  const Track offset = make(Extrapolation::CycleWithOffset, Extrapolation::CycleWithOffset);
  EXPECT_NEAR(at1(offset, 3.5), at1(offset, 1.5) + 3.0, 1e-6);
  EXPECT_NEAR(at1(offset, 0.5), at1(offset, 2.5) - 3.0, 1e-6);
  const Track pingpong = make(Extrapolation::PingPong, Extrapolation::PingPong);
  EXPECT_NEAR(at1(pingpong, 3.5), at1(pingpong, 2.5), 1e-6);
  EXPECT_NEAR(at1(pingpong, 4.75), at1(pingpong, 1.25), 1e-6);
  EXPECT_NEAR(at1(pingpong, 5.25), at1(pingpong, 1.25), 1e-6);
}

TEST(Track, ACursorGivesTheSameValuesAsASearch) {
  Pcg32 rng(7);
  RawTrack raw{ValueType::Vec3, 0, {}};
  double time = 0.0;
  for (int k = 0; k < 100; ++k) {
    const auto mode = static_cast<Interpolation>(k % 3 == 0 ? 0 : (k % 3 == 1 ? 1 : 4));
    raw.keys.push_back(key(time, {rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)}, mode));
    time += rng.uniform(0.01, 0.2);
  }
  const Track t = build(raw);
  TrackCursor cursor;
  std::vector<float> a(3), b(3);
  // Forward playback, then jumps back and forth.
  for (double s = -0.5; s < time + 0.5; s += 1.0 / 60) {
    t.sample(s, cursor, a);
    t.sample(s, b);
    EXPECT_EQ(a, b) << s;
  }
  for (int i = 0; i < 1000; ++i) {
    const double s = rng.uniform(-1.0, time + 1.0);
    t.sample(s, cursor, a);
    t.sample(s, b);
    EXPECT_EQ(a, b) << s;
  }
}

TEST(Track, WeightsHaveAsManyComponentsAsTheTrackSays) {
  const Track t = build({ValueType::Weights, 2, {key(0, {0, 1}), key(2, {1, 0})}});
  EXPECT_EQ(t.components(), 2);
  const auto w = at(t, 0.5);
  EXPECT_NEAR(w[0], 0.25, 1e-6);
  EXPECT_NEAR(w[1], 0.75, 1e-6);
}

}  // namespace
}  // namespace kinema::anim

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "anim/anim_test_util.h"
#include "kinema/anim/clip.h"
#include "kinema/anim/player.h"
#include "kinema/anim/rotation.h"

namespace kinema::anim {
namespace {
using testing::key;

RawChannel channel(std::string node, std::string property, RawTrack track) {
  return RawChannel{Target{std::move(node), -1, std::move(property)}, std::move(track)};
}

Clip build_clip(RawClip raw) {
  auto c = Clip::build(raw);
  EXPECT_TRUE(c.has_value()) << (c ? "" : c.error().message);
  return c ? std::move(*c) : Clip{};
}

Clip ramp(double duration, std::vector<Marker> markers = {}) {
  return build_clip({"ramp", {channel("ball", "x", {ValueType::Float, 0, {key(0, {0}), key(duration, {duration})}})}, markers});
}

TEST(Clip, SamplesEveryTargetIntoOneBuffer) {
  const Clip clip = build_clip({"walk",
                                {channel("ball", "translation", {ValueType::Vec3, 0, {key(0, {0, 0, 0}), key(2, {2, 4, 6})}}),
                                 channel("ball", "alpha", {ValueType::Alpha, 0, {key(0, {1}), key(1, {0})}})},
                                {}});
  ASSERT_EQ(clip.value_count(), 4u);
  EXPECT_EQ(clip.duration(), 2.0);
  std::vector<float> out(4);
  clip.sample(0.5, out);
  EXPECT_NEAR(out[0], 0.5, 1e-6);
  EXPECT_NEAR(out[2], 1.5, 1e-6);
  EXPECT_NEAR(out[3], 0.5, 1e-6);
  EXPECT_EQ(clip.find("ball", "alpha"), 1);
  EXPECT_EQ(clip.find("ball", "scale"), -1);
}

TEST(Clip, ForwardPlaybackGivesTheSameBitsAsASearch) {
  // Cursors and the per-track segment cache are only a shortcut: every kind of segment, played
  // forwards, backwards and by jumps, must sample exactly as a fresh search does.
  RawClip raw{"mix", {}, {}};
  const Interpolation modes[] = {Interpolation::Step, Interpolation::Linear, Interpolation::CatmullRom, Interpolation::Bezier};
  for (int i = 0; i < 8; ++i) {
    RawTrack track{i % 2 ? ValueType::Vec3 : ValueType::Rotation, 0, {}};
    for (int k = 0; k < 20; ++k) {
      std::vector<double> v = {std::sin(k + i), std::cos(k * 0.3), 0.5 * k - i};
      if (track.type == ValueType::Rotation) v.push_back(1.5);
      RawKey key = testing::key(0.1 * k + 0.01 * i, v, modes[(k + i) % 4]);
      if (k % 5 == 0) key.easing = Ease::SineInOut;
      track.keys.push_back(key);
    }
    track.after = i % 3 == 0 ? Extrapolation::Cycle : Extrapolation::Clamp;
    std::string node = "n";  // (not "n" + std::to_string(i): GCC 12's false -Wrestrict at -O3, its bug 105329)
    node += std::to_string(i);
    raw.channels.push_back(channel(node, "p", track));
  }
  const Clip clip = build_clip(raw);
  ClipCursor cursor = clip.make_cursor();
  std::vector<float> a(clip.value_count()), b(clip.value_count());
  std::vector<double> times;
  for (double t = -0.2; t < 3.0; t += 1.0 / 60) times.push_back(t);
  for (double t = 3.0; t > -0.2; t -= 1.0 / 45) times.push_back(t);
  for (int i = 0; i < 200; ++i) times.push_back(std::fmod(i * 0.7377, 3.2) - 0.1);
  for (double t : times) {
    clip.sample(t, cursor, a);
    clip.sample(t, b);
    ASSERT_EQ(a, b) << t;
  }
}

TEST(Clip, NamesTheChannelOfABadTrack) {
  auto bad = Clip::build({"c", {channel("ball", "x", {ValueType::Float, 0, {key(0, {0})}}),
                                channel("cube", "y", {ValueType::Float, 0, {key(1, {0}), key(0, {1})}})}, {}});
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message.rfind("channels[1] (cube/y): keys[1].time", 0), 0u) << bad.error().message;
  auto twice = Clip::build({"c", {channel("ball", "x", {ValueType::Float, 0, {key(0, {0})}}),
                                  channel("ball", "x", {ValueType::Float, 0, {key(0, {1})}})}, {}});
  ASSERT_FALSE(twice);
  EXPECT_NE(twice.error().message.find("the same target"), std::string::npos);
}

TEST(Player, PlaysPausesSeeksAndChangesSpeed) {
  const Clip clip = ramp(2.0);
  Player p(clip);
  p.advance(0.5);
  EXPECT_EQ(p.time(), 0.0);  // not playing yet
  p.play();
  p.advance(0.5);
  EXPECT_DOUBLE_EQ(p.time(), 0.5);
  p.set_speed(2.0);
  p.advance(0.25);
  EXPECT_DOUBLE_EQ(p.time(), 1.0);
  p.pause();
  p.advance(1.0);
  EXPECT_DOUBLE_EQ(p.time(), 1.0);
  p.seek(1.75);
  std::vector<float> out(1);
  p.sample(out);
  EXPECT_NEAR(out[0], 1.75, 1e-6);
  p.play();
  p.advance(1.0);  // once: stops at the end
  EXPECT_TRUE(p.finished());
  EXPECT_FALSE(p.playing());
  EXPECT_DOUBLE_EQ(p.time(), 2.0);
  p.set_speed(-1.0);
  p.play();  // a finished player restarts (from the end, backwards)
  p.advance(0.5);
  EXPECT_DOUBLE_EQ(p.time(), 1.5);
}

TEST(Player, FiresEachMarkerOncePerPassInOrder) {
  const Clip clip = ramp(1.0, {{0.0, "start"}, {0.5, "middle"}, {0.25, "quarter"}, {1.0, "end"}});
  Player p(clip);
  p.set_loop(LoopMode::Repeat, 3);
  p.play();
  std::vector<std::string> names;
  for (int i = 0; i < 400; ++i) {
    for (const MarkerEvent& e : p.advance(1.0 / 60)) names.push_back(clip.markers()[e.marker].name + std::to_string(e.loop));
  }
  const std::vector<std::string> expected = {"start0", "quarter0", "middle0", "end0", "start1", "quarter1", "middle1",
                                             "end1",   "start2",   "quarter2", "middle2", "end2"};
  EXPECT_EQ(names, expected);
  EXPECT_TRUE(p.finished());
}

TEST(Player, PingPongTurnsAroundAndLoopsForever) {
  const Clip clip = ramp(1.0, {{1.0, "turn"}, {0.0, "home"}});
  Player p(clip);
  p.set_loop(LoopMode::PingPong);
  p.play();
  int turns = 0, homes = 0;
  for (int i = 0; i < 10; ++i) {
    for (const MarkerEvent& e : p.advance(0.25)) (clip.markers()[e.marker].name == "turn" ? turns : homes)++;
  }
  // 2.5 s: out (home, turn), back (home), out again, half-way back.
  EXPECT_DOUBLE_EQ(p.time(), 0.5);
  EXPECT_EQ(turns, 1);
  EXPECT_EQ(homes, 2);
  EXPECT_FALSE(p.finished());
  p.advance(1000.0);  // a huge step ends in the right place
  EXPECT_DOUBLE_EQ(p.time(), 0.5);
}

TEST(Mixer, BlendsOverrideLayersByWeightAndFillsWithTheRestPose) {
  const Clip a = build_clip({"a", {channel("ball", "x", {ValueType::Float, 0, {key(0, {2})}})}, {}});
  const Clip b = build_clip({"b", {channel("ball", "x", {ValueType::Float, 0, {key(0, {6})}})}, {}});
  Mixer mixer;
  const int la = *mixer.add(a, 0.5);
  const int lb = *mixer.add(b, 0.5);
  ASSERT_EQ(mixer.slot_count(), 1u);
  mixer.evaluate();
  EXPECT_NEAR(mixer.pose()[0], 4.0, 1e-6);
  mixer.set_weight(lb, 0.0);
  const float rest = 10.0F;
  mixer.set_rest(0, std::span<const float>(&rest, 1));
  mixer.evaluate();
  EXPECT_NEAR(mixer.pose()[0], 0.5 * 2.0 + 0.5 * 10.0, 1e-6);
  // A cross-fade half-way through.
  mixer.set_weight(la, 1.0);
  mixer.cross_fade(la, lb, 1.0);
  mixer.advance(0.5);
  EXPECT_NEAR(mixer.weight(la), 0.5, 1e-12);
  EXPECT_NEAR(mixer.weight(lb), 0.5, 1e-12);
  mixer.advance(0.75);
  mixer.evaluate();
  EXPECT_NEAR(mixer.pose()[0], 6.0, 1e-6);
}

TEST(Mixer, BlendsRotationsOnTheSphereAndAddsAdditiveLayers) {
  const Quat q90 = glm::angleAxis(glm::radians(90.0), Vec3(0, 0, 1));
  const Clip still = build_clip({"still", {channel("arm", "rotation", {ValueType::Rotation, 0, {key(0, {0, 0, 0, 1})}})}, {}});
  const Clip turned = build_clip({"turned", {channel("arm", "rotation", {ValueType::Rotation, 0, {key(0, {q90.x, q90.y, q90.z, q90.w})}})}, {}});
  Mixer mixer;
  mixer.add(still, 0.5).value();
  mixer.add(turned, 0.5).value();
  mixer.evaluate();
  const auto q = mixer.pose();
  const Quat expected = glm::angleAxis(glm::radians(45.0), Vec3(0, 0, 1));
  EXPECT_NEAR(std::abs(q[0] * expected.x + q[1] * expected.y + q[2] * expected.z + q[3] * expected.w), 1.0, 1e-6);

  // Additive: a nod of 0 -> 30 degrees about X, at half weight, on top of the blend.
  const Quat nod = glm::angleAxis(glm::radians(30.0), Vec3(1, 0, 0));
  const Clip nodding = build_clip({"nod", {channel("arm", "rotation", {ValueType::Rotation, 0, {key(0, {0, 0, 0, 1}), key(1, {nod.x, nod.y, nod.z, nod.w})}})}, {}});
  const int add = *mixer.add(nodding, 0.5, BlendMode::Additive);
  mixer.player(add).seek(1.0);
  mixer.evaluate();
  const Quat with_nod = expected * glm::angleAxis(glm::radians(15.0), Vec3(1, 0, 0));
  const auto r = mixer.pose();
  EXPECT_NEAR(std::abs(r[0] * with_nod.x + r[1] * with_nod.y + r[2] * with_nod.z + r[3] * with_nod.w), 1.0, 1e-6);
}

TEST(Mixer, RefusesATargetWithAnotherShape) {
  const Clip a = build_clip({"a", {channel("ball", "x", {ValueType::Float, 0, {key(0, {2})}})}, {}});
  const Clip b = build_clip({"b", {channel("ball", "x", {ValueType::Vec2, 0, {key(0, {6, 1})}})}, {}});
  Mixer mixer;
  ASSERT_TRUE(mixer.add(a));
  auto bad = mixer.add(b);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("ball/x"), std::string::npos);
}

}  // namespace
}  // namespace kinema::anim

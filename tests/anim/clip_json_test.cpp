// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/anim/clip_json.h"

#include <gtest/gtest.h>

#include <fstream>

#include "kinema/anim/rotation.h"

namespace kinema::anim {
namespace {

constexpr const char* kBounce = R"({
  "format": "kinema-clip", "version": 1, "name": "bounce",
  "markers": [{"time": 0.5, "name": "hit"}],
  "tracks": [
    {"node": "ball", "property": "translation", "type": "vec3", "interpolation": "bezier", "after": "cycle",
     "keys": [{"time": 0, "value": [0, 2, 0]},
              {"time": 0.5, "value": [0, 0, 0], "leftType": "vector", "rightType": "vector"},
              {"time": 1, "value": [0, 2, 0], "easing": "quadOut"}]},
    {"node": "ball", "property": "color", "type": "color3", "colorSpace": "oklab",
     "keys": [{"time": 0, "hex": "#ff0000"}, {"time": 1, "hex": "#0000ff"}]},
    {"node": "ball", "property": "rotation", "type": "rotation", "eulerOrder": "YXZ",
     "keys": [{"time": 0, "euler": [0, 0, 0]}, {"time": 1, "euler": [0, 90, 0], "interpolation": "step"}]},
    {"node": "ball", "property": "alpha", "type": "alpha",
     "keys": [{"time": 0, "value": 1, "rightHandle": [[0.3, 0.2]], "interpolation": "bezier"}, {"time": 1, "value": 0}]}
  ]})";

TEST(ClipJson, ReadsEveryKindOfKey) {
  auto clip = clip_from_json_text(kBounce);
  ASSERT_TRUE(clip) << clip.error().message;
  EXPECT_EQ(clip->name, "bounce");
  ASSERT_EQ(clip->channels.size(), 4u);
  EXPECT_EQ(clip->markers[0].name, "hit");
  const RawTrack& pos = clip->channels[0].track;
  EXPECT_EQ(pos.after, Extrapolation::Cycle);
  EXPECT_EQ(pos.keys[1].interpolation, Interpolation::Bezier);  // the track's default
  EXPECT_EQ(pos.keys[1].left_type, HandleType::Vector);
  EXPECT_EQ(pos.keys[2].easing, Ease::QuadOut);
  EXPECT_EQ(clip->channels[1].track.color_space, ColorSpace::Oklab);
  EXPECT_DOUBLE_EQ(clip->channels[1].track.keys[1].value[2], 1.0);
  const Quat q = quat_from_euler(Vec3(0, glm::radians(90.0), 0), EulerOrder::YXZ);
  EXPECT_NEAR(clip->channels[2].track.keys[1].value[1], q.y, 1e-15);
  EXPECT_EQ(clip->channels[3].track.keys[0].right_type, HandleType::Free);  // a given handle is free
  EXPECT_TRUE(Clip::build(*clip));
}

TEST(ClipJson, RoundTripsThroughItsWriter) {
  auto clip = clip_from_json_text(kBounce);
  ASSERT_TRUE(clip);
  const nlohmann::json written = clip_to_json(*clip);
  auto again = clip_from_json(written);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(clip_to_json(*again), written);
  // The same samples.
  const Clip a = Clip::build(*clip).value(), b = Clip::build(*again).value();
  std::vector<float> va(a.value_count()), vb(b.value_count());
  for (double t = -0.5; t < 2.0; t += 0.05) {
    a.sample(t, va);
    b.sample(t, vb);
    EXPECT_EQ(va, vb) << t;
  }
}

TEST(ClipJson, NamesTheJsonPathOfABadField) {
  const auto error = [](const char* text) {
    auto c = clip_from_json_text(text);
    return c ? std::string("(read)") : c.error().message;
  };
  EXPECT_EQ(error(R"({"tracks": [{"node": "a", "property": "x", "type": "float", "keys": [{"time": "soon", "value": 1}]}]})"),
            "tracks[0].keys[0].time: expected a number, found \"soon\"");
  EXPECT_EQ(error(R"({"tracks": [{"node": "a", "property": "x", "type": "float", "keys": [{"time": 1, "value": 1}, {"time": 0, "value": 2}]}]})")
                .rfind("tracks[0]: keys[1].time: keys must be in time order", 0),
            0u);
  EXPECT_EQ(error(R"({"tracks": [{"node": "a", "property": "x", "type": "quaternion", "keys": []}]})").rfind("tracks[0].type: expected one of", 0), 0u);
  EXPECT_EQ(error(R"({"tracks": [{"node": "a", "property": "x", "type": "float", "keys": [{"time": 0, "value": 1, "easing": "bouncy"}]}]})")
                .rfind("tracks[0].keys[0].easing", 0),
            0u);
  EXPECT_EQ(error(R"({"tracks": [{"node": "a", "property": "x", "type": "float", "keyz": []}]})"), "tracks[0].keyz: not a field of this object (a misspelling?)");
  EXPECT_EQ(error(R"({"tracks": [{"node": "a", "property": "x", "type": "float", "keys": [{"time": 0}]}]})").rfind("tracks[0].keys[0]: give exactly one", 0), 0u);
  EXPECT_EQ(error(R"({"tracks": [}]})").rfind("not valid JSON", 0), 0u);
  // A number too large for a double (the fuzzer's first find: it used to throw through the reader).
  EXPECT_EQ(error(R"({"tracks": [], "duration": 9999E99999999999999999999})").rfind("not valid JSON", 0), 0u);
  EXPECT_EQ(error(R"({"name": "x"})"), "tracks: missing (a clip is a list of tracks)");
  EXPECT_EQ(error(R"({"format": "other", "tracks": []})"), "format: expected \"kinema-clip\", found \"other\"");
}

TEST(ClipJson, ReadsAndWritesFilesNamingThePath) {
  auto missing = read_clip_file("/nonexistent/clip.json");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().message, "/nonexistent/clip.json: cannot open the file");
  const std::string path = ::testing::TempDir() + "kinema_clip_test.json";
  auto clip = clip_from_json_text(kBounce);
  ASSERT_TRUE(write_clip_file(path, *clip));
  auto back = read_clip_file(path);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(clip_to_json(*back), clip_to_json(*clip));
  std::ofstream(path) << "{\"tracks\": 3}";
  auto bad = read_clip_file(path);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, path + ": tracks: expected an array, found 3");
}

// The schema in docs/ lists exactly the names the reader takes, so that it cannot drift.
TEST(ClipJson, SchemaListsTheNamesTheReaderTakes) {
  std::ifstream in(KINEMA_SOURCE_DIR "/docs/schema/clip.schema.json");
  const auto schema = nlohmann::json::parse(in, nullptr, false);
  ASSERT_FALSE(schema.is_discarded()) << "docs/schema/clip.schema.json does not parse";
  const auto& defs = schema["$defs"];
  const auto names = [](const nlohmann::json& j) { return j.get<std::vector<std::string>>(); };
  std::vector<std::string> easing, interpolation, handle, extrapolation, type, space, order;
  for (int i = 0; i < static_cast<int>(Ease::Count); ++i) easing.push_back(to_string(static_cast<Ease>(i)));
  for (int i = 0; i <= static_cast<int>(Interpolation::CubicSpline); ++i) interpolation.push_back(to_string(static_cast<Interpolation>(i)));
  for (int i = 0; i <= static_cast<int>(HandleType::AutoClamped); ++i) handle.push_back(to_string(static_cast<HandleType>(i)));
  for (int i = 0; i <= static_cast<int>(Extrapolation::PingPong); ++i) extrapolation.push_back(to_string(static_cast<Extrapolation>(i)));
  for (int i = 0; i <= static_cast<int>(ValueType::Weights); ++i) type.push_back(to_string(static_cast<ValueType>(i)));
  for (int i = 0; i <= static_cast<int>(ColorSpace::Oklab); ++i) space.push_back(to_string(static_cast<ColorSpace>(i)));
  for (int i = 0; i <= static_cast<int>(EulerOrder::XZY); ++i) order.push_back(to_string(static_cast<EulerOrder>(i)));
  EXPECT_EQ(names(defs["easing"]["enum"]), easing);
  EXPECT_EQ(names(defs["interpolation"]["enum"]), interpolation);
  EXPECT_EQ(names(defs["handleType"]["enum"]), handle);
  EXPECT_EQ(names(defs["extrapolation"]["enum"]), extrapolation);
  EXPECT_EQ(names(defs["track"]["properties"]["type"]["enum"]), type);
  EXPECT_EQ(names(defs["track"]["properties"]["colorSpace"]["enum"]), space);
  EXPECT_EQ(names(defs["track"]["properties"]["eulerOrder"]["enum"]), order);
}

TEST(ClipJson, ReadsEveryShippedClip) {
  for (const char* name : {"bouncing-ball", "easing-row", "lecture-ball"}) {
    auto clip = read_clip_file(std::string(KINEMA_SOURCE_DIR "/scenes/clips/") + name + ".json");
    ASSERT_TRUE(clip) << clip.error().message;
    EXPECT_TRUE(Clip::build(*clip)) << name;
  }
}

}  // namespace
}  // namespace kinema::anim

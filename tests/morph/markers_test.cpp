// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/morph/markers.h"

#include <string>

#include <gtest/gtest.h>

using namespace kinema;
using namespace kinema::morph;

namespace marker_tests {  // (named: the unity build puts the module's tests together)

const std::string kCsv =
    "time,jaw.x,jaw.y,jaw.z,nose.x,nose.y,nose.z\n"
    "0,0.01,-0.08,0.09,0,0.02,0.11\n"
    "0.0333333333333333,0.01,-0.081,0.09,,,\n"
    "0.0666666666666667,0.0105,-0.0825,0.0902,0,0.0201,0.1101\n";

TEST(Markers, CsvReadsWithMissingMarkersAndWritesTheSame) {
  const MarkerTrack t = parse_marker_csv(kCsv, "m.csv").value();
  ASSERT_EQ(t.marker_count(), 2U);
  ASSERT_EQ(t.frame_count(), 3U);
  EXPECT_EQ(t.names[1], "nose");
  EXPECT_EQ(t.find("jaw"), 0);
  EXPECT_EQ(t.present, (std::vector<std::uint8_t>{1, 1, 1, 0, 1, 1}));
  EXPECT_EQ(t.positions[4], glm::vec3(0.0105F, -0.0825F, 0.0902F));
  EXPECT_EQ(marker_csv_text(t), kCsv);
  // JSON and back: the same track.
  const MarkerTrack j = parse_marker_json(marker_json_text(t), "m.json").value();
  EXPECT_EQ(j.names, t.names);
  EXPECT_EQ(j.times, t.times);
  EXPECT_EQ(j.positions, t.positions);
  EXPECT_EQ(j.present, t.present);
}

TEST(Markers, BadFilesNameTheLineColumnOrField) {
  const auto csv = [](const std::string& text) {
    auto r = parse_marker_csv(text, "m.csv");
    return r ? std::string("(read)") : r.error().message;
  };
  const std::string head = "time,jaw.x,jaw.y,jaw.z\n";
  EXPECT_EQ(csv(head + "0,1,2,3\n"), "(read)");
  EXPECT_EQ(csv(head + "0,1,x,3\n"), "m.csv:2:5: \"x\" is not a number (of float range)");
  EXPECT_EQ(csv(head + "0,1,1e39,3\n"), "m.csv:2:5: \"1e39\" is not a number (of float range)");
  EXPECT_EQ(csv(head + "0,1,,3\n"), "m.csv:2:3: marker jaw has some of its fields empty (a missing marker leaves all three empty)");
  EXPECT_EQ(csv(head + "0.2,1,2,3\n0.1,1,2,3\n"), "m.csv:3:1: time 0.1 does not follow 0.2");
  EXPECT_EQ(csv(head + "0,1,2\n"), "m.csv:2: 3 fields where the header has 4");
  EXPECT_EQ(csv("time,jaw.x,jaw.z,jaw.y\n"), "m.csv:1:12: expected jaw.y after jaw.x");
  EXPECT_EQ(csv("time,jaw.x,jaw.y,jaw.z,jaw.x,jaw.y,jaw.z\n"), "m.csv:1:1: marker jaw is named twice");
  EXPECT_EQ(csv("t,jaw.x,jaw.y,jaw.z\n").rfind("m.csv:1:1: expected a header starting time", 0), 0U);
  EXPECT_EQ(csv(""), "m.csv: empty (expected a header: time,<marker>.x,<marker>.y,<marker>.z,...)");
  const auto js = [](const std::string& text) {
    auto r = parse_marker_json(text, "m.json");
    return r ? std::string("(read)") : r.error().message;
  };
  const std::string ok = R"({"format": "kinema-markers", "version": 1, "markers": ["jaw"], "frames": [{"time": 0, "positions": [[1, 2, 3]]}]})";
  EXPECT_EQ(js(ok), "(read)");
  EXPECT_EQ(js(R"({"format": "kinema-markers", "version": 1, "markers": ["jaw"], "frames": [{"time": 0, "positions": [[1, "2", 3]]}]})"),
            "m.json: frames[0].positions[0][1]: expected a number, found \"2\"");
  EXPECT_EQ(js(R"({"format": "kinema-markers", "version": 1, "markers": ["jaw"], "frames": [{"time": 0, "positions": []}]})"),
            "m.json: frames[0].positions: expected 1 positions ([x, y, z] or null), found []");
  EXPECT_EQ(js(R"({"format": "kinema-markers", "version": 1, "markers": ["jaw"], "frames": [{"time": 0, "positions": [[1, 1e39, 3]]}]})"),
            "m.json: frames[0].positions[0][1]: expected a number, found 1e+39");
  EXPECT_EQ(js(R"({"format": "kinema-markers", "version": 1, "markers": [" jaw"], "frames": []})"),
            "m.json: markers: marker \" jaw\": a name cannot start or end with a space");
  EXPECT_EQ(js(R"({"format": "kinema-markers", "version": 2, "markers": [], "frames": []})"), "m.json: version: expected 1, found 2");
  EXPECT_EQ(js(R"({"format": "kinema-markers", "version": 1, "markers": [], "frames": [], "fps": 30})"), "m.json: fps: not a field here (a misspelling?)");
  EXPECT_EQ(js("{").rfind("m.json: not valid JSON at line 1", 0), 0U);
  EXPECT_FALSE(read_marker_file("markers.txt"));
}

}  // namespace marker_tests

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/morph/live_link.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace kinema;
using namespace kinema::morph;

namespace live_link_tests {  // (named: the unity build puts the module's tests together)

// A take as Live Link Face writes it: the header, then rows of a timecode, 61, and 61 values.
std::string take_text(const std::vector<std::string>& timecodes) {
  std::string out = "Timecode,BlendShapeCount";
  for (const auto n : live_link_names()) out += "," + std::string(n);
  out += "\n";
  for (std::size_t f = 0; f < timecodes.size(); ++f) {
    out += timecodes[f] + ",61";
    for (std::size_t c = 0; c < kLiveLinkValueCount; ++c) {
      const int v = static_cast<int>((f * 61 + c * 7) % 100);  // v / 100, written without trailing zeros
      std::string d = "0." + std::string(v < 10 ? "0" : "") + std::to_string(v);
      while (d.back() == '0') d.pop_back();
      if (d.back() == '.') d.pop_back();
      out += "," + d;
    }
    out += "\n";
  }
  return out;
}

// Apple's 52 names in ARFaceAnchor.BlendShapeLocation's order, then the 9 angles; ICTFace.json's
// shapes are the same names by case and the Left/Right -> _L/_R suffix, except browInnerUp and
// cheekPuff (split into halves there) and tongueOut (no shape there), as its SOURCES.txt says.
TEST(LiveLink, ColumnsAreArkitsNamesInApplesOrder) {
  const auto names = live_link_names();
  ASSERT_EQ(names.size(), 61U);
  EXPECT_EQ(names[0], "EyeBlinkLeft");
  EXPECT_EQ(names[17], "JawOpen");
  EXPECT_EQ(names[51], "TongueOut");
  EXPECT_EQ(names[52], "HeadYaw");
  EXPECT_EQ(names[60], "RightEyeRoll");
  std::ifstream in(KINEMA_SHARED_DATA_DIR "/face/ICTFace.json");
  const nlohmann::json ict = nlohmann::json::parse(in);
  int found = 0;
  for (std::size_t c = 0; c < kArkitShapeCount; ++c) {
    std::string n(names[c]);
    n[0] = static_cast<char>(n[0] - 'A' + 'a');
    std::string sided = n;  // a side's suffix (jawLeft and mouthLeft are directions, kept as they are)
    if (sided.size() > 4 && sided.ends_with("Left")) sided = sided.substr(0, sided.size() - 4) + "_L";
    if (sided.size() > 5 && sided.ends_with("Right")) sided = sided.substr(0, sided.size() - 5) + "_R";
    bool in_ict = false;
    for (const auto& e : ict["expressions"]) in_ict = in_ict || e.get<std::string>() == n || e.get<std::string>() == sided;
    if (n == "browInnerUp" || n == "cheekPuff" || n == "tongueOut") {
      EXPECT_FALSE(in_ict) << n;
    } else {
      EXPECT_TRUE(in_ict) << n << " (column " << c << ")";
      ++found;
    }
  }
  EXPECT_EQ(found, 49);
}

TEST(LiveLink, ReadsTimecodesAndValuesAndWritesTheSameText) {
  const std::string text = take_text({"19:52:12:02.357", "19:52:12:03.357", "19:52:12:04.000", "19:52:13:00.500"});
  const LiveLinkTake take = parse_live_link_csv(text, "take.csv").value();
  ASSERT_EQ(take.frame_count(), 4U);
  EXPECT_NEAR(take.times[1], 1.0 / 60.0, 1e-9);  // (seconds since midnight, differenced)
  EXPECT_NEAR(take.times[2], (4.0 - 2.357) / 60.0, 1e-9);
  EXPECT_NEAR(take.times[3], 1.0 + (0.5 - 2.357) / 60.0, 1e-9);
  EXPECT_EQ(take.frame(1)[live_link_column("JawOpen")], 0.8F);  // (1 * 61 + 17 * 7) % 100 = 80
  EXPECT_EQ(live_link_csv_text(take), text);
  const LiveLinkTake again = parse_live_link_csv(live_link_csv_text(take), "again.csv").value();
  EXPECT_EQ(again.values, take.values);
  EXPECT_EQ(again.timecodes, take.timecodes);
  // CRLF, a subset of the columns in another order (the rest read as 0), blank lines.
  const LiveLinkTake few = parse_live_link_csv("Timecode,BlendShapeCount,JawOpen,EyeBlinkLeft\r\n\r\n00:00:00:00.000,2,0.5,0.25\r\n", "few.csv").value();
  EXPECT_EQ(few.frame(0)[17], 0.5F);
  EXPECT_EQ(few.frame(0)[0], 0.25F);
  EXPECT_EQ(few.frame(0)[1], 0.0F);
  EXPECT_EQ(live_link_timecode(3661.5, 60.0), "01:01:01:30.000");
  EXPECT_EQ(live_link_timecode(0.0125, 60.0), "00:00:00:00.750");
}

TEST(LiveLink, BadInputNamesTheLineAndColumn) {
  const auto error = [](const std::string& text, double fps = 60.0) {
    auto r = parse_live_link_csv(text, "take.csv", fps);
    return r ? std::string("(read)") : r.error().message;
  };
  const std::string head = "Timecode,BlendShapeCount,JawOpen,EyeBlinkLeft\n";
  EXPECT_EQ(error(head + "00:00:00:00.000,2,0.5,0.25\n"), "(read)");
  EXPECT_EQ(error(head + "00:00:00:00.000,2,0.5\n"), "take.csv:2: 1 values where the header has 2");
  EXPECT_EQ(error(head + "00:00:00:00.000,2,0.5,abc\n"), "take.csv:2:23: \"abc\" is not a number");
  EXPECT_EQ(error(head + "00:00:00:00.000,2,0.5,nan\n"), "take.csv:2:23: nan is not finite");
  EXPECT_EQ(error(head + "00:00:01:04.000,2,0,0\n00:00:01:03.000,2,0,0\n"), "take.csv:3:1: timecode 00:00:01:03.000 goes back from 00:00:01:04.000");
  EXPECT_EQ(error(head + "00:00:01:75.000,2,0,0\n"), "take.csv:2:1: timecode 00:00:01:75.000: frame 75 of a second at 60 fps");
  EXPECT_EQ(error(head + "00:00:01,2,0,0\n"), "take.csv:2:1: \"00:00:01\" is not a timecode (HH:MM:SS:FF.mmm)");
  EXPECT_EQ(error(head + "00:00:00:00.000,3,0,0\n"), "take.csv:2:17: BlendShapeCount \"3\" is not the 2 values that follow");
  EXPECT_EQ(error("Timecode,BlendShapeCount,JawOpen,EyeBlink_L\n").rfind("take.csv:1:34: \"EyeBlink_L\" is not a Live Link Face column", 0), 0U);
  EXPECT_EQ(error("Timecode,BlendShapeCount,JawOpen,JawOpen\n"), "take.csv:1:34: column JawOpen appears twice");
  EXPECT_EQ(error("Time,Count\n"), "take.csv:1:1: expected a header starting Timecode,BlendShapeCount, then the value columns");
  EXPECT_EQ(error(""), "take.csv: empty (expected a Live Link Face CSV header)");
  EXPECT_EQ(error(head, 0.0), "take.csv: the frame rate must be above 0 and at most 1000, not 0");
  auto missing = read_live_link_csv("/nonexistent/take.csv");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/nonexistent/take.csv"), std::string::npos);
}

}  // namespace live_link_tests

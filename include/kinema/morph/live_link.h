// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// ARKit-style facial capture as Epic's Live Link Face app records it, the CSV that Unreal and Blender
// users exchange: a header
//     Timecode,BlendShapeCount,EyeBlinkLeft,EyeLookDownLeft,...,TongueOut,HeadYaw,HeadPitch,HeadRoll,
//     LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll
// then a row per frame: the timecode HH:MM:SS:FF.mmm (hours, minutes, seconds, the frame within the
// second and its fraction), the count of values that follow (61), ARKit's 52 coefficients in Apple's
// order (ARFaceAnchor.BlendShapeLocation: eyes, jaw, mouth, brows, cheeks, nose, tongue; each in
// [0, 1]) and the head's and eyes' yaw, pitch and roll.
#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/core/result.h"

namespace kinema::morph {

inline constexpr std::size_t kArkitShapeCount = 52;    ///< Coefficients.
inline constexpr std::size_t kLiveLinkValueCount = 61;  ///< Coefficients, then 9 head and eye angles.

/// The 61 value columns' names in Live Link Face's order (EyeBlinkLeft, ..., TongueOut, HeadYaw,
/// ..., RightEyeRoll): the first 52 are ARKit's coefficients.
std::span<const std::string_view> live_link_names() noexcept;
/// The column of a name, or -1.
int live_link_column(std::string_view name) noexcept;

/// A take: one row of 61 values per frame.
struct LiveLinkTake {
  double fps = 60.0;                   ///< The timecodes' frames a second.
  std::vector<std::string> timecodes;  ///< As written ("19:52:12:02.357"), one per frame.
  std::vector<double> times;           ///< Seconds after the first frame.
  std::vector<float> values;           ///< frame_count() x 61, in live_link_names()' order.

  [[nodiscard]] std::size_t frame_count() const noexcept { return timecodes.size(); }
  [[nodiscard]] std::span<const float> frame(std::size_t f) const noexcept { return {values.data() + f * kLiveLinkValueCount, kLiveLinkValueCount}; }
};

/// Reads a Live Link Face CSV. The header's value columns may come in any order and be any of the 61
/// (those absent read as 0); strict otherwise. Errors name the file, line and column ("take.csv:7:15:
/// "abc" is not a number", "take.csv:1:40: "EyeBlink_L" is not a Live Link Face column (expected
/// EyeBlinkLeft, ...)", "take.csv:9:1: timecode 00:00:01:03.000 goes back from 00:00:01:04.000",
/// "take.csv:5: 60 values where the header has 61", "take.csv:3:17: frame 75 of a second at 60 fps").
/// `fps`: the timecodes' rate (Live Link Face records at 60).
Result<LiveLinkTake> parse_live_link_csv(std::string_view text, const std::string& source, double fps = 60.0);
Result<LiveLinkTake> read_live_link_csv(const std::string& path, double fps = 60.0);

/// `seconds` as a timecode at `fps`, HH:MM:SS:FF.mmm (for takes made by code).
std::string live_link_timecode(double seconds, double fps);

/// The take as CSV, every value in its shortest exact form: a file written so reads back the same,
/// and reads and writes again byte for byte.
std::string live_link_csv_text(const LiveLinkTake& take);
/// Writes it atomically.
Status write_live_link_csv(const std::string& path, const LiveLinkTake& take);

}  // namespace kinema::morph

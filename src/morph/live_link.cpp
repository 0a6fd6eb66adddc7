// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/morph/live_link.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include <fast_float/fast_float.h>

#include "morph/csv_fields.h"

#include "kinema/core/file.h"
#include "kinema/core/format.h"

namespace kinema::morph {
namespace {

constexpr std::array<std::string_view, kLiveLinkValueCount> kNames = {
    "EyeBlinkLeft",     "EyeLookDownLeft",  "EyeLookInLeft",     "EyeLookOutLeft",    "EyeLookUpLeft",      "EyeSquintLeft",
    "EyeWideLeft",      "EyeBlinkRight",    "EyeLookDownRight",  "EyeLookInRight",    "EyeLookOutRight",    "EyeLookUpRight",
    "EyeSquintRight",   "EyeWideRight",     "JawForward",        "JawLeft",           "JawRight",           "JawOpen",
    "MouthClose",       "MouthFunnel",      "MouthPucker",       "MouthLeft",         "MouthRight",         "MouthSmileLeft",
    "MouthSmileRight",  "MouthFrownLeft",   "MouthFrownRight",   "MouthDimpleLeft",   "MouthDimpleRight",   "MouthStretchLeft",
    "MouthStretchRight", "MouthRollLower",  "MouthRollUpper",    "MouthShrugLower",   "MouthShrugUpper",    "MouthPressLeft",
    "MouthPressRight",  "MouthLowerDownLeft", "MouthLowerDownRight", "MouthUpperUpLeft", "MouthUpperUpRight", "BrowDownLeft",
    "BrowDownRight",    "BrowInnerUp",      "BrowOuterUpLeft",   "BrowOuterUpRight",  "CheekPuff",          "CheekSquintLeft",
    "CheekSquintRight", "NoseSneerLeft",    "NoseSneerRight",    "TongueOut",         "HeadYaw",            "HeadPitch",
    "HeadRoll",         "LeftEyeYaw",       "LeftEyePitch",      "LeftEyeRoll",       "RightEyeYaw",        "RightEyePitch",
    "RightEyeRoll"};


// "HH:MM:SS:FF.mmm" (the fraction optional) in seconds at `fps`; "" or what is wrong.
std::string timecode_seconds(std::string_view t, double fps, double& seconds) {
  std::array<double, 4> part{};
  std::size_t k = 0, i = 0;
  for (; k < 4; ++k) {
    const std::size_t begin = i;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') ++i;
    if (i == begin || i - begin > 9) return "\"" + std::string(t) + "\" is not a timecode (HH:MM:SS:FF.mmm)";
    part[k] = static_cast<double>(std::stoll(std::string(t.substr(begin, i - begin))));
    if (k < 3) {
      if (i >= t.size() || t[i] != ':') return "\"" + std::string(t) + "\" is not a timecode (HH:MM:SS:FF.mmm)";
      ++i;
    }
  }
  double fraction = 0.0;
  if (i < t.size() && t[i] == '.') {
    const std::size_t begin = ++i;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') ++i;
    if (i == begin || i - begin > 9) return "\"" + std::string(t) + "\" is not a timecode (HH:MM:SS:FF.mmm)";
    fraction = static_cast<double>(std::stoll(std::string(t.substr(begin, i - begin)))) / std::pow(10.0, static_cast<double>(i - begin));
  }
  if (i != t.size()) return "\"" + std::string(t) + "\" is not a timecode (HH:MM:SS:FF.mmm)";
  if (part[1] >= 60.0 || part[2] >= 60.0) return "timecode " + std::string(t) + ": minutes and seconds run from 0 to 59";
  if (part[3] >= std::ceil(fps)) return "timecode " + std::string(t) + ": frame " + to_text(part[3]) + " of a second at " + to_text(fps) + " fps";
  seconds = part[0] * 3600.0 + part[1] * 60.0 + part[2] + (part[3] + fraction) / fps;
  return "";
}

}  // namespace

std::span<const std::string_view> live_link_names() noexcept { return kNames; }

int live_link_column(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<int>(i);
  }
  return -1;
}

Result<LiveLinkTake> parse_live_link_csv(std::string_view text, const std::string& source, double fps) {
  if (!(fps > 0.0 && fps <= 1000.0)) return fail(source + ": the frame rate must be above 0 and at most 1000, not " + to_text(fps));
  LiveLinkTake take;
  take.fps = fps;
  std::vector<int> columns;  // per value field of a row: its value column
  std::size_t line_number = 0, pos = 0;
  bool header = true;
  double first = 0.0, previous = 0.0;
  std::string previous_code;
  const auto where = [&](std::size_t column) {
    return source + ":" + std::to_string(line_number) + (column > 0 ? ":" + std::to_string(column) : "") + ": ";
  };
  std::string_view line;
  while (detail::next_csv_line(text, pos, line_number, line)) {
    const std::vector<detail::CsvField> fields = detail::split_csv_line(line);
    if (header) {
      header = false;
      if (fields.size() < 3 || fields[0].text != "Timecode" || fields[1].text != "BlendShapeCount") {
        return fail(where(1) + "expected a header starting Timecode,BlendShapeCount, then the value columns");
      }
      std::vector<char> seen(kLiveLinkValueCount, 0);
      for (std::size_t k = 2; k < fields.size(); ++k) {
        const int c = live_link_column(fields[k].text);
        if (c < 0) {
          return fail(where(fields[k].column) + "\"" + std::string(fields[k].text) +
                      "\" is not a Live Link Face column (expected EyeBlinkLeft, ..., TongueOut, HeadYaw, ..., RightEyeRoll)");
        }
        if (seen[static_cast<std::size_t>(c)] != 0) return fail(where(fields[k].column) + "column " + std::string(fields[k].text) + " appears twice");
        seen[static_cast<std::size_t>(c)] = 1;
        columns.push_back(c);
      }
      continue;
    }
    if (fields.size() != columns.size() + 2) {
      return fail(where(0) + std::to_string(fields.size() - std::min<std::size_t>(fields.size(), 2)) + " values where the header has " +
                  std::to_string(columns.size()));
    }
    double t = 0.0;
    if (auto why = timecode_seconds(fields[0].text, fps, t); !why.empty()) return fail(where(fields[0].column) + why);
    if (take.frame_count() == 0) first = t;
    if (take.frame_count() > 0 && !(t > previous)) {
      return fail(where(fields[0].column) + "timecode " + std::string(fields[0].text) + (t == previous ? " repeats " : " goes back from ") + previous_code);
    }
    previous = t;
    previous_code = std::string(fields[0].text);
    long count = 0;
    const auto r = std::from_chars(fields[1].text.data(), fields[1].text.data() + fields[1].text.size(), count);
    if (r.ec != std::errc() || r.ptr != fields[1].text.data() + fields[1].text.size() || count != static_cast<long>(columns.size())) {
      return fail(where(fields[1].column) + "BlendShapeCount \"" + std::string(fields[1].text) + "\" is not the " + std::to_string(columns.size()) +
                  " values that follow");
    }
    take.timecodes.push_back(previous_code);
    take.times.push_back(t - first);
    take.values.resize(take.values.size() + kLiveLinkValueCount, 0.0F);
    float* row = take.values.data() + take.values.size() - kLiveLinkValueCount;
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const detail::CsvField& f = fields[k + 2];
      float v = 0.0F;
      const auto parsed = fast_float::from_chars(f.text.data(), f.text.data() + f.text.size(), v);
      if (parsed.ec != std::errc() || parsed.ptr != f.text.data() + f.text.size() || f.text.empty()) {
        return fail(where(f.column) + "\"" + std::string(f.text) + "\" is not a number");
      }
      if (!std::isfinite(v)) return fail(where(f.column) + std::string(f.text) + " is not finite");
      row[columns[k]] = v;
    }
  }
  if (header) return fail(source + ": empty (expected a Live Link Face CSV header)");
  return take;
}

Result<LiveLinkTake> read_live_link_csv(const std::string& path, double fps) {
  auto text = read_whole_file(path);
  if (!text) return tl::unexpected(text.error());
  return parse_live_link_csv(*text, path, fps);
}

std::string live_link_timecode(double seconds, double fps) {
  const double s = std::max(0.0, seconds);
  const auto whole = static_cast<long long>(std::floor(s));
  const double frames = (s - static_cast<double>(whole)) * fps;
  long long frame = static_cast<long long>(std::floor(frames));
  long long milli = std::llround((frames - static_cast<double>(frame)) * 1000.0);
  if (milli == 1000) {
    milli = 0;
    ++frame;
  }
  char buf[48];
  std::snprintf(buf, sizeof buf, "%02lld:%02lld:%02lld:%02lld.%03lld", whole / 3600, whole / 60 % 60, whole % 60, frame, milli);
  return buf;
}

std::string live_link_csv_text(const LiveLinkTake& take) {
  std::string out = "Timecode,BlendShapeCount";
  for (const std::string_view n : kNames) {
    out += ',';
    out += n;
  }
  out += '\n';
  const std::string count = std::to_string(kLiveLinkValueCount);
  for (std::size_t f = 0; f < take.frame_count(); ++f) {
    out += take.timecodes[f];
    out += ',';
    out += count;
    for (const float v : take.frame(f)) {
      out += ',';
      out += to_shortest_text(v);
    }
    out += '\n';
  }
  return out;
}

Status write_live_link_csv(const std::string& path, const LiveLinkTake& take) { return write_file_atomically(path, live_link_csv_text(take)); }

}  // namespace kinema::morph

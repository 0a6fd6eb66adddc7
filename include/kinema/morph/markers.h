// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Tracked facial markers (or detected landmarks): the 3D position of each named marker, frame by
// frame, in metres in the capture's space; a marker may be missing in any frame (occluded, not
// detected). What the solver fits blend-shape weights to. Two file forms:
//   CSV   time,<name>.x,<name>.y,<name>.z,<name>.x,...   one row per frame, seconds increasing;
//         a missing marker's three fields empty.
//   JSON  {"format": "kinema-markers", "version": 1, "markers": ["<name>", ...],
//          "frames": [{"time": 0.0, "positions": [[x, y, z] or null, ...]}, ...]}
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "kinema/core/result.h"

namespace kinema::morph {

struct MarkerTrack {
  std::vector<std::string> names;      ///< Unique, non-empty, no commas.
  std::vector<double> times;           ///< Seconds, increasing.
  std::vector<glm::vec3> positions;    ///< frame_count() x marker_count() (metres; 0 where missing).
  std::vector<std::uint8_t> present;   ///< frame_count() x marker_count(): 1 seen, 0 missing.

  [[nodiscard]] std::size_t frame_count() const noexcept { return times.size(); }
  [[nodiscard]] std::size_t marker_count() const noexcept { return names.size(); }
  /// The marker of that name, or -1.
  [[nodiscard]] int find(std::string_view name) const noexcept;
};

/// Reads the CSV form. Errors name the file, line and column ("m.csv:4:17: "x" is not a number",
/// "m.csv:1:14: expected jaw.y after jaw.x", "m.csv:6:1: time 0.1 does not follow 0.2",
/// "m.csv:5:2: marker jaw has some of its fields empty (a missing marker leaves all three empty)").
Result<MarkerTrack> parse_marker_csv(std::string_view text, const std::string& source);
/// Reads the JSON form; errors name the field ("m.json: frames[3].positions[2][1]: expected a number").
Result<MarkerTrack> parse_marker_json(std::string_view text, const std::string& source);
/// Reads either, by the file's extension (.csv or .json).
Result<MarkerTrack> read_marker_file(const std::string& path);

std::string marker_csv_text(const MarkerTrack& track);
std::string marker_json_text(const MarkerTrack& track);
/// Writes either, by the extension, atomically.
Status write_marker_file(const std::string& path, const MarkerTrack& track);

}  // namespace kinema::morph

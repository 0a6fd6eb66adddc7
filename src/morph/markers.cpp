// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/morph/markers.h"

#include <cmath>

#include <fast_float/fast_float.h>

#include "morph/csv_fields.h"

#include "core/json_fields.h"
#include "kinema/core/file.h"
#include "kinema/core/format.h"

namespace kinema::morph {
namespace {

using json_fields::json;


bool number(std::string_view s, double& out) {
  const auto r = fast_float::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(out);
}

// The track's names: unique, non-empty, no commas or line breaks; "" or what is wrong.
std::string check_names(const std::vector<std::string>& names) {
  for (std::size_t m = 0; m < names.size(); ++m) {
    if (names[m].empty()) return "marker " + std::to_string(m) + " has no name";
    if (names[m].find_first_of(",\n\r") != std::string::npos) return "marker \"" + names[m] + "\": a name cannot hold a comma or a line break";
    if (names[m].front() == ' ' || names[m].front() == '\t' || names[m].back() == ' ' || names[m].back() == '\t') {
      return "marker \"" + names[m] + "\": a name cannot start or end with a space";
    }
    for (std::size_t k = 0; k < m; ++k) {
      if (names[k] == names[m]) return "marker " + names[m] + " is named twice";
    }
  }
  return "";
}

}  // namespace

int MarkerTrack::find(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

Result<MarkerTrack> parse_marker_csv(std::string_view text, const std::string& source) {
  MarkerTrack track;
  std::size_t line_number = 0, pos = 0;
  bool header = true;
  const auto where = [&](std::size_t column) { return source + ":" + std::to_string(line_number) + ":" + std::to_string(column) + ": "; };
  std::string_view line;
  while (detail::next_csv_line(text, pos, line_number, line)) {
    const std::vector<detail::CsvField> fields = detail::split_csv_line(line);
    if (header) {
      header = false;
      if (fields[0].text != "time") return fail(where(1) + "expected a header starting time, then <marker>.x,<marker>.y,<marker>.z per marker");
      if ((fields.size() - 1) % 3 != 0) return fail(where(fields.back().column) + "the header's marker columns do not come in threes (.x, .y, .z)");
      for (std::size_t k = 1; k < fields.size(); k += 3) {
        const std::string_view x = fields[k].text;
        if (x.size() < 3 || !x.ends_with(".x")) return fail(where(fields[k].column) + "expected <marker>.x, found \"" + std::string(x) + "\"");
        const std::string name(x.substr(0, x.size() - 2));
        for (int c = 1; c < 3; ++c) {
          const std::string want = name + (c == 1 ? ".y" : ".z");
          if (fields[k + static_cast<std::size_t>(c)].text != want) {
            return fail(where(fields[k + static_cast<std::size_t>(c)].column) + "expected " + want + " after " + name + (c == 1 ? ".x" : ".y"));
          }
        }
        track.names.push_back(name);
      }
      if (auto why = check_names(track.names); !why.empty()) return fail(where(1) + why);
      continue;
    }
    if (fields.size() != 1 + 3 * track.marker_count()) {
      return fail(source + ":" + std::to_string(line_number) + ": " + std::to_string(fields.size()) + " fields where the header has " +
                  std::to_string(1 + 3 * track.marker_count()));
    }
    double t = 0.0;
    if (!number(fields[0].text, t)) return fail(where(fields[0].column) + "\"" + std::string(fields[0].text) + "\" is not a time in seconds");
    if (!track.times.empty() && !(t > track.times.back())) {
      return fail(where(fields[0].column) + "time " + std::string(fields[0].text) + " does not follow " + to_text(track.times.back()));
    }
    track.times.push_back(t);
    for (std::size_t m = 0; m < track.marker_count(); ++m) {
      const detail::CsvField* f = &fields[1 + 3 * m];
      const int empty = (f[0].text.empty() ? 1 : 0) + (f[1].text.empty() ? 1 : 0) + (f[2].text.empty() ? 1 : 0);
      if (empty == 3) {
        track.positions.emplace_back(0.0F);
        track.present.push_back(0);
        continue;
      }
      if (empty != 0) {
        return fail(where(f[0].column) + "marker " + track.names[m] + " has some of its fields empty (a missing marker leaves all three empty)");
      }
      glm::vec3 p;
      for (int c = 0; c < 3; ++c) {
        double v = 0.0;
        if (!number(f[c].text, v) || !std::isfinite(static_cast<float>(v))) {
          return fail(where(f[c].column) + "\"" + std::string(f[c].text) + "\" is not a number (of float range)");
        }
        p[c] = static_cast<float>(v);
      }
      track.positions.push_back(p);
      track.present.push_back(1);
    }
  }
  if (header) return fail(source + ": empty (expected a header: time,<marker>.x,<marker>.y,<marker>.z,...)");
  return track;
}

Result<MarkerTrack> parse_marker_json(std::string_view text, const std::string& source) {
  using namespace json_fields;
  auto parsed = json_fields::parse(text);
  if (!parsed) return fail(source + ": " + parsed.error().message);
  const json& j = *parsed;
  const auto error = [&](const Error& e) { return fail(source + ": " + e.message); };
  if (!j.is_object()) return error(wrong("", "an object", j).value());
  if (auto ok = known(j, "", {"format", "version", "description", "markers", "frames"}); !ok) return error(ok.error());
  if (!j.contains("format") || j["format"] != "kinema-markers") return error(wrong("format", "\"kinema-markers\"", j.value("format", json())).value());
  if (!j.contains("version") || j["version"] != 1) return error(wrong("version", "1", j.value("version", json())).value());
  MarkerTrack track;
  if (!j.contains("markers") || !j["markers"].is_array()) return error(wrong("markers", "an array of names", j.value("markers", json())).value());
  for (std::size_t m = 0; m < j["markers"].size(); ++m) {
    const json& n = j["markers"][m];
    if (!n.is_string()) return error(wrong("markers[" + std::to_string(m) + "]", "a name", n).value());
    track.names.push_back(n.get<std::string>());
  }
  if (auto why = check_names(track.names); !why.empty()) return fail(source + ": markers: " + why);
  if (!j.contains("frames") || !j["frames"].is_array()) return error(wrong("frames", "an array of frames", j.value("frames", json())).value());
  for (std::size_t f = 0; f < j["frames"].size(); ++f) {
    const json& frame = j["frames"][f];
    const std::string at = "frames[" + std::to_string(f) + "]";
    if (!frame.is_object()) return error(wrong(at, "an object", frame).value());
    if (auto ok = known(frame, at, {"time", "positions"}); !ok) return error(ok.error());
    if (!frame.contains("time") || !frame["time"].is_number()) return error(wrong(at + ".time", "a time in seconds", frame.value("time", json())).value());
    const double time = frame["time"].get<double>();
    if (!std::isfinite(time)) return error(wrong(at + ".time", "a time in seconds", frame["time"]).value());
    if (!track.times.empty() && !(time > track.times.back())) {
      return fail(source + ": " + at + ".time: " + to_text(time) + " does not follow " + to_text(track.times.back()));
    }
    track.times.push_back(time);
    const json& positions = frame.value("positions", json());
    if (!positions.is_array() || positions.size() != track.marker_count()) {
      return error(wrong(at + ".positions", std::to_string(track.marker_count()) + " positions ([x, y, z] or null)", positions).value());
    }
    for (std::size_t m = 0; m < track.marker_count(); ++m) {
      if (positions[m].is_null()) {
        track.positions.emplace_back(0.0F);
        track.present.push_back(0);
        continue;
      }
      glm::vec3 p;
      if (auto ok = vec3(positions[m], at + ".positions[" + std::to_string(m) + "]", p); !ok) return error(ok.error());
      track.positions.push_back(p);
      track.present.push_back(1);
    }
  }
  return track;
}

Result<MarkerTrack> read_marker_file(const std::string& path) {
  const bool csv = path.ends_with(".csv"), js = path.ends_with(".json");
  if (!csv && !js) return fail(path + ": expected a .csv or .json marker file");
  auto text = read_whole_file(path);
  if (!text) return tl::unexpected(text.error());
  return csv ? parse_marker_csv(*text, path) : parse_marker_json(*text, path);
}

std::string marker_csv_text(const MarkerTrack& track) {
  std::string out = "time";
  for (const std::string& n : track.names) out += "," + n + ".x," + n + ".y," + n + ".z";
  out += '\n';
  for (std::size_t f = 0; f < track.frame_count(); ++f) {
    out += to_shortest_text(track.times[f]);
    for (std::size_t m = 0; m < track.marker_count(); ++m) {
      const std::size_t i = f * track.marker_count() + m;
      if (track.present[i] == 0) {
        out += ",,,";
        continue;
      }
      for (int c = 0; c < 3; ++c) out += "," + to_shortest_text(track.positions[i][c]);
    }
    out += '\n';
  }
  return out;
}

std::string marker_json_text(const MarkerTrack& track) {
  // Numbers as their shortest exact text, through the JSON library's own float output.
  nlohmann::ordered_json j = {{"format", "kinema-markers"}, {"version", 1}, {"markers", track.names}};
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  for (std::size_t f = 0; f < track.frame_count(); ++f) {
    nlohmann::ordered_json positions = nlohmann::ordered_json::array();
    for (std::size_t m = 0; m < track.marker_count(); ++m) {
      const std::size_t i = f * track.marker_count() + m;
      if (track.present[i] == 0) {
        positions.push_back(nullptr);
      } else {
        positions.push_back({track.positions[i].x, track.positions[i].y, track.positions[i].z});
      }
    }
    frames.push_back({{"time", track.times[f]}, {"positions", positions}});
  }
  j["frames"] = frames;
  return j.dump() + "\n";
}

Status write_marker_file(const std::string& path, const MarkerTrack& track) {
  if (path.ends_with(".csv")) return write_file_atomically(path, marker_csv_text(track));
  if (path.ends_with(".json")) return write_file_atomically(path, marker_json_text(track));
  return fail(path + ": expected a .csv or .json marker file name");
}

}  // namespace kinema::morph

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "parse.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <charconv>
#include <cstdio>
#include <cstdlib>

namespace kinema::cli {

namespace {
std::vector<std::string> split(const std::string& text, const std::string& separators) {
  std::vector<std::string> parts;
  std::string current;
  bool any = false;
  for (char c : text) {
    if (separators.find(c) != std::string::npos) {
      if (any) parts.push_back(current);
      current.clear();
      any = false;
    } else {
      current += c;
      any = true;
    }
  }
  if (any) parts.push_back(current);
  return parts;
}

// Commas separate coordinates: an empty coordinate ("1,,2") is an error, not skipped.
std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> parts{""};
  for (char c : text) {
    if (c == ',') parts.emplace_back();
    else parts.back() += c;
  }
  return parts;
}
}  // namespace

Result<double> parse_number(const std::string& text) {
  if (text.empty()) return fail("expected a number, found nothing");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') return fail("\"" + text + "\" is not a number");
  if (!std::isfinite(v) || errno == ERANGE) return fail("\"" + text + "\" is not a finite number");
  return v;
}

Result<std::vector<double>> parse_number_list(const std::string& text) {
  std::vector<double> out;
  const auto parts = split_commas(text);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    auto v = parse_number(parts[i]);
    if (!v) return tl::unexpected(v.error().within("item " + std::to_string(i)));
    out.push_back(*v);
  }
  return out;
}

Result<std::vector<std::vector<double>>> parse_points(const std::string& text) {
  std::vector<std::vector<double>> out;
  const auto items = split(text, " \t\n;");
  for (std::size_t i = 0; i < items.size(); ++i) {
    auto coords = parse_number_list(items[i]);
    const std::string where = "point " + std::to_string(i) + " (\"" + items[i] + "\")";
    if (!coords) return tl::unexpected(Error{where + ": " + coords.error().message});
    if (coords->size() != 2 && coords->size() != 3)
      return fail(where + ": expected 2 or 3 coordinates, found " + std::to_string(coords->size()));
    if (!out.empty() && coords->size() != out.front().size())
      return fail(where + ": has " + std::to_string(coords->size()) + " coordinates but point 0 has " +
                  std::to_string(out.front().size()));
    out.push_back(std::move(*coords));
  }
  return out;
}

Result<TimedPoints> parse_timed_points(const std::string& text) {
  TimedPoints out;
  const auto items = split(text, " \t\n;");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string where = "key " + std::to_string(i) + " (\"" + items[i] + "\")";
    const auto colon = items[i].find(':');
    if (colon == std::string::npos) return fail(where + ": expected t:x,y");
    auto t = parse_number(items[i].substr(0, colon));
    if (!t) return tl::unexpected(Error{where + ": time " + t.error().message});
    auto p = parse_points(items[i].substr(colon + 1));
    if (!p || p->size() != 1)
      return fail(where + ": " + (p ? std::string("expected one point after the colon") : p.error().message));
    if (!out.points.empty() && (*p)[0].size() != out.points.front().size())
      return fail(where + ": has a different number of coordinates from key 0");
    out.times.push_back(*t);
    out.points.push_back((*p)[0]);
  }
  return out;
}

Result<std::vector<double>> sample_times(const std::string& at, double fps, double end, std::size_t max_samples) {
  if (!at.empty() && fps > 0.0) return fail("give --at or --fps, not both");
  if (!at.empty()) {
    auto t = parse_number_list(at);
    if (!t) return tl::unexpected(t.error().within("--at"));
    return t;
  }
  if (!(fps > 0.0) || !std::isfinite(fps)) return fail("--fps: expected a rate above 0 (or give --at)");
  if (end * fps > static_cast<double>(max_samples)) return fail("--fps: more than " + std::to_string(max_samples) + " samples");
  std::vector<double> times;
  for (long long i = 0;; ++i) {
    const double t = static_cast<double>(i) / fps;
    if (t > end + 1e-9) break;
    times.push_back(t);
  }
  if (times.empty() || std::abs(times.back() - end) > 1e-9) times.push_back(end);
  return times;
}

double for_output(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  double y = std::strtod(buf, nullptr);
  return y == 0.0 ? 0.0 : y;  // no "-0"
}

double for_output(float x) {
  // The shortest decimal that reads back as the same float: 2.1 for 2.1F, not 2.09999990463257.
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, x).ptr;
  double y = std::strtod(std::string(buf, end).c_str(), nullptr);
  return y == 0.0 ? 0.0 : y;
}

bool has_suffix(const std::string& path, const std::string& suffix) {
  if (path.size() < suffix.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), path.rbegin(), [](char a, char b) { return std::tolower(static_cast<unsigned char>(a)) == b; });
}

bool is_gltf(const std::string& path) { return has_suffix(path, ".gltf") || has_suffix(path, ".glb"); }
bool is_bvh(const std::string& path) { return has_suffix(path, ".bvh"); }

}  // namespace kinema::cli

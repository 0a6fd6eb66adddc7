// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Parsing of the command line's number lists, with errors that name the argument and the item.
#include <string>
#include <vector>

#include "kinema/core/result.h"

namespace kinema::cli {

/// A finite number, the whole of `text` ("1.5", "-2e3"); the error quotes the text.
Result<double> parse_number(const std::string& text);

/// Comma-separated numbers: "0,1,2.5".
Result<std::vector<double>> parse_number_list(const std::string& text);

/// Points separated by spaces (or semicolons), coordinates by commas: "x,y x,y" or "x,y,z ...".
/// Every point has the same number of coordinates, 2 or 3. Errors name the point by its index.
Result<std::vector<std::vector<double>>> parse_points(const std::string& text);

/// Timed points "t:x,y t:x,y ..." (or 3D): the time before the colon.
struct TimedPoints {
  std::vector<double> times;
  std::vector<std::vector<double>> points;
};
Result<TimedPoints> parse_timed_points(const std::string& text);

/// The times a command samples at: those of `at` ("t1,t2,...", errors named "--at: ...") or, with
/// `fps` > 0, 0, 1/fps, 2/fps, ... up to `end` (s), and `end` itself; never both, and at most
/// `max_samples` from a rate.
Result<std::vector<double>> sample_times(const std::string& at, double fps, double end, std::size_t max_samples);

/// Whether `path` ends with `suffix` (given in lower case), ignoring case: ".GLB" is ".glb".
bool has_suffix(const std::string& path, const std::string& suffix);
/// A .gltf or .glb path; a .bvh path.
bool is_gltf(const std::string& path);
bool is_bvh(const std::string& path);

/// A number written for people: at most 15 significant digits, so 140.352 prints as 140.352 and
/// not as 140.35199999999998.
double for_output(double x);
/// A float written as the shortest decimal that reads back as the same float (2.1 for 2.1F).
double for_output(float x);

}  // namespace kinema::cli

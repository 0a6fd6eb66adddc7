// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// compare_samples REFERENCE OUTPUT TOLERANCE: checks that `kinema sample` output (OUTPUT) has the
// shape of a reference_samples.json file (REFERENCE) and agrees with it within TOLERANCE, q and -q
// counting as the same rotation. For a reference_skinning.json (it has "meshes"), checks `kinema pose`
// output instead: the same joints (three.js's sanitised names) and vertices, every position within
// TOLERANCE times the model's size (the diagonal of the reference's box). Prints the worst
// difference; exits 1 on any mismatch.
// compare_samples BVH_REFERENCE OUTPUT TOLERANCE FILE SAMPLES: checks `kinema sample FILE.bvh --at
// t0,t1,...` output against ../shared/data/bvh/reference.json's files[FILE][SAMPLES] (its frames in
// the order of the times): every listed joint's world position within TOLERANCE times the figure's
// height (the y extent of the output's joints at the first time), its rotation within TOLERANCE.
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "three_names.h"

namespace {
int failures = 0;
double worst = 0.0;

void check(bool ok, const std::string& what) {
  if (!ok && failures++ < 20) std::cerr << "mismatch: " << what << "\n";
}

void compare(const nlohmann::json& a, const nlohmann::json& b, double tol, const std::string& where, bool quaternion) {
  check(a.is_array() && b.is_array() && a.size() == b.size(), where + ": sizes differ");
  if (!a.is_array() || !b.is_array() || a.size() != b.size()) return;
  double dot = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) dot += a[i].get<double>() * b[i].get<double>();
  const double sign = quaternion && dot < 0.0 ? -1.0 : 1.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = std::abs(sign * a[i].get<double>() - b[i].get<double>());
    worst = std::max(worst, d);
    check(d <= tol, where + "[" + std::to_string(i) + "]: " + a[i].dump() + " vs " + b[i].dump());
  }
}
using kinema::test::three_name;

int compare_skinning(const nlohmann::json& ref, const nlohmann::json& out, double tol) {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const auto& m : ref["meshes"])
    for (const auto& frame : m["positions"])
      for (std::size_t i = 0; i < frame.size(); ++i) {
        lo[i % 3] = std::min(lo[i % 3], frame[i].get<double>());
        hi[i % 3] = std::max(hi[i % 3], frame[i].get<double>());
      }
  const double size = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
  const double abs_tol = tol * size;
  compare(ref["times"], out["times"], 1e-12, "times", false);
  check(ref["joints"].size() == out["joints"].size(), "joint count");
  for (std::size_t j = 0; j < std::min(ref["joints"].size(), out["joints"].size()); ++j) {
    const std::string where = "joints[" + std::to_string(j) + "]";
    check(three_name(out["joints"][j]["name"].get<std::string>()) == ref["joints"][j]["name"].get<std::string>(), where + ".name");
    for (std::size_t f = 0; f < ref["joints"][j]["positions"].size(); ++f) {
      compare(ref["joints"][j]["positions"][f], out["joints"][j]["positions"][f], abs_tol, where + ".positions[" + std::to_string(f) + "]", false);
    }
  }
  check(ref["meshes"].size() == out["meshes"].size(), "mesh count");
  for (std::size_t m = 0; m < std::min(ref["meshes"].size(), out["meshes"].size()); ++m) {
    const auto& a = ref["meshes"][m];
    const auto& b = out["meshes"][m];
    const std::string where = "meshes[" + std::to_string(m) + "]";
    check(a["vertexCount"] == b["vertexCount"], where + ".vertexCount");
    check(a["vertices"] == b["vertices"], where + ".vertices");
    for (std::size_t f = 0; f < a["positions"].size(); ++f) {
      compare(a["positions"][f], b["positions"][f], abs_tol, where + ".positions[" + std::to_string(f) + "]", false);
    }
  }
  std::cout << "worst difference " << worst << " (" << worst / size << " of the model's size " << size << "), " << failures << " mismatches\n";
  return failures == 0 ? 0 : 1;
}

int compare_bvh(const nlohmann::json& ref, const nlohmann::json& out, double tol, const std::string& file, const std::string& samples_key) {
  const auto& samples = ref["files"][file][samples_key];
  check(samples.is_object() && !samples.empty(), "no samples " + samples_key + " for " + file);
  std::map<std::string, std::size_t> index;
  for (std::size_t j = 0; j < out["joints"].size(); ++j) index[out["joints"][j]["name"].get<std::string>()] = j;
  double lo = 1e300, hi = -1e300;
  for (const auto& joint : out["joints"]) {
    lo = std::min(lo, joint["positions"][0][1].get<double>());
    hi = std::max(hi, joint["positions"][0][1].get<double>());
  }
  const double height = hi - lo;
  std::size_t k = 0;
  for (const auto& [frame, sample] : samples.items()) {
    check(k < out["times"].size(), "fewer times than the reference's frames");
    if (k >= out["times"].size()) break;
    for (const auto& [key, expected] : sample["joints"].items()) {
      // "ENDSITE(first under LeftHand, parent LFingers)" is Kinema's "LFingers_End".
      std::string name = key;
      const auto parent = key.find("parent ");
      if (key.rfind("ENDSITE", 0) == 0 && parent != std::string::npos) name = key.substr(parent + 7, key.size() - parent - 8) + "_End";
      check(index.count(name) == 1, "no joint " + name);
      if (index.count(name) != 1) continue;
      const auto& joint = out["joints"][index[name]];
      compare(expected["world_position"], joint["positions"][k], tol * height, file + " " + frame + " " + name + ".position", false);
      if (expected.contains("world_quaternion_xyzw")) {
        compare(expected["world_quaternion_xyzw"], joint["rotations"][k], tol, file + " " + frame + " " + name + ".rotation", true);
      }
    }
    ++k;
  }
  std::cout << "worst difference " << worst << " (figure height " << height << "), " << failures << " mismatches\n";
  return failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && argc != 6) {
    std::cerr << "usage: compare_samples REFERENCE OUTPUT TOLERANCE [BVH_FILE SAMPLES_KEY]\n";
    return 2;
  }
  std::ifstream ra(argv[1]), rb(argv[2]);
  const auto ref = nlohmann::json::parse(ra, nullptr, false);
  const auto out = nlohmann::json::parse(rb, nullptr, false);
  if (ref.is_discarded() || out.is_discarded()) {
    std::cerr << "compare_samples: cannot parse " << (ref.is_discarded() ? argv[1] : argv[2]) << "\n";
    return 1;
  }
  const double tol = std::stod(argv[3]);
  if (argc == 6) return compare_bvh(ref, out, tol, argv[4], argv[5]);
  if (ref.contains("meshes")) return compare_skinning(ref, out, tol);
  compare(ref["times"], out["times"], 1e-12, "times", false);
  check(ref["nodes"].size() == out["nodes"].size(), "node count");
  for (std::size_t n = 0; n < std::min(ref["nodes"].size(), out["nodes"].size()); ++n) {
    const auto& a = ref["nodes"][n];
    const auto& b = out["nodes"][n];
    const std::string where = "nodes[" + std::to_string(n) + "]";
    check(a["node"] == b["node"], where + ".node");
    check(a.value("name", std::string()) == b.value("name", std::string()), where + ".name");
    check(a["samples"].size() == b["samples"].size(), where + ".samples count");
    for (std::size_t i = 0; i < std::min(a["samples"].size(), b["samples"].size()); ++i) {
      const auto& sa = a["samples"][i];
      const auto& sb = b["samples"][i];
      const std::string at = where + ".samples[" + std::to_string(i) + "]";
      for (const char* key : {"translation", "rotation", "scale", "weights"}) {
        check(sa.contains(key) == sb.contains(key), at + "." + key + " present in one only");
        if (sa.contains(key) && sb.contains(key)) compare(sa[key], sb[key], tol, at + "." + key, std::string(key) == "rotation");
      }
    }
  }
  std::cout << "worst difference " << worst << ", " << failures << " mismatches\n";
  return failures == 0 ? 0 : 1;
}

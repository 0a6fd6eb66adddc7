// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The BVH writer: the clip sampled into poses frame by frame, the hierarchy laid out from the
// skeleton, and every rotation written as Euler angles in the chosen order, continuous in time.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "kinema/mocap/bvh.h"
#include "kinema/skeleton/clip_binding.h"

namespace kinema::mocap {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Of the angle triples that give the same rotation as `a` (each angle moved by whole turns, and the
// other Tait-Bryan solution (a + pi, pi - b, c + pi) for the order's first, middle and last axes),
// the one nearest `previous`.
glm::dvec3 nearest_equivalent(const glm::dvec3& a, const glm::dvec3& previous, anim::EulerOrder order) {
  const char* name = anim::to_string(order);
  const int i = name[0] - 'X', j = name[1] - 'X', k = name[2] - 'X';
  glm::dvec3 other = a;
  other[i] += kPi;
  other[j] = kPi - a[j];
  other[k] += kPi;
  const auto unwrap = [&](glm::dvec3 v) {
    for (int c = 0; c < 3; ++c) v[c] += 2.0 * kPi * std::round((previous[c] - v[c]) / (2.0 * kPi));
    return v;
  };
  const glm::dvec3 first = unwrap(a), second = unwrap(other);
  return glm::length(first - previous) <= glm::length(second - previous) ? first : second;
}

void append_number(std::string& out, double v, int precision) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", precision, v);
  // A value that rounds to zero prints as zero without a sign.
  if (buffer[0] == '-') {
    bool zero = true;
    for (const char* c = buffer + 1; *c != '\0'; ++c) zero = zero && (*c == '0' || *c == '.');
    if (zero) {
      out.append(buffer + 1);
      return;
    }
  }
  out.append(buffer);
}

std::string bvh_name(const std::string& name, std::size_t joint) {
  if (name.empty()) return "joint" + std::to_string(joint);
  std::string s = name;
  for (char& c : s) {
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '{' || c == '}') c = '_';
  }
  return s;
}

}  // namespace

Result<BvhText> write_bvh(const skeleton::Skeleton& skeleton, const anim::Clip& clip, const BvhWriteOptions& options) {
  const std::size_t n = skeleton.joint_count();
  if (n == 0) return fail("write_bvh: the skeleton has no joints");
  const double frame_time = options.frame_time > 0.0 ? options.frame_time : 1.0 / 30.0;
  if (!std::isfinite(frame_time)) return fail("write_bvh: frame_time must be a finite number of seconds above 0");
  if (options.precision < 0 || options.precision > 12) return fail("write_bvh: precision must be from 0 to 12 digits");
  const double duration = std::max(0.0, clip.duration());
  const double frames_needed = std::floor(duration / frame_time + 1e-6) + 1.0;
  if (frames_needed > 1e7) return fail("write_bvh: " + std::to_string(frames_needed) + " frames is more than 10 million");
  const auto frames = static_cast<std::size_t>(frames_needed);

  BvhText out;
  // The poses, frame by frame.
  std::vector<skeleton::Pose> poses(frames);
  skeleton::ClipSampler sampler(skeleton, clip);
  float worst_scale = 0.0F;
  for (std::size_t f = 0; f < frames; ++f) {
    sampler.sample(std::min(static_cast<double>(f) * frame_time, duration), poses[f]);
    for (std::size_t j = 0; j < n; ++j) {
      const glm::vec3 s = poses[f].scale[j];
      worst_scale = std::max({worst_scale, std::abs(s.x - 1.0F), std::abs(s.y - 1.0F), std::abs(s.z - 1.0F)});
    }
  }
  if (worst_scale > 1e-4F) out.warnings.push_back("BVH has no scale: joint scales (up to " + std::to_string(1.0F + worst_scale) + ") were dropped");

  const std::span<const int> parents = skeleton.parents();
  std::vector<int> child_count(n, 0);
  for (std::size_t j = 0; j < n; ++j) {
    if (parents[j] >= 0) ++child_count[static_cast<std::size_t>(parents[j])];
  }
  const skeleton::Pose& rest = skeleton.rest_pose();
  std::vector<char> moves(n, 0), end_site(n, 0);
  for (std::size_t j = 0; j < n; ++j) {
    const float reach = std::max(1.0F, glm::length(rest.translation[j]));
    bool turns = false;
    for (const skeleton::Pose& p : poses) {
      if (glm::length(p.translation[j] - rest.translation[j]) > 1e-6F * reach) moves[j] = 1;
      if (std::abs(std::abs(glm::dot(p.rotation[j], rest.rotation[j])) - 1.0F) > 1e-7F) turns = true;
    }
    end_site[j] = parents[j] >= 0 && child_count[j] == 0 && !moves[j] && !turns &&
                  std::abs(std::abs(rest.rotation[j].w) - 1.0F) < 1e-7F ? 1 : 0;
    if (parents[j] < 0) moves[j] = 1;  // a root has position channels
  }
  // Names: one word each, unique.
  std::vector<std::string> names(n);
  for (std::size_t j = 0; j < n; ++j) {
    names[j] = bvh_name(skeleton.names()[j], j);
    if (names[j] != skeleton.names()[j]) out.warnings.push_back("joint " + std::to_string(j) + " \"" + skeleton.names()[j] + "\" is written as " + names[j]);
    for (std::size_t k = 0; k < j; ++k) {
      if (names[k] == names[j]) {
        names[j] += "_" + std::to_string(j);
        break;
      }
    }
  }

  const char* order = anim::to_string(options.order);
  std::string& text = out.text;
  text.reserve(frames * n * 3 * 12 + n * 128);
  text += "HIERARCHY\n";
  // The joints in order (depth first): open each, close each subtree as it ends.
  std::vector<std::size_t> open;
  std::vector<std::size_t> channel_joints;  // the joints with channels, in file order
  const auto indent = [&](std::size_t depth) { text.append(depth, '\t'); };
  for (std::size_t j = 0; j < n; ++j) {
    while (!open.empty() && static_cast<int>(open.back()) != parents[j]) {
      open.pop_back();
      indent(open.size());
      text += "}\n";
    }
    indent(open.size());
    if (end_site[j]) {
      text += "End Site\n";
    } else {
      text += parents[j] < 0 ? "ROOT " : "JOINT ";
      text += names[j];
      text += "\n";
    }
    indent(open.size());
    text += "{\n";
    indent(open.size() + 1);
    // A root's OFFSET is zero and its position channels absolute, so that readers of either
    // convention (RootOffset) read the same motion.
    text += "OFFSET";
    for (int c = 0; c < 3; ++c) {
      text += ' ';
      append_number(text, parents[j] < 0 ? 0.0 : rest.translation[j][c], options.precision);
    }
    text += "\n";
    if (!end_site[j]) {
      indent(open.size() + 1);
      text += moves[j] ? "CHANNELS 6 Xposition Yposition Zposition" : "CHANNELS 3";
      for (int c = 0; c < 3; ++c) {
        text += ' ';
        text += order[c];
        text += "rotation";
      }
      text += "\n";
      channel_joints.push_back(j);
    }
    open.push_back(j);
  }
  while (!open.empty()) {
    open.pop_back();
    indent(open.size());
    text += "}\n";
  }
  char header[96];
  std::snprintf(header, sizeof header, "MOTION\nFrames: %zu\nFrame Time: %.9g\n", frames, frame_time);
  text += header;
  std::vector<glm::dvec3> previous(n, glm::dvec3(0.0));
  for (std::size_t f = 0; f < frames; ++f) {
    bool first = true;
    for (const std::size_t j : channel_joints) {
      const skeleton::Pose& p = poses[f];
      if (moves[j]) {
        // Position channels are added to the OFFSET (zero for a root).
        const glm::vec3 offset = parents[j] < 0 ? glm::vec3(0.0F) : rest.translation[j];
        for (int c = 0; c < 3; ++c) {
          if (!first) text += ' ';
          first = false;
          append_number(text, static_cast<double>(p.translation[j][c]) - static_cast<double>(offset[c]), options.precision);
        }
      }
      const glm::quat& q = p.rotation[j];
      glm::dvec3 a = anim::euler_from_quat(kinema::Quat(q.w, q.x, q.y, q.z), options.order);
      if (f > 0) a = nearest_equivalent(a, previous[j], options.order);
      previous[j] = a;
      for (int c = 0; c < 3; ++c) {
        if (!first) text += ' ';
        first = false;
        append_number(text, a[order[c] - 'X'] * (180.0 / kPi), options.precision);
      }
    }
    text += '\n';
  }
  return out;
}

}  // namespace kinema::mocap

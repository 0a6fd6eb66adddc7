// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik_chain_file.h"

#include <algorithm>

#include "core/json_fields.h"
#include "kinema/core/file.h"

namespace kinema::skeleton {
namespace {

using namespace json_fields;  // NOLINT(google-build-using-namespace): the readers' vocabulary

Status quaternion(const json& j, const std::string& path, glm::quat& out) {
  if (!j.is_array() || j.size() != 4) return wrong(path, "[x, y, z, w]", j);
  float q[4];
  for (std::size_t i = 0; i < 4; ++i) KINEMA_TRY(number(j[i], path + "[" + std::to_string(i) + "]", q[i]));
  out = glm::quat(q[3], q[0], q[1], q[2]);
  return {};
}

Status range(const json& j, const std::string& path, float& lo, float& hi) {
  if (!j.is_array() || j.size() != 2) return wrong(path, "[min, max] in radians", j);
  KINEMA_TRY(number(j[0], path + "[0]", lo));
  KINEMA_TRY(number(j[1], path + "[1]", hi));
  return {};
}

Status read_limit(const json& j, const std::string& path, JointLimit& l) {
  if (!j.is_object() || j.size() != 1 || !(j.contains("hinge") || j.contains("ball"))) {
    return wrong(path, "{\"hinge\": {...}} or {\"ball\": {...}}", j);
  }
  if (j.contains("hinge")) {
    const json& h = j["hinge"];
    const std::string at = path + ".hinge";
    if (!h.is_object()) return wrong(at, "an object", h);
    KINEMA_TRY(known(h, at, {"axis", "min", "max"}));
    l.kind = JointLimit::Kind::Hinge;
    if (!h.contains("axis")) return fail(at + ".axis: missing (the hinge's axis in the joint's frame)");
    KINEMA_TRY(vec3(h["axis"], at + ".axis", l.axis));
    if (h.contains("min")) KINEMA_TRY(number(h["min"], at + ".min", l.min));
    if (h.contains("max")) KINEMA_TRY(number(h["max"], at + ".max", l.max));
    if (auto ok = validate(l); !ok) return tl::unexpected(ok.error().within(at));
    return {};
  }
  const json& b = j["ball"];
  const std::string at = path + ".ball";
  if (!b.is_object()) return wrong(at, "an object", b);
  KINEMA_TRY(known(b, at, {"axis", "up", "swing", "twist"}));
  l.kind = JointLimit::Kind::Ball;
  if (b.contains("axis")) KINEMA_TRY(vec3(b["axis"], at + ".axis", l.axis));
  if (b.contains("up")) KINEMA_TRY(vec3(b["up"], at + ".up", l.up));
  if (b.contains("swing")) {
    const json& s = b["swing"];
    if (s.is_number()) {
      KINEMA_TRY(number(s, at + ".swing", l.swing.x));
      l.swing.y = l.swing.x;
    } else {
      KINEMA_TRY(range(s, at + ".swing", l.swing.x, l.swing.y));
    }
  }
  if (b.contains("twist")) KINEMA_TRY(range(b["twist"], at + ".twist", l.twist_min, l.twist_max));
  if (auto ok = validate(l); !ok) return tl::unexpected(ok.error().within(at));
  return {};
}

}  // namespace

Result<IkChainFile> ik_chain_from_json_text(std::string_view text) {
  auto parsed = json_fields::parse(text);
  if (!parsed) return tl::unexpected(parsed.error());
  const json& j = *parsed;
  if (!j.is_object()) return wrong("(the file)", "an object", j);
  KINEMA_TRY(known(j, "", {"format", "version", "name", "description", "joints"}));
  if (!j.contains("format") || j["format"] != "kinema-ik-chain") return wrong("format", "\"kinema-ik-chain\"", j.value("format", json()));
  if (!j.contains("version") || j["version"] != 1) return wrong("version", "1", j.value("version", json()));
  IkChainFile out;
  if (j.contains("name")) {
    if (!j["name"].is_string()) return wrong("name", "a string", j["name"]);
    out.name = j["name"].get<std::string>();
  }
  if (!j.contains("joints") || !j["joints"].is_array()) return wrong("joints", "an array of joints", j.value("joints", json()));
  const json& joints = j["joints"];
  if (joints.size() < 2 || joints.size() > 1024) {
    return fail("joints: expected from 2 to 1024 joints, found " + std::to_string(joints.size()));
  }
  RawSkeleton raw;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const json& jj = joints[i];
    const std::string path = "joints[" + std::to_string(i) + "]";
    if (!jj.is_object()) return wrong(path, "an object", jj);
    KINEMA_TRY(known(jj, path, {"name", "parent", "translation", "rotation", "scale", "limit", "stiffness"}));
    RawJoint joint;
    joint.parent = static_cast<int>(i) - 1;
    if (!jj.contains("name") || !jj["name"].is_string()) return wrong(path + ".name", "a string", jj.value("name", json()));
    joint.name = jj["name"].get<std::string>();
    if (jj.contains("parent")) {
      if (i == 0) return fail(path + ".parent: the first joint is the root and has no parent");
      const json& p = jj["parent"];
      const auto found = p.is_string() ? std::find_if(raw.joints.begin(), raw.joints.end(), [&](const RawJoint& r) { return r.name == p.get<std::string>(); })
                                        : raw.joints.end();
      if (found == raw.joints.end()) return wrong(path + ".parent", "the name of an earlier joint", p);
      joint.parent = static_cast<int>(found - raw.joints.begin());
    }
    if (jj.contains("translation")) KINEMA_TRY(vec3(jj["translation"], path + ".translation", joint.rest.translation));
    if (jj.contains("rotation")) KINEMA_TRY(quaternion(jj["rotation"], path + ".rotation", joint.rest.rotation));
    if (jj.contains("scale")) KINEMA_TRY(vec3(jj["scale"], path + ".scale", joint.rest.scale));
    JointLimit limit;
    if (jj.contains("limit")) KINEMA_TRY(read_limit(jj["limit"], path + ".limit", limit));
    if (jj.contains("stiffness")) KINEMA_TRY(number_in(jj["stiffness"], path + ".stiffness", limit.stiffness, 0.0F, 1.0F));
    raw.joints.push_back(std::move(joint));
    out.limits.push_back(limit);
  }
  auto built = Skeleton::build(raw);
  if (!built) return tl::unexpected(built.error());  // it names joints[i] itself
  out.skeleton = std::move(*built);
  // The skeleton is in depth-first order; limits follow their joints there.
  std::vector<JointLimit> by_joint(out.limits.size());
  for (std::size_t k = 0; k < by_joint.size(); ++k) by_joint[k] = out.limits[static_cast<std::size_t>(out.skeleton.raw_index()[k])];
  out.limits = std::move(by_joint);
  for (std::size_t leaf = 0; leaf < out.skeleton.joint_count(); ++leaf) {
    if (out.skeleton.subtree_end(leaf) != static_cast<int>(leaf) + 1) continue;  // not a leaf
    std::vector<int> path;
    for (int k = static_cast<int>(leaf); k >= 0; k = out.skeleton.parents()[static_cast<std::size_t>(k)]) path.insert(path.begin(), k);
    if (path.size() < 2) continue;
    std::vector<JointLimit> limits;
    for (const int k : path) limits.push_back(out.limits[static_cast<std::size_t>(k)]);
    out.paths.push_back(std::move(path));
    out.path_limits.push_back(std::move(limits));
  }
  return out;
}

Result<IkChainFile> read_ik_chain_file(const std::string& path) {
  auto bytes = read_whole_file(path);
  if (!bytes) return tl::unexpected(bytes.error());
  auto chain = ik_chain_from_json_text(*bytes);
  if (!chain) return tl::unexpected(chain.error().within(path));
  return chain;
}

}  // namespace kinema::skeleton

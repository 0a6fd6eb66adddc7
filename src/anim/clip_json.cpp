// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/anim/clip_json.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "kinema/anim/rotation.h"
#include "kinema/core/file.h"
#include "kinema/core/format.h"

namespace kinema::anim {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "kinema-clip";
constexpr int kVersion = 1;

std::string describe(const json& j) {
  std::string s = j.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

tl::unexpected<Error> wrong(const std::string& path, const std::string& expected, const json& found) {
  return fail(path + ": expected " + expected + ", found " + describe(found));
}

Result<double> number(const json& j, const std::string& path) {
  if (!j.is_number()) return wrong(path, "a number", j);
  const double x = j.get<double>();
  if (!std::isfinite(x)) return wrong(path, "a finite number", j);
  return x;
}

Result<std::string> string(const json& j, const std::string& path) {
  if (!j.is_string()) return wrong(path, "a string", j);
  return j.get<std::string>();
}

Result<std::vector<double>> numbers(const json& j, const std::string& path) {
  if (j.is_number()) {
    auto x = number(j, path);
    if (!x) return tl::unexpected(x.error());
    return std::vector<double>{*x};
  }
  if (!j.is_array()) return wrong(path, "a number or an array of numbers", j);
  std::vector<double> out;
  out.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    auto x = number(j[i], path + "[" + std::to_string(i) + "]");
    if (!x) return tl::unexpected(x.error());
    out.push_back(*x);
  }
  return out;
}

template <class E, class F>
Result<E> enumeration(const json& j, const std::string& path, F from_string, const char* what) {
  if (!j.is_string()) return wrong(path, std::string("a string naming ") + what, j);
  auto e = from_string(j.get<std::string>());
  if (!e) return wrong(path, std::string("one of the ") + what + " (see docs/animation.md)", j);
  return *e;
}

Result<std::vector<Handle>> handles(const json& j, const std::string& path) {
  if (!j.is_array()) return wrong(path, "an array of [time, value] pairs, one per component", j);
  std::vector<Handle> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string p = path + "[" + std::to_string(i) + "]";
    if (!j[i].is_array() || j[i].size() != 2) return wrong(p, "a [time, value] pair", j[i]);
    auto t = number(j[i][0], p + "[0]");
    if (!t) return tl::unexpected(t.error());
    auto v = number(j[i][1], p + "[1]");
    if (!v) return tl::unexpected(v.error());
    out.push_back(Handle{*t, *v});
  }
  return out;
}

#define KINEMA_TRY(var, expr)                              \
  auto var = (expr);                                       \
  if (!var) return tl::unexpected(var.error())

Status check_keys(const json& j, const std::string& path, std::initializer_list<const char*> known) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok |= it.key() == k;
    if (!ok) return fail(path + "." + it.key() + ": not a field of this object (a misspelling?)");
  }
  return {};
}

Result<RawKey> read_key(const json& j, const std::string& path, const RawTrack& track, Interpolation default_mode,
                        std::optional<EulerOrder> euler_order) {
  if (!j.is_object()) return wrong(path, "an object with \"time\" and \"value\"", j);
  if (auto ok = check_keys(j, path, {"time", "value", "euler", "hex", "interpolation", "easing", "leftType", "rightType",
                                     "leftHandle", "rightHandle", "inTangent", "outTangent"});
      !ok)
    return tl::unexpected(ok.error());
  RawKey key;
  key.interpolation = default_mode;
  if (!j.contains("time")) return fail(path + ".time: missing (every key needs a time in seconds)");
  KINEMA_TRY(time, number(j["time"], path + ".time"));
  key.time = *time;
  const int given = (j.contains("value") ? 1 : 0) + (j.contains("euler") ? 1 : 0) + (j.contains("hex") ? 1 : 0);
  if (given != 1) return fail(path + ": give exactly one of \"value\", \"euler\" (rotations) or \"hex\" (colours)");
  if (j.contains("value")) {
    KINEMA_TRY(value, numbers(j["value"], path + ".value"));
    key.value = *value;
  } else if (j.contains("euler")) {
    if (track.type != ValueType::Rotation) return fail(path + ".euler: only a rotation track takes Euler angles");
    KINEMA_TRY(angles, numbers(j["euler"], path + ".euler"));
    if (angles->size() != 3) return fail(path + ".euler: expected 3 angles in degrees, found " + std::to_string(angles->size()));
    const Vec3 radians = glm::radians(Vec3((*angles)[0], (*angles)[1], (*angles)[2]));
    const Quat q = quat_from_euler(radians, euler_order.value_or(EulerOrder::XYZ));
    key.value = {q.x, q.y, q.z, q.w};
  } else {
    if (track.type != ValueType::Color3 && track.type != ValueType::Color4) {
      return fail(path + ".hex: only a colour track takes hex colours");
    }
    KINEMA_TRY(hex, string(j["hex"], path + ".hex"));
    const auto c = color_from_hex(*hex);
    if (!c) return wrong(path + ".hex", "a CSS hex colour such as \"#ff8800\"", j["hex"]);
    key.value = {c->r, c->g, c->b};
    if (track.type == ValueType::Color4) key.value.push_back(c->a);
  }
  if (j.contains("interpolation")) {
    KINEMA_TRY(m, (enumeration<Interpolation>(j["interpolation"], path + ".interpolation", interpolation_from_string,
                                              "interpolations")));
    key.interpolation = *m;
  }
  if (j.contains("easing")) {
    KINEMA_TRY(e, (enumeration<Ease>(j["easing"], path + ".easing", ease_from_string, "easing presets")));
    key.easing = *e;
  }
  if (j.contains("leftType")) {
    KINEMA_TRY(h, (enumeration<HandleType>(j["leftType"], path + ".leftType", handle_type_from_string, "handle types")));
    key.left_type = *h;
  }
  if (j.contains("rightType")) {
    KINEMA_TRY(h, (enumeration<HandleType>(j["rightType"], path + ".rightType", handle_type_from_string, "handle types")));
    key.right_type = *h;
  }
  if (j.contains("leftHandle")) {
    KINEMA_TRY(h, handles(j["leftHandle"], path + ".leftHandle"));
    key.left_handle = *h;
    if (!j.contains("leftType")) key.left_type = HandleType::Free;
  }
  if (j.contains("rightHandle")) {
    KINEMA_TRY(h, handles(j["rightHandle"], path + ".rightHandle"));
    key.right_handle = *h;
    if (!j.contains("rightType")) key.right_type = HandleType::Free;
  }
  if (j.contains("inTangent")) {
    KINEMA_TRY(t, numbers(j["inTangent"], path + ".inTangent"));
    key.in_tangent = *t;
  }
  if (j.contains("outTangent")) {
    KINEMA_TRY(t, numbers(j["outTangent"], path + ".outTangent"));
    key.out_tangent = *t;
  }
  return key;
}

Result<RawChannel> read_track(const json& j, const std::string& path) {
  if (!j.is_object()) return wrong(path, "an object", j);
  if (auto ok = check_keys(j, path, {"node", "nodeIndex", "property", "type", "components", "interpolation", "before", "after",
                                     "colorSpace", "eulerOrder", "keys"});
      !ok)
    return tl::unexpected(ok.error());
  RawChannel ch;
  if (!j.contains("node")) return fail(path + ".node: missing (the name of the animated object)");
  KINEMA_TRY(node, string(j["node"], path + ".node"));
  ch.target.node = *node;
  if (j.contains("nodeIndex")) {
    if (!j["nodeIndex"].is_number_integer() || j["nodeIndex"].get<long long>() < 0) {
      return wrong(path + ".nodeIndex", "a node index (an integer >= 0)", j["nodeIndex"]);
    }
    ch.target.node_index = static_cast<int>(j["nodeIndex"].get<long long>());
  }
  if (!j.contains("property")) return fail(path + ".property: missing (\"translation\", \"rotation\", \"color\", ...)");
  KINEMA_TRY(property, string(j["property"], path + ".property"));
  if (property->empty()) return fail(path + ".property: must not be empty");
  ch.target.property = *property;
  if (!j.contains("type")) return fail(path + ".type: missing (float, vec2, vec3, vec4, color3, color4, alpha, rotation, scale, weights)");
  KINEMA_TRY(type, (enumeration<ValueType>(j["type"], path + ".type", value_type_from_string, "value types")));
  ch.track.type = *type;
  if (j.contains("components")) {
    if (!j["components"].is_number_integer() || j["components"].get<long long>() < 1 || j["components"].get<long long>() > 256) {
      return wrong(path + ".components", "an integer from 1 to 256", j["components"]);
    }
    ch.track.components = static_cast<int>(j["components"].get<long long>());
  }
  Interpolation default_mode = Interpolation::Linear;
  if (j.contains("interpolation")) {
    KINEMA_TRY(m, (enumeration<Interpolation>(j["interpolation"], path + ".interpolation", interpolation_from_string,
                                              "interpolations")));
    default_mode = *m;
  }
  if (j.contains("before")) {
    KINEMA_TRY(e, (enumeration<Extrapolation>(j["before"], path + ".before", extrapolation_from_string, "extrapolations")));
    ch.track.before = *e;
  }
  if (j.contains("after")) {
    KINEMA_TRY(e, (enumeration<Extrapolation>(j["after"], path + ".after", extrapolation_from_string, "extrapolations")));
    ch.track.after = *e;
  }
  if (j.contains("colorSpace")) {
    KINEMA_TRY(s, (enumeration<ColorSpace>(j["colorSpace"], path + ".colorSpace", color_space_from_string, "colour spaces")));
    ch.track.color_space = *s;
  }
  std::optional<EulerOrder> order;
  if (j.contains("eulerOrder")) {
    KINEMA_TRY(o, (enumeration<EulerOrder>(j["eulerOrder"], path + ".eulerOrder", euler_order_from_string, "Euler orders")));
    order = *o;
  }
  if (!j.contains("keys")) return fail(path + ".keys: missing");
  const json& keys = j["keys"];
  if (!keys.is_array()) return wrong(path + ".keys", "an array of keys", keys);
  if (keys.size() > 10'000'000) return fail(path + ".keys: more than 10 million keys");
  for (std::size_t k = 0; k < keys.size(); ++k) {
    KINEMA_TRY(key, read_key(keys[k], path + ".keys[" + std::to_string(k) + "]", ch.track, default_mode, order));
    ch.track.keys.push_back(std::move(*key));
  }
  return ch;
}

json vector_json(const std::vector<double>& v) {
  if (v.size() == 1) return v[0];
  return json(v);
}

}  // namespace

Result<RawClip> clip_from_json(const json& j) {
  if (!j.is_object()) return wrong("(top level)", "an object", j);
  if (auto ok = check_keys(j, "", {"format", "version", "name", "duration", "markers", "tracks"}); !ok) {
    return fail(ok.error().message.substr(1));
  }
  if (j.contains("format") && j["format"] != kFormat) return wrong("format", "\"kinema-clip\"", j["format"]);
  if (j.contains("version") && j["version"] != kVersion) return wrong("version", "1", j["version"]);
  RawClip clip;
  if (j.contains("name")) {
    KINEMA_TRY(name, string(j["name"], "name"));
    clip.name = *name;
  }
  if (j.contains("duration")) {
    KINEMA_TRY(d, number(j["duration"], "duration"));
    if (*d < 0.0) return wrong("duration", "a duration >= 0 in seconds", j["duration"]);
    clip.duration = *d;
  }
  if (j.contains("markers")) {
    if (!j["markers"].is_array()) return wrong("markers", "an array", j["markers"]);
    for (std::size_t i = 0; i < j["markers"].size(); ++i) {
      const json& m = j["markers"][i];
      const std::string path = "markers[" + std::to_string(i) + "]";
      if (!m.is_object() || !m.contains("time")) return wrong(path, "an object with \"time\" and \"name\"", m);
      KINEMA_TRY(t, number(m["time"], path + ".time"));
      Marker marker{*t, ""};
      if (m.contains("name")) {
        KINEMA_TRY(name, string(m["name"], path + ".name"));
        marker.name = *name;
      }
      clip.markers.push_back(marker);
    }
  }
  if (!j.contains("tracks")) return fail("tracks: missing (a clip is a list of tracks)");
  if (!j["tracks"].is_array()) return wrong("tracks", "an array", j["tracks"]);
  for (std::size_t i = 0; i < j["tracks"].size(); ++i) {
    KINEMA_TRY(ch, read_track(j["tracks"][i], "tracks[" + std::to_string(i) + "]"));
    clip.channels.push_back(std::move(*ch));
  }
  // Build once here, so that a bad key is reported against its JSON path.
  for (std::size_t i = 0; i < clip.channels.size(); ++i) {
    auto built = Track::build(clip.channels[i].track);
    if (!built) return tl::unexpected(built.error().within("tracks[" + std::to_string(i) + "]"));
  }
  return clip;
}

Result<RawClip> clip_from_json_text(std::string_view text) {
  json j;
  try {
    // With exceptions: nlohmann's non-throwing parse still throws out_of_range on a number that
    // overflows a double (found by the fuzzer: "9999E99999...").
    j = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    return fail(std::string("not valid JSON: ") + e.what());
  }
  return clip_from_json(j);
}

Result<RawClip> read_clip_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path + ": cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  auto clip = clip_from_json_text(buffer.str());
  if (!clip) return tl::unexpected(clip.error().within(path));
  return clip;
}

json clip_to_json(const RawClip& clip) {
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  if (!clip.name.empty()) j["name"] = clip.name;
  if (clip.duration >= 0.0) j["duration"] = clip.duration;
  if (!clip.markers.empty()) {
    json markers = json::array();
    for (const Marker& m : clip.markers) markers.push_back({{"time", m.time}, {"name", m.name}});
    j["markers"] = markers;
  }
  json tracks = json::array();
  for (const RawChannel& ch : clip.channels) {
    json t;
    t["node"] = ch.target.node;
    if (ch.target.node_index >= 0) t["nodeIndex"] = ch.target.node_index;
    t["property"] = ch.target.property;
    t["type"] = to_string(ch.track.type);
    if (ch.track.components != 0) t["components"] = ch.track.components;
    if (ch.track.before != Extrapolation::Clamp) t["before"] = to_string(ch.track.before);
    if (ch.track.after != Extrapolation::Clamp) t["after"] = to_string(ch.track.after);
    if (ch.track.color_space != ColorSpace::Linear) t["colorSpace"] = to_string(ch.track.color_space);
    json keys = json::array();
    for (const RawKey& k : ch.track.keys) {
      json key;
      key["time"] = k.time;
      key["value"] = vector_json(k.value);
      if (k.interpolation != Interpolation::Linear) key["interpolation"] = to_string(k.interpolation);
      if (k.easing != Ease::Linear) key["easing"] = to_string(k.easing);
      if (k.left_type != HandleType::AutoClamped) key["leftType"] = to_string(k.left_type);
      if (k.right_type != HandleType::AutoClamped) key["rightType"] = to_string(k.right_type);
      const auto pairs = [](const std::vector<Handle>& hs) {
        json a = json::array();
        for (const Handle& h : hs) a.push_back({h.time, h.value});
        return a;
      };
      if (!k.left_handle.empty()) key["leftHandle"] = pairs(k.left_handle);
      if (!k.right_handle.empty()) key["rightHandle"] = pairs(k.right_handle);
      if (!k.in_tangent.empty()) key["inTangent"] = vector_json(k.in_tangent);
      if (!k.out_tangent.empty()) key["outTangent"] = vector_json(k.out_tangent);
      keys.push_back(key);
    }
    t["keys"] = keys;
    tracks.push_back(t);
  }
  j["tracks"] = tracks;
  return j;
}

Status write_clip_file(const std::string& path, const RawClip& clip) {
  return write_file_atomically(path, clip_to_json(clip).dump(2) + "\n");
}

}  // namespace kinema::anim

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/particles/scene_json.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kinema/anim/color.h"

namespace kinema::particles {
namespace {

using nlohmann::json;

std::string show(const json& j) {
  std::string s = j.dump();
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

tl::unexpected<Error> wrong(const std::string& path, const std::string& expected, const json& found) {
  return fail(path + ": expected " + expected + ", found " + show(found));
}

Status known(const json& j, const std::string& path, std::initializer_list<const char*> fields) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* f : fields) ok |= it.key() == f;
    if (!ok) return fail((path.empty() ? "" : path + ".") + it.key() + ": not a field here (a misspelling?)");
  }
  return {};
}

#define KINEMA_TRY(expr)              \
  if (auto ok_ = (expr); !ok_) return tl::unexpected(ok_.error())

Status number(const json& j, const std::string& path, float& out) {
  if (!j.is_number() || !std::isfinite(j.get<double>())) return wrong(path, "a number", j);
  out = j.get<float>();
  return {};
}

Status vec3(const json& j, const std::string& path, Vec3f& out) {
  if (!j.is_array() || j.size() != 3) return wrong(path, "[x, y, z]", j);
  KINEMA_TRY(number(j[0], path + "[0]", out.x));
  KINEMA_TRY(number(j[1], path + "[1]", out.y));
  KINEMA_TRY(number(j[2], path + "[2]", out.z));
  return {};
}

// A random attribute: a number (no variance), [mean, variance] or {"mean": m, "variance": v}.
Status range(const json& j, const std::string& path, Range& out) {
  if (j.is_number()) return number(j, path, out.mean).and_then([&]() -> Status { out.variance = 0.0F; return {}; });
  if (j.is_array() && j.size() == 2) {
    KINEMA_TRY(number(j[0], path + "[0]", out.mean));
    return number(j[1], path + "[1]", out.variance);
  }
  if (j.is_object()) {
    KINEMA_TRY(known(j, path, {"mean", "variance"}));
    if (!j.contains("mean")) return fail(path + ".mean: missing");
    KINEMA_TRY(number(j["mean"], path + ".mean", out.mean));
    out.variance = 0.0F;
    if (j.contains("variance")) KINEMA_TRY(number(j["variance"], path + ".variance", out.variance));
    return {};
  }
  return wrong(path, "a number, [mean, variance] or {\"mean\", \"variance\"}", j);
}

Status emitter(const json& j, const std::string& path, Emitter& e) {
  if (!j.is_object()) return wrong(path, "an object", j);
  KINEMA_TRY(known(j, path, {"shape", "position", "extent", "direction", "spread", "rate", "bursts", "speed", "lifetime", "mass",
                             "size", "color", "alpha"}));
  if (j.contains("shape")) {
    if (!j["shape"].is_string() || !emitter_shape_from_string(j["shape"].get<std::string>())) {
      return wrong(path + ".shape", "point, line, box, sphere, sphereSurface or disc", j["shape"]);
    }
    e.shape = *emitter_shape_from_string(j["shape"].get<std::string>());
  }
  if (j.contains("position")) KINEMA_TRY(vec3(j["position"], path + ".position", e.position));
  if (j.contains("extent")) KINEMA_TRY(vec3(j["extent"], path + ".extent", e.extent));
  if (j.contains("direction")) KINEMA_TRY(vec3(j["direction"], path + ".direction", e.direction));
  if (j.contains("spread")) KINEMA_TRY(number(j["spread"], path + ".spread", e.spread));
  if (j.contains("rate")) KINEMA_TRY(number(j["rate"], path + ".rate", e.rate));
  if (j.contains("color")) KINEMA_TRY(vec3(j["color"], path + ".color", e.color));
  for (auto [key, r] : {std::pair{"speed", &e.speed}, {"lifetime", &e.lifetime}, {"mass", &e.mass}, {"size", &e.size}, {"alpha", &e.alpha}}) {
    if (j.contains(key)) KINEMA_TRY(range(j[key], path + "." + key, *r));
  }
  if (j.contains("bursts")) {
    if (!j["bursts"].is_array()) return wrong(path + ".bursts", "an array of {\"time\", \"count\"}", j["bursts"]);
    for (std::size_t b = 0; b < j["bursts"].size(); ++b) {
      const json& item = j["bursts"][b];
      const std::string at = path + ".bursts[" + std::to_string(b) + "]";
      if (!item.is_object()) return wrong(at, "an object", item);
      KINEMA_TRY(known(item, at, {"time", "count"}));
      Burst burst;
      if (item.contains("time")) KINEMA_TRY(number(item["time"], at + ".time", burst.time));
      if (!item.contains("count") || !item["count"].is_number_integer()) return wrong(at + ".count", "an integer", item.value("count", json()));
      burst.count = static_cast<int>(std::clamp<long long>(item["count"].get<long long>(), -1, 1'000'000'000));
      e.bursts.push_back(burst);
    }
  }
  return {};
}

Status plane(const json& j, const std::string& path, PlaneCollider& p) {
  if (!j.is_object()) return wrong(path, "an object", j);
  KINEMA_TRY(known(j, path, {"normal", "offset", "restitution", "friction", "response"}));
  if (j.contains("normal")) KINEMA_TRY(vec3(j["normal"], path + ".normal", p.normal));
  if (j.contains("offset")) KINEMA_TRY(number(j["offset"], path + ".offset", p.offset));
  if (j.contains("restitution")) KINEMA_TRY(number(j["restitution"], path + ".restitution", p.restitution));
  if (j.contains("friction")) KINEMA_TRY(number(j["friction"], path + ".friction", p.friction));
  if (j.contains("response")) {
    const std::string r = j["response"].is_string() ? j["response"].get<std::string>() : "";
    if (r == "bounce") p.response = PlaneCollider::Response::Bounce;
    else if (r == "stick") p.response = PlaneCollider::Response::Stick;
    else if (r == "kill") p.response = PlaneCollider::Response::Kill;
    else return wrong(path + ".response", "bounce, stick or kill", j["response"]);
  }
  return {};
}

// A curve over the normalised age: [[u, value...], ...] (colours may give "#rrggbb" as the value),
// or {"interpolation": "catmullRom", "keys": [...]}.
Status curve(const json& j, const std::string& path, anim::ValueType type, anim::RawTrack& out) {
  out.type = type;
  anim::Interpolation mode = anim::Interpolation::Linear;
  const json* keys = &j;
  if (j.is_object()) {
    KINEMA_TRY(known(j, path, {"interpolation", "keys"}));
    if (j.contains("interpolation")) {
      const auto m = j["interpolation"].is_string() ? anim::interpolation_from_string(j["interpolation"].get<std::string>()) : std::nullopt;
      if (!m || *m == anim::Interpolation::Hermite || *m == anim::Interpolation::CubicSpline) {
        return wrong(path + ".interpolation", "step, linear, bezier or catmullRom", j["interpolation"]);
      }
      mode = *m;
    }
    if (!j.contains("keys")) return fail(path + ".keys: missing");
    keys = &j["keys"];
  }
  if (!keys->is_array() || keys->empty()) return wrong(path, "an array of [age fraction, value...] keys", *keys);
  const std::size_t comps = type == anim::ValueType::Color3 ? 3 : 1;
  for (std::size_t k = 0; k < keys->size(); ++k) {
    const json& key = (*keys)[k];
    const std::string at = path + "[" + std::to_string(k) + "]";
    anim::RawKey raw;
    raw.interpolation = mode;
    if (!key.is_array() || key.empty()) return wrong(at, "[age fraction, value...]", key);
    float u = 0.0F;
    KINEMA_TRY(number(key[0], at + "[0]", u));
    if (u < 0.0F || u > 1.0F) return wrong(at + "[0]", "an age fraction from 0 to 1", key[0]);
    raw.time = u;
    if (comps == 3 && key.size() == 2 && key[1].is_string()) {
      const auto c = anim::color_from_hex(key[1].get<std::string>());
      if (!c) return wrong(at + "[1]", "a CSS hex colour such as \"#ff8800\"", key[1]);
      raw.value = {c->r, c->g, c->b};
    } else {
      if (key.size() != comps + 1) return wrong(at, "[age fraction, " + std::string(comps == 3 ? "r, g, b" : "value") + "]", key);
      for (std::size_t c = 0; c < comps; ++c) {
        float v = 0.0F;
        KINEMA_TRY(number(key[c + 1], at + "[" + std::to_string(c + 1) + "]", v));
        raw.value.push_back(v);
      }
    }
    out.keys.push_back(raw);
  }
  if (auto built = anim::Track::build(out); !built) return tl::unexpected(built.error().within(path));
  return {};
}

}  // namespace

Result<Scene> scene_from_json_text(std::string_view text) {
  json j;
  try {
    j = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    return fail(std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) return wrong("(top level)", "an object", j);
  KINEMA_TRY(known(j, "", {"format", "version", "name", "capacity", "integrator", "substeps", "seed", "dt", "frames", "maxSpeed",
                           "forces", "emitters", "planes", "overLife"}));
  if (j.contains("format") && j["format"] != "kinema-particles") return wrong("format", "\"kinema-particles\"", j["format"]);
  if (j.contains("version") && j["version"] != 1) return wrong("version", "1", j["version"]);
  Scene scene;
  SystemDesc& d = scene.system;
  if (j.contains("name")) {
    if (!j["name"].is_string()) return wrong("name", "a string", j["name"]);
    scene.name = j["name"].get<std::string>();
  }
  if (j.contains("capacity")) {
    if (!j["capacity"].is_number_integer() || j["capacity"].get<long long>() < 1 ||
        j["capacity"].get<long long>() > static_cast<long long>(ParticleSystem::kMaxCapacity)) {
      return wrong("capacity", "an integer from 1 to " + std::to_string(ParticleSystem::kMaxCapacity), j["capacity"]);
    }
    d.capacity = static_cast<std::size_t>(j["capacity"].get<long long>());
  }
  if (j.contains("integrator")) {
    const auto i = j["integrator"].is_string() ? integrator_from_string(j["integrator"].get<std::string>()) : std::nullopt;
    if (!i) return wrong("integrator", "explicitEuler, semiImplicitEuler, velocityVerlet or rk4", j["integrator"]);
    d.integrator = *i;
  }
  if (j.contains("substeps")) {
    if (!j["substeps"].is_number_integer()) return wrong("substeps", "an integer", j["substeps"]);
    d.substeps = static_cast<int>(std::clamp<long long>(j["substeps"].get<long long>(), -1, 100000));
  }
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned()) return wrong("seed", "an integer >= 0", j["seed"]);
    d.seed = j["seed"].get<std::uint64_t>();
  }
  if (j.contains("dt")) {
    KINEMA_TRY(number(j["dt"], "dt", scene.dt));
    if (!(scene.dt > 0.0F) || scene.dt > 10.0F) return wrong("dt", "seconds per frame, above 0 and at most 10", j["dt"]);
  }
  if (j.contains("frames")) {
    if (!j["frames"].is_number_integer() || j["frames"].get<long long>() < 1 || j["frames"].get<long long>() > 10'000'000) {
      return wrong("frames", "an integer from 1 to 10000000", j["frames"]);
    }
    scene.frames = static_cast<int>(j["frames"].get<long long>());
  }
  if (j.contains("maxSpeed")) KINEMA_TRY(number(j["maxSpeed"], "maxSpeed", d.max_speed));
  if (j.contains("forces")) {
    const json& f = j["forces"];
    if (!f.is_object()) return wrong("forces", "an object", f);
    KINEMA_TRY(known(f, "forces", {"gravity", "force", "linearDrag", "quadraticDrag", "wind"}));
    if (f.contains("gravity")) KINEMA_TRY(vec3(f["gravity"], "forces.gravity", d.forces.gravity));
    if (f.contains("force")) KINEMA_TRY(vec3(f["force"], "forces.force", d.forces.force));
    if (f.contains("wind")) KINEMA_TRY(vec3(f["wind"], "forces.wind", d.forces.wind));
    if (f.contains("linearDrag")) KINEMA_TRY(number(f["linearDrag"], "forces.linearDrag", d.forces.linear_drag));
    if (f.contains("quadraticDrag")) KINEMA_TRY(number(f["quadraticDrag"], "forces.quadraticDrag", d.forces.quadratic_drag));
  }
  if (j.contains("emitters")) {
    if (!j["emitters"].is_array()) return wrong("emitters", "an array", j["emitters"]);
    for (std::size_t i = 0; i < j["emitters"].size(); ++i) {
      Emitter e;
      KINEMA_TRY(emitter(j["emitters"][i], "emitters[" + std::to_string(i) + "]", e));
      d.emitters.push_back(e);
    }
  }
  if (j.contains("planes")) {
    if (!j["planes"].is_array()) return wrong("planes", "an array", j["planes"]);
    for (std::size_t i = 0; i < j["planes"].size(); ++i) {
      PlaneCollider p;
      KINEMA_TRY(plane(j["planes"][i], "planes[" + std::to_string(i) + "]", p));
      d.planes.push_back(p);
    }
  }
  if (j.contains("overLife")) {
    const json& o = j["overLife"];
    if (!o.is_object()) return wrong("overLife", "an object with color, alpha and size curves", o);
    KINEMA_TRY(known(o, "overLife", {"color", "alpha", "size"}));
    if (o.contains("color")) KINEMA_TRY(curve(o["color"], "overLife.color", anim::ValueType::Color3, d.over_life.color));
    if (o.contains("alpha")) KINEMA_TRY(curve(o["alpha"], "overLife.alpha", anim::ValueType::Alpha, d.over_life.alpha));
    if (o.contains("size")) KINEMA_TRY(curve(o["size"], "overLife.size", anim::ValueType::Float, d.over_life.size));
  }
  // The system's own checks (ranges, counts), reported by field too.
  if (auto ok = ParticleSystem::validate(d); !ok) return tl::unexpected(ok.error());
  return scene;
}

Result<Scene> read_scene_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path + ": cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  auto scene = scene_from_json_text(buffer.str());
  if (!scene) return tl::unexpected(scene.error().within(path));
  return scene;
}

}  // namespace kinema::particles

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/particles/scene_json.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/json_fields.h"

#include "kinema/anim/color.h"
#include "kinema/core/file.h"

namespace kinema::particles {
namespace {

using nlohmann::json;
using json_fields::boolean;
using json_fields::integer;
using json_fields::known;
using json_fields::number;
using json_fields::show;
using json_fields::vec3;
using json_fields::wrong;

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

Result<std::shared_ptr<const TriangleMesh>> mesh(const json& j, const std::string& path, const std::string& base) {
  auto m = json_fields::mesh(j, path, base);
  if (!m) return tl::unexpected(m.error());
  return std::make_shared<const TriangleMesh>(std::move(*m));
}

Status emitter(const json& j, const std::string& path, const std::string& base, Emitter& e) {
  if (!j.is_object()) return wrong(path, "an object", j);
  KINEMA_TRY(known(j, path, {"shape", "position", "extent", "direction", "spread", "alongNormal", "rate", "bursts", "speed",
                             "initialForce", "initialForceTime", "lifetime", "mass", "size", "rotation", "spin", "color", "alpha",
                             "mesh", "subEmitters"}));
  if (j.contains("shape")) {
    if (!j["shape"].is_string() || !emitter_shape_from_string(j["shape"].get<std::string>())) {
      return wrong(path + ".shape", "point, line, box, sphere, sphereSurface, disc, cone or mesh", j["shape"]);
    }
    e.shape = *emitter_shape_from_string(j["shape"].get<std::string>());
  }
  if (j.contains("alongNormal")) KINEMA_TRY(boolean(j["alongNormal"], path + ".alongNormal", e.along_normal));
  if (j.contains("initialForce")) KINEMA_TRY(vec3(j["initialForce"], path + ".initialForce", e.initial_force));
  if (j.contains("initialForceTime")) KINEMA_TRY(number(j["initialForceTime"], path + ".initialForceTime", e.initial_force_time));
  if (j.contains("mesh")) {
    auto m = mesh(j["mesh"], path + ".mesh", base);
    if (!m) return tl::unexpected(m.error());
    e.mesh = std::move(*m);
  }
  if (j.contains("subEmitters")) {
    if (!j["subEmitters"].is_array()) return wrong(path + ".subEmitters", "an array", j["subEmitters"]);
    for (std::size_t k = 0; k < j["subEmitters"].size(); ++k) {
      const json& item = j["subEmitters"][k];
      const std::string at = path + ".subEmitters[" + std::to_string(k) + "]";
      if (!item.is_object()) return wrong(at, "an object", item);
      KINEMA_TRY(known(item, at, {"event", "emitters", "emitter", "count", "inheritVelocity"}));
      SubEmitter sub;
      const std::string event = item.value("event", std::string("death"));
      if (event == "birth") sub.event = SubEmitterEvent::Birth;
      else if (event == "death") sub.event = SubEmitterEvent::Death;
      else if (event == "collision") sub.event = SubEmitterEvent::Collision;
      else return wrong(at + ".event", "birth, death or collision", item["event"]);
      const json targets = item.contains("emitters") ? item["emitters"] : item.contains("emitter") ? json::array({item["emitter"]}) : json();
      if (!targets.is_array() || targets.empty()) return wrong(at + ".emitters", "an array of emitter indices", targets);
      for (const json& t : targets) {
        if (!t.is_number_integer()) return wrong(at + ".emitters", "emitter indices (integers)", t);
        sub.emitters.push_back(static_cast<int>(std::clamp<long long>(t.get<long long>(), -1, 1'000'000)));
      }
      if (item.contains("count")) {
        if (!item["count"].is_number_integer()) return wrong(at + ".count", "an integer", item["count"]);
        sub.count = static_cast<int>(std::clamp<long long>(item["count"].get<long long>(), -1, 1'000'000'000));
      }
      if (item.contains("inheritVelocity")) KINEMA_TRY(number(item["inheritVelocity"], at + ".inheritVelocity", sub.inherit_velocity));
      e.sub_emitters.push_back(sub);
    }
  }
  if (j.contains("position")) KINEMA_TRY(vec3(j["position"], path + ".position", e.position));
  if (j.contains("extent")) KINEMA_TRY(vec3(j["extent"], path + ".extent", e.extent));
  if (j.contains("direction")) KINEMA_TRY(vec3(j["direction"], path + ".direction", e.direction));
  if (j.contains("spread")) KINEMA_TRY(number(j["spread"], path + ".spread", e.spread));
  if (j.contains("rate")) KINEMA_TRY(number(j["rate"], path + ".rate", e.rate));
  if (j.contains("color")) KINEMA_TRY(vec3(j["color"], path + ".color", e.color));
  for (auto [key, r] : {std::pair{"speed", &e.speed}, {"lifetime", &e.lifetime}, {"mass", &e.mass}, {"size", &e.size}, {"alpha", &e.alpha},
                        {"rotation", &e.rotation}, {"spin", &e.spin}}) {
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

Status response(const json& j, const std::string& path, Collider::Response& out) {
  const std::string r = j.is_string() ? j.get<std::string>() : "";
  if (r == "bounce") out = Collider::Response::Bounce;
  else if (r == "stick") out = Collider::Response::Stick;
  else if (r == "kill") out = Collider::Response::Kill;
  else return wrong(path, "bounce, stick or kill", j);
  return {};
}

Status collider(const json& j, const std::string& path, const std::string& base, Collider& c) {
  if (!j.is_object()) return wrong(path, "an object", j);
  KINEMA_TRY(known(j, path, {"shape", "normal", "offset", "center", "radius", "halfExtent", "inside", "mesh", "restitution", "friction",
                             "response"}));
  const std::string shape = j.value("shape", std::string("plane"));
  if (shape == "plane") c.shape = Collider::Shape::Plane;
  else if (shape == "sphere") c.shape = Collider::Shape::Sphere;
  else if (shape == "box") c.shape = Collider::Shape::Box;
  else if (shape == "mesh") c.shape = Collider::Shape::Mesh;
  else return wrong(path + ".shape", "plane, sphere, box or mesh", j["shape"]);
  if (j.contains("normal")) KINEMA_TRY(vec3(j["normal"], path + ".normal", c.normal));
  if (j.contains("offset")) KINEMA_TRY(number(j["offset"], path + ".offset", c.offset));
  if (j.contains("center")) KINEMA_TRY(vec3(j["center"], path + ".center", c.center));
  if (j.contains("radius")) KINEMA_TRY(number(j["radius"], path + ".radius", c.radius));
  if (j.contains("halfExtent")) KINEMA_TRY(vec3(j["halfExtent"], path + ".halfExtent", c.half_extent));
  if (j.contains("inside")) KINEMA_TRY(boolean(j["inside"], path + ".inside", c.inside));
  if (j.contains("restitution")) KINEMA_TRY(number(j["restitution"], path + ".restitution", c.restitution));
  if (j.contains("friction")) KINEMA_TRY(number(j["friction"], path + ".friction", c.friction));
  if (j.contains("response")) KINEMA_TRY(response(j["response"], path + ".response", c.response));
  if (j.contains("mesh")) {
    auto m = mesh(j["mesh"], path + ".mesh", base);
    if (!m) return tl::unexpected(m.error());
    c.mesh = std::move(*m);
  }
  if (c.shape == Collider::Shape::Mesh && !c.mesh) return fail(path + ".mesh: missing (a mesh collider needs one)");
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

Result<Scene> scene_from_json_text(std::string_view text, const std::string& base) {
  json j;
  try {
    j = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    return fail(std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) return wrong("(top level)", "an object", j);
  KINEMA_TRY(known(j, "", {"format", "version", "name", "capacity", "integrator", "substeps", "threads", "seed", "dt", "frames", "maxSpeed",
                           "forces", "emitters", "colliders", "ropes", "cloths", "overLife", "spriteSheet", "render"}));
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
  if (j.contains("threads")) KINEMA_TRY(integer(j["threads"], "threads", d.threads, 0, 256));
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
    KINEMA_TRY(known(f, "forces", {"gravity", "force", "linearDrag", "quadraticDrag", "wind", "vortices", "attractors", "turbulence"}));
    if (f.contains("vortices")) {
      if (!f["vortices"].is_array()) return wrong("forces.vortices", "an array", f["vortices"]);
      for (std::size_t i = 0; i < f["vortices"].size(); ++i) {
        const json& v = f["vortices"][i];
        const std::string at = "forces.vortices[" + std::to_string(i) + "]";
        if (!v.is_object()) return wrong(at, "an object", v);
        KINEMA_TRY(known(v, at, {"center", "axis", "strength", "pull", "radius"}));
        Vortex w;
        if (v.contains("center")) KINEMA_TRY(vec3(v["center"], at + ".center", w.center));
        if (v.contains("axis")) KINEMA_TRY(vec3(v["axis"], at + ".axis", w.axis));
        if (v.contains("strength")) KINEMA_TRY(number(v["strength"], at + ".strength", w.strength));
        if (v.contains("pull")) KINEMA_TRY(number(v["pull"], at + ".pull", w.pull));
        if (v.contains("radius")) KINEMA_TRY(number(v["radius"], at + ".radius", w.radius));
        d.forces.vortices.push_back(w);
      }
    }
    if (f.contains("attractors")) {
      if (!f["attractors"].is_array()) return wrong("forces.attractors", "an array", f["attractors"]);
      for (std::size_t i = 0; i < f["attractors"].size(); ++i) {
        const json& v = f["attractors"][i];
        const std::string at = "forces.attractors[" + std::to_string(i) + "]";
        if (!v.is_object()) return wrong(at, "an object", v);
        KINEMA_TRY(known(v, at, {"center", "strength", "softening", "radius"}));
        Attractor a;
        if (v.contains("center")) KINEMA_TRY(vec3(v["center"], at + ".center", a.center));
        if (v.contains("strength")) KINEMA_TRY(number(v["strength"], at + ".strength", a.strength));
        if (v.contains("softening")) KINEMA_TRY(number(v["softening"], at + ".softening", a.softening));
        if (v.contains("radius")) KINEMA_TRY(number(v["radius"], at + ".radius", a.radius));
        d.forces.attractors.push_back(a);
      }
    }
    if (f.contains("turbulence")) {
      const json& v = f["turbulence"];
      if (!v.is_object()) return wrong("forces.turbulence", "an object", v);
      KINEMA_TRY(known(v, "forces.turbulence", {"amplitude", "scale", "scroll"}));
      Turbulence& t = d.forces.turbulence;
      if (v.contains("amplitude")) KINEMA_TRY(number(v["amplitude"], "forces.turbulence.amplitude", t.amplitude));
      if (v.contains("scale")) KINEMA_TRY(number(v["scale"], "forces.turbulence.scale", t.scale));
      if (v.contains("scroll")) KINEMA_TRY(vec3(v["scroll"], "forces.turbulence.scroll", t.scroll));
    }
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
      KINEMA_TRY(emitter(j["emitters"][i], "emitters[" + std::to_string(i) + "]", base, e));
      d.emitters.push_back(e);
    }
  }
  if (j.contains("colliders")) {
    if (!j["colliders"].is_array()) return wrong("colliders", "an array", j["colliders"]);
    for (std::size_t i = 0; i < j["colliders"].size(); ++i) {
      Collider c;
      KINEMA_TRY(collider(j["colliders"][i], "colliders[" + std::to_string(i) + "]", base, c));
      d.colliders.push_back(c);
    }
  }
  if (j.contains("ropes")) {
    if (!j["ropes"].is_array()) return wrong("ropes", "an array", j["ropes"]);
    for (std::size_t i = 0; i < j["ropes"].size(); ++i) {
      const json& r = j["ropes"][i];
      const std::string at = "ropes[" + std::to_string(i) + "]";
      if (!r.is_object()) return wrong(at, "an object", r);
      KINEMA_TRY(known(r, at, {"start", "end", "segments", "mass", "stiffness", "damping", "bend", "pinStart", "pinEnd", "size", "color"}));
      Rope rope;
      if (r.contains("start")) KINEMA_TRY(vec3(r["start"], at + ".start", rope.start));
      if (r.contains("end")) KINEMA_TRY(vec3(r["end"], at + ".end", rope.end));
      if (r.contains("segments")) KINEMA_TRY(integer(r["segments"], at + ".segments", rope.segments, 1, 100000));
      for (auto [key, out] : {std::pair{"mass", &rope.mass}, {"stiffness", &rope.stiffness}, {"damping", &rope.damping}, {"bend", &rope.bend},
                              {"size", &rope.size}}) {
        if (r.contains(key)) KINEMA_TRY(number(r[key], at + "." + key, *out));
      }
      if (r.contains("pinStart")) KINEMA_TRY(boolean(r["pinStart"], at + ".pinStart", rope.pin_start));
      if (r.contains("pinEnd")) KINEMA_TRY(boolean(r["pinEnd"], at + ".pinEnd", rope.pin_end));
      if (r.contains("color")) KINEMA_TRY(vec3(r["color"], at + ".color", rope.color));
      d.ropes.push_back(rope);
    }
  }
  if (j.contains("cloths")) {
    if (!j["cloths"].is_array()) return wrong("cloths", "an array", j["cloths"]);
    for (std::size_t i = 0; i < j["cloths"].size(); ++i) {
      const json& r = j["cloths"][i];
      const std::string at = "cloths[" + std::to_string(i) + "]";
      if (!r.is_object()) return wrong(at, "an object", r);
      KINEMA_TRY(known(r, at, {"origin", "uEdge", "vEdge", "columns", "rows", "mass", "structural", "shear", "bend", "damping", "pin", "size",
                               "color"}));
      Cloth c;
      if (r.contains("origin")) KINEMA_TRY(vec3(r["origin"], at + ".origin", c.origin));
      if (r.contains("uEdge")) KINEMA_TRY(vec3(r["uEdge"], at + ".uEdge", c.u_edge));
      if (r.contains("vEdge")) KINEMA_TRY(vec3(r["vEdge"], at + ".vEdge", c.v_edge));
      if (r.contains("columns")) KINEMA_TRY(integer(r["columns"], at + ".columns", c.columns, 2, 2000));
      if (r.contains("rows")) KINEMA_TRY(integer(r["rows"], at + ".rows", c.rows, 2, 2000));
      for (auto [key, out] : {std::pair{"mass", &c.mass}, {"structural", &c.structural}, {"shear", &c.shear}, {"bend", &c.bend},
                              {"damping", &c.damping}, {"size", &c.size}}) {
        if (r.contains(key)) KINEMA_TRY(number(r[key], at + "." + key, *out));
      }
      if (r.contains("pin")) {
        const std::string pin = r["pin"].is_string() ? r["pin"].get<std::string>() : "";
        if (pin == "none") c.pin = Cloth::Pin::None;
        else if (pin == "corners") c.pin = Cloth::Pin::Corners;
        else if (pin == "edge") c.pin = Cloth::Pin::Edge;
        else return wrong(at + ".pin", "none, corners or edge", r["pin"]);
      }
      if (r.contains("color")) KINEMA_TRY(vec3(r["color"], at + ".color", c.color));
      d.cloths.push_back(c);
    }
  }
  if (j.contains("render")) {
    const json& r = j["render"];
    if (!r.is_object()) return wrong("render", "an object", r);
    KINEMA_TRY(known(r, "render", {"blending", "sprite", "springs"}));
    const auto choice = [&](const char* key, std::initializer_list<const char*> options, std::string& out) -> Status {
      if (!r.contains(key)) return {};
      const std::string v = r[key].is_string() ? r[key].get<std::string>() : "";
      std::string list;
      for (const char* o : options) {
        if (v == o) {
          out = v;
          return {};
        }
        list += list.empty() ? o : std::string(", ") + o;
      }
      return wrong(std::string("render.") + key, "one of " + list, r[key]);
    };
    KINEMA_TRY(choice("blending", {"normal", "additive"}, scene.render.blending));
    KINEMA_TRY(choice("sprite", {"soft", "spark", "flake", "smoke", "ball"}, scene.render.sprite));
    if (r.contains("springs")) KINEMA_TRY(boolean(r["springs"], "render.springs", scene.render.springs));
  }
  if (j.contains("spriteSheet")) {
    const json& sh = j["spriteSheet"];
    if (!sh.is_object()) return wrong("spriteSheet", "an object", sh);
    KINEMA_TRY(known(sh, "spriteSheet", {"columns", "rows", "frames", "cycles"}));
    SpriteSheet& sheet = d.sprite_sheet;
    if (sh.contains("columns")) KINEMA_TRY(integer(sh["columns"], "spriteSheet.columns", sheet.columns, 1, 256));
    if (sh.contains("rows")) KINEMA_TRY(integer(sh["rows"], "spriteSheet.rows", sheet.rows, 1, 256));
    sheet.frames = sheet.columns * sheet.rows;
    if (sh.contains("frames")) KINEMA_TRY(integer(sh["frames"], "spriteSheet.frames", sheet.frames, 1, 65536));
    if (sh.contains("cycles")) KINEMA_TRY(number(sh["cycles"], "spriteSheet.cycles", sheet.cycles));
  }
  if (j.contains("overLife")) {
    const json& o = j["overLife"];
    if (!o.is_object()) return wrong("overLife", "an object with color, alpha, size, speed and spin curves", o);
    KINEMA_TRY(known(o, "overLife", {"color", "alpha", "size", "speed", "spin"}));
    if (o.contains("speed")) KINEMA_TRY(curve(o["speed"], "overLife.speed", anim::ValueType::Float, d.over_life.speed));
    if (o.contains("spin")) KINEMA_TRY(curve(o["spin"], "overLife.spin", anim::ValueType::Float, d.over_life.spin));
    if (o.contains("color")) KINEMA_TRY(curve(o["color"], "overLife.color", anim::ValueType::Color3, d.over_life.color));
    if (o.contains("alpha")) KINEMA_TRY(curve(o["alpha"], "overLife.alpha", anim::ValueType::Alpha, d.over_life.alpha));
    if (o.contains("size")) KINEMA_TRY(curve(o["size"], "overLife.size", anim::ValueType::Float, d.over_life.size));
  }
  // The system's own checks (ranges, counts), reported by field too.
  if (auto ok = ParticleSystem::validate(d); !ok) return tl::unexpected(ok.error());
  return scene;
}

Result<Scene> read_scene_file(const std::string& path) {
  auto bytes = read_whole_file(path);
  if (!bytes) return tl::unexpected(bytes.error());
  const std::size_t slash = path.find_last_of('/');
  auto scene = scene_from_json_text(*bytes, slash == std::string::npos ? "." : path.substr(0, slash));
  if (!scene) return tl::unexpected(scene.error().within(path));
  return scene;
}

}  // namespace kinema::particles

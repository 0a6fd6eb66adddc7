// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/sph/scene.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/json_fields.h"
#include "kinema/core/bytes.h"
#include "kinema/core/file.h"
#include "kinema/core/format.h"

namespace kinema::sph {
namespace {

using json_fields::boolean;
using json_fields::integer;
using json_fields::known;
using json_fields::number;
using json_fields::vec3;
using json_fields::wrong;
using nlohmann::json;
using particles::Column;

// The fluid's numbers by their JSON names (their ranges are FluidDesc's, checked by Fluid::create,
// whose errors use the same names).
struct NumberField {
  const char* name;
  float FluidDesc::*member;
};
constexpr NumberField kNumbers[] = {
    {"particleRadius", &FluidDesc::particle_radius},
    {"supportFactor", &FluidDesc::support_factor},
    {"restDensity", &FluidDesc::rest_density},
    {"viscosity", &FluidDesc::viscosity},
    {"muellerViscosity", &FluidDesc::mueller_viscosity},
    {"xsph", &FluidDesc::xsph},
    {"surfaceTension", &FluidDesc::surface_tension},
    {"muellerStiffness", &FluidDesc::mueller_stiffness},
    {"taitStiffness", &FluidDesc::tait_stiffness},
    {"maxDensityError", &FluidDesc::max_density_error},
    {"maxDivergenceError", &FluidDesc::max_divergence_error},
    {"cfl", &FluidDesc::cfl},
    {"minDt", &FluidDesc::min_dt},
    {"maxDt", &FluidDesc::max_dt},
    {"maxSpeed", &FluidDesc::max_speed},
};

Status fluid_desc(const json& j, const std::string& path, FluidDesc& d) {
  if (!j.is_object()) return wrong(path, "an object", j);
  // The known fields: the numbers above and these.
  constexpr const char* kOthers[] = {"solver", "kernel", "neighbourSearch", "linearSolver", "gravity", "minIterations",
                                     "maxIterations", "divergenceSolve", "warmStart", "threads", "capacity"};
  KINEMA_TRY(json_fields::known_if(j, path, [&](const std::string& key) {
    for (const NumberField& f : kNumbers) {
      if (key == f.name) return true;
    }
    for (const char* f : kOthers) {
      if (key == f) return true;
    }
    return false;
  }));
  for (const NumberField& f : kNumbers) {
    if (j.contains(f.name)) KINEMA_TRY(number(j[f.name], path + "." + f.name, d.*f.member));
  }
  const auto choice = [&](const char* key, const char* expected, const auto& parse) -> Status {
    if (!j.contains(key)) return {};
    if (!j[key].is_string() || !parse(j[key].get<std::string>())) return wrong(path + "." + key, expected, j[key]);
    return {};
  };
  KINEMA_TRY(choice("solver", "\"dfsph\", \"becker2007\" or \"mueller2003\"", [&](const std::string& s) { return solver_from_string(s, d.solver); }));
  KINEMA_TRY(choice("kernel", "\"cubic\", \"wendland\" or \"mueller2003\"", [&](const std::string& s) { return kernel_from_string(s, d.kernel); }));
  KINEMA_TRY(choice("neighbourSearch", "\"grid\", \"kdtree\" or \"octree\"", [&](const std::string& s) { return structure_from_string(s, d.structure); }));
  KINEMA_TRY(choice("linearSolver", "\"jacobi\" or \"cg\"", [&](const std::string& s) { return linear_solver_from_string(s, d.linear_solver); }));
  if (j.contains("gravity")) KINEMA_TRY(vec3(j["gravity"], path + ".gravity", d.gravity));
  if (j.contains("minIterations")) KINEMA_TRY(integer(j["minIterations"], path + ".minIterations", d.min_iterations, 0, 1000));
  if (j.contains("maxIterations")) KINEMA_TRY(integer(j["maxIterations"], path + ".maxIterations", d.max_iterations, 1, 1000));
  if (j.contains("divergenceSolve")) KINEMA_TRY(boolean(j["divergenceSolve"], path + ".divergenceSolve", d.divergence_solve));
  if (j.contains("warmStart")) KINEMA_TRY(boolean(j["warmStart"], path + ".warmStart", d.warm_start));
  if (j.contains("threads")) KINEMA_TRY(integer(j["threads"], path + ".threads", d.threads, 1, 256));
  if (j.contains("capacity")) {
    int capacity = 0;
    KINEMA_TRY(integer(j["capacity"], path + ".capacity", capacity, 1, 1LL << 26));
    d.capacity = static_cast<std::uint32_t>(capacity);
  }
  return {};
}

Status boundary(const json& j, const std::string& path, const std::string& base, FluidBoundary& b) {
  if (!j.is_object()) return wrong(path, "an object", j);
  KINEMA_TRY(known(j, path, {"box", "mesh", "container", "restitution", "friction", "spacing", "viscosity", "adhesion"}));
  if (j.contains("box") == j.contains("mesh")) return fail(path + ": expected one of \"box\" ({\"min\", \"max\"}) or \"mesh\"");
  if (j.contains("box")) {
    const json& box = j["box"];
    if (!box.is_object() || !box.contains("min") || !box.contains("max")) return wrong(path + ".box", "{\"min\": [x, y, z], \"max\": [x, y, z]}", box);
    KINEMA_TRY(known(box, path + ".box", {"min", "max"}));
    glm::vec3 lo, hi;
    KINEMA_TRY(vec3(box["min"], path + ".box.min", lo));
    KINEMA_TRY(vec3(box["max"], path + ".box.max", hi));
    if (!(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z)) return fail(path + ".box: expected max above min on every axis");
    b.mesh = box_mesh(lo, hi);
  } else {
    auto m = json_fields::mesh(j["mesh"], path + ".mesh", base);
    if (!m) return tl::unexpected(m.error());
    b.mesh = std::move(*m);
  }
  if (j.contains("container")) KINEMA_TRY(boolean(j["container"], path + ".container", b.desc.container));
  if (j.contains("restitution")) KINEMA_TRY(number(j["restitution"], path + ".restitution", b.desc.restitution));
  if (j.contains("friction")) KINEMA_TRY(number(j["friction"], path + ".friction", b.desc.friction));
  if (j.contains("spacing")) KINEMA_TRY(number(j["spacing"], path + ".spacing", b.desc.spacing));
  if (j.contains("viscosity")) KINEMA_TRY(number(j["viscosity"], path + ".viscosity", b.desc.viscosity));
  if (j.contains("adhesion")) KINEMA_TRY(number(j["adhesion"], path + ".adhesion", b.desc.adhesion));
  return {};
}

Status block(const json& j, const std::string& path, FluidBlock& b) {
  if (!j.is_object()) return wrong(path, "an object", j);
  KINEMA_TRY(known(j, path, {"min", "max", "velocity"}));
  if (!j.contains("min") || !j.contains("max")) return fail(path + ": expected \"min\" and \"max\" corners");
  KINEMA_TRY(vec3(j["min"], path + ".min", b.min));
  KINEMA_TRY(vec3(j["max"], path + ".max", b.max));
  if (j.contains("velocity")) KINEMA_TRY(vec3(j["velocity"], path + ".velocity", b.velocity));
  if (!(b.max.x > b.min.x && b.max.y > b.min.y && b.max.z > b.min.z)) return fail(path + ": expected max above min on every axis");
  return {};
}

Status inlet(const json& j, const std::string& path, FluidInlet& in) {
  if (!j.is_object()) return wrong(path, "an object", j);
  KINEMA_TRY(known(j, path, {"centre", "radius", "velocity", "start", "stop"}));
  if (!j.contains("centre") || !j.contains("velocity")) return fail(path + ": expected \"centre\" and \"velocity\"");
  KINEMA_TRY(vec3(j["centre"], path + ".centre", in.centre));
  KINEMA_TRY(vec3(j["velocity"], path + ".velocity", in.velocity));
  const float speed = glm::length(in.velocity);
  if (!(speed >= 0.01F && speed <= 100.0F)) return fail(path + ".velocity: expected a speed from 0.01 to 100 m/s, found " + to_text(speed));
  if (j.contains("radius")) KINEMA_TRY(json_fields::number_in(j["radius"], path + ".radius", in.radius, 1.0e-4F, 100.0F));
  if (j.contains("start")) KINEMA_TRY(json_fields::number_in(j["start"], path + ".start", in.start, 0.0F, 1.0e9F));
  if (j.contains("stop")) KINEMA_TRY(json_fields::number_in(j["stop"], path + ".stop", in.stop, 0.0F, 1.0e9F));
  return {};
}

}  // namespace

Result<FluidScene> fluid_scene_from_json_text(std::string_view text, const std::string& base) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) return fail("not valid JSON");
  if (!j.is_object()) return wrong("(the file)", "an object", j);
  KINEMA_TRY(known(j, "", {"format", "version", "name", "description", "fps", "frames", "fluid", "boundaries", "blocks", "inlets", "studio", "surface"}));
  if (!j.contains("format") || j["format"] != "kinema-fluid") return wrong("format", "\"kinema-fluid\"", j.value("format", json()));
  if (!j.contains("version") || j["version"] != 1) return wrong("version", "1", j.value("version", json()));
  FluidScene s;
  if (j.contains("name")) {
    if (!j["name"].is_string()) return wrong("name", "a string", j["name"]);
    s.name = j["name"].get<std::string>();
  }
  if (j.contains("description")) {
    if (!j["description"].is_string()) return wrong("description", "a string", j["description"]);
    s.description = j["description"].get<std::string>();
  }
  if (j.contains("fps")) KINEMA_TRY(json_fields::number_in(j["fps"], "fps", s.fps, 1.0F, 10000.0F));
  if (j.contains("frames")) KINEMA_TRY(integer(j["frames"], "frames", s.frames, 1, 10'000'000));
  if (j.contains("fluid")) KINEMA_TRY(fluid_desc(j["fluid"], "fluid", s.fluid));
  if (j.contains("surface")) {
    if (!j["surface"].is_object()) return wrong("surface", "an object", j["surface"]);
    s.surface_json = j["surface"].dump();
  }
  const auto each = [&](const char* key, const auto& read) -> Status {
    if (!j.contains(key)) return {};
    if (!j[key].is_array()) return wrong(key, "an array", j[key]);
    for (std::size_t i = 0; i < j[key].size(); ++i) {
      if (auto ok = read(j[key][i], std::string(key) + "[" + std::to_string(i) + "]"); !ok) return ok;
    }
    return {};
  };
  const auto read_boundary = [&](const json& b, const std::string& path) -> Status {
    FluidBoundary out;
    if (auto ok = boundary(b, path, base, out); !ok) return ok;
    s.boundaries.push_back(std::move(out));
    return {};
  };
  const auto read_block = [&](const json& b, const std::string& path) -> Status {
    FluidBlock out;
    if (auto ok = block(b, path, out); !ok) return ok;
    s.blocks.push_back(out);
    return {};
  };
  const auto read_inlet = [&](const json& b, const std::string& path) -> Status {
    FluidInlet out;
    if (auto ok = inlet(b, path, out); !ok) return ok;
    s.inlets.push_back(out);
    return {};
  };
  KINEMA_TRY(each("boundaries", read_boundary));
  KINEMA_TRY(each("blocks", read_block));
  KINEMA_TRY(each("inlets", read_inlet));
  if (s.blocks.empty() && s.inlets.empty()) return fail("blocks: a scene needs fluid (a block or an inlet)");
  return s;
}

Result<FluidScene> read_fluid_scene_file(const std::string& path) {
  auto bytes = read_whole_file(path);
  if (!bytes) return tl::unexpected(bytes.error());
  auto s = fluid_scene_from_json_text(*bytes, std::filesystem::path(path).parent_path().string());
  if (!s) return tl::unexpected(s.error().within(path));
  return s;
}

Result<FluidRun> FluidRun::create(const FluidScene& scene) {
  auto fluid = Fluid::create(scene.fluid);
  if (!fluid) return tl::unexpected(fluid.error().within("fluid"));
  for (std::size_t i = 0; i < scene.boundaries.size(); ++i) {
    if (auto ok = fluid->add_boundary(scene.boundaries[i].mesh, scene.boundaries[i].desc); !ok) {
      return tl::unexpected(ok.error().within("boundaries[" + std::to_string(i) + "]"));
    }
  }
  FluidRun run(scene, std::move(*fluid));
  for (std::size_t i = 0; i < scene.blocks.size(); ++i) {
    const FluidBlock& b = scene.blocks[i];
    auto left = run.fluid_.add_block(b.min, b.max, b.velocity);
    if (!left) return tl::unexpected(left.error().within("blocks[" + std::to_string(i) + "]"));
    run.left_out_ += *left;
  }
  run.emitted_.assign(scene.inlets.size(), 0.0);
  return run;
}

Status FluidRun::feed(double from_time, double until) {
  const float spacing = 2.0F * scene_.fluid.particle_radius;
  for (std::size_t k = 0; k < scene_.inlets.size(); ++k) {
    const FluidInlet& in = scene_.inlets[k];
    const double from = std::max<double>(from_time, in.start), to = std::min<double>(until, in.stop);
    if (!(to > from)) continue;
    const float speed = glm::length(in.velocity);
    const glm::vec3 n = in.velocity / speed;
    // Two axes across the flow.
    const glm::vec3 helper = std::fabs(n.y) < 0.9F ? glm::vec3(0.0F, 1.0F, 0.0F) : glm::vec3(1.0F, 0.0F, 0.0F);
    const glm::vec3 u = glm::normalize(glm::cross(n, helper)), w = glm::cross(n, u);
    emitted_[k] += speed * (to - from);
    const int reach = static_cast<int>(std::floor(in.radius / spacing));
    // One disc layer per spacing travelled; a layer emitted late starts as far along as it would be.
    while (emitted_[k] >= spacing * (1.0 - 1.0e-6)) {  // (a layer a rounding short counts)
      emitted_[k] = std::max(0.0, emitted_[k] - spacing);
      const glm::vec3 centre = in.centre + n * static_cast<float>(emitted_[k]);
      for (int a = -reach; a <= reach; ++a) {
        for (int b = -reach; b <= reach; ++b) {
          const glm::vec2 q(static_cast<float>(a) * spacing, static_cast<float>(b) * spacing);
          if (glm::dot(q, q) > in.radius * in.radius) continue;
          if (fluid_.size() >= scene_.fluid.capacity) return {};  // full: the inlet stops
          if (auto ok = fluid_.add_particle(centre + q.x * u + q.y * w, in.velocity); !ok) return ok;
        }
      }
    }
  }
  return {};
}

Status FluidRun::frame() {
  const double until = static_cast<double>(frames_ + 1) / scene_.fps;
  if (auto ok = feed(fed_, until); !ok) return ok;
  fed_ = std::max(fed_, until);
  if (auto ok = fluid_.advance(until - fluid_.stats().time); !ok) return ok;
  ++frames_;
  return {};
}

Status FluidRun::step() {
  if (auto ok = fluid_.step(); !ok) return ok;
  const double now = fluid_.stats().time;
  if (auto ok = feed(fed_, now); !ok) return ok;
  fed_ = std::max(fed_, now);
  frames_ = std::max(frames_, static_cast<int>(std::floor(now * scene_.fps + 1.0e-6)));
  return {};
}

float surge_front(const Fluid& fluid, float wall, float floor, float below, float gap) {
  const auto& s = fluid.store();
  std::vector<float> xs;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.column(Column::PositionY)[i] - floor < below) xs.push_back(s.column(Column::PositionX)[i] - wall);
  }
  if (xs.empty()) return 0.0F;
  std::sort(xs.begin(), xs.end());
  float front = xs.front();
  for (std::size_t i = 1; i < xs.size() && xs[i] - xs[i - 1] <= gap; ++i) front = xs[i];
  return front;
}

std::string fluid_frame_bytes(const Fluid& fluid, FluidFrameFormat format) {
  const auto& s = fluid.store();
  const std::size_t n = s.size();
  const auto x = s.column(Column::PositionX), y = s.column(Column::PositionY), z = s.column(Column::PositionZ);
  const auto vx = s.column(Column::VelocityX), vy = s.column(Column::VelocityY), vz = s.column(Column::VelocityZ);
  const auto rho = fluid.density(), p = fluid.pressure();
  std::string out;
  if (format == FluidFrameFormat::Ply) {
    out = "ply\nformat binary_little_endian 1.0\ncomment made by Kinema (SPH fluid; SI units)\nelement vertex " + std::to_string(n) +
          "\nproperty float x\nproperty float y\nproperty float z\nproperty float vx\nproperty float vy\nproperty float vz\n"
          "property float density\nproperty float pressure\nend_header\n";
    out.reserve(out.size() + n * 32);
    for (std::size_t i = 0; i < n; ++i) {
      for (const float v : {x[i], y[i], z[i], vx[i], vy[i], vz[i], rho[i], p[i]}) append_le(out, v);
    }
    return out;
  }
  // Legacy VTK: binary data is big-endian by the format's definition.
  out = "# vtk DataFile Version 3.0\nKinema SPH fluid (SI units)\nBINARY\nDATASET POLYDATA\nPOINTS " + std::to_string(n) + " float\n";
  out.reserve(out.size() + n * 48 + 256);
  for (std::size_t i = 0; i < n; ++i) {
    append_be(out, x[i]);
    append_be(out, y[i]);
    append_be(out, z[i]);
  }
  out += "\nVERTICES " + std::to_string(n) + " " + std::to_string(2 * n) + "\n";
  for (std::size_t i = 0; i < n; ++i) {
    append_be(out, std::int32_t{1});
    append_be(out, static_cast<std::int32_t>(i));
  }
  out += "\nPOINT_DATA " + std::to_string(n) + "\nVECTORS velocity float\n";
  for (std::size_t i = 0; i < n; ++i) {
    append_be(out, vx[i]);
    append_be(out, vy[i]);
    append_be(out, vz[i]);
  }
  out += "\nSCALARS density float 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) append_be(out, rho[i]);
  out += "\nSCALARS pressure float 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) append_be(out, p[i]);
  out += "\n";
  return out;
}

Status write_fluid_frame(const std::string& path, const Fluid& fluid, FluidFrameFormat format) {
  return write_file_atomically(path, fluid_frame_bytes(fluid, format));
}

}  // namespace kinema::sph

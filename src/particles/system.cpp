// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/particles/system.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <numbers>

#include "kinema/core/format.h"
#include "kinema/core/radix_sort.h"
#include "particles/vectorise.h"

namespace kinema::particles {
namespace {

constexpr std::array<const char*, 8> kShapes = {"point", "line", "box", "sphere", "sphereSurface", "disc", "cone", "mesh"};
constexpr float kSurfaceGap = 1e-4F;  // m a collided particle is kept off the surface
constexpr std::size_t kFusedBlock = 1024;  // particles per block of the fused pass (its columns stay in L1/L2)

bool finite(const Vec3f& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
float length(const Vec3f& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }
Vec3f normalized(const Vec3f& v) {
  const float l = length(v);
  return l > 0.0F ? Vec3f{v.x / l, v.y / l, v.z / l} : Vec3f{0.0F, 1.0F, 0.0F};
}
float dot(const Vec3f& a, const Vec3f& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3f cross(const Vec3f& a, const Vec3f& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

// Two unit vectors perpendicular to n and to each other.
void basis(const Vec3f& n, Vec3f& u, Vec3f& v) {
  const Vec3f helper = std::abs(n.y) < 0.9F ? Vec3f{0.0F, 1.0F, 0.0F} : Vec3f{1.0F, 0.0F, 0.0F};
  u = normalized(cross(helper, n));
  v = cross(n, u);
}

Status check_range(const Range& r, const std::string& where, bool positive) {
  if (!std::isfinite(r.mean) || !std::isfinite(r.variance) || r.variance < 0.0F) {
    return fail(where + ": expected a finite mean and a variance >= 0, found " + to_text(r.mean) + " +- " + to_text(r.variance));
  }
  if (positive && !(r.mean > 0.0F)) return fail(where + ".mean: expected > 0, found " + to_text(r.mean));
  return {};
}

}  // namespace

const char* to_string(EmitterShape s) noexcept { return kShapes[static_cast<std::size_t>(s)]; }

std::optional<EmitterShape> emitter_shape_from_string(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kShapes.size(); ++i) {
    if (name == kShapes[i]) return static_cast<EmitterShape>(i);
  }
  return std::nullopt;
}

Status ParticleSystem::validate(const SystemDesc& desc) {
  if (desc.capacity < 1 || desc.capacity > kMaxCapacity) {
    return fail("capacity: expected 1 to " + std::to_string(kMaxCapacity) + " particles, found " + std::to_string(desc.capacity));
  }
  if (desc.substeps < 1 || desc.substeps > 1000) return fail("substeps: expected 1 to 1000, found " + std::to_string(desc.substeps));
  if (desc.threads < 0 || desc.threads > 256) return fail("threads: expected 0 (one per hardware thread) to 256, found " + std::to_string(desc.threads));
  if (!(desc.max_speed > 0.0F)) return fail("maxSpeed: expected > 0");
  const Forces& f = desc.forces;
  if (!finite(f.gravity) || !finite(f.force) || !finite(f.wind)) return fail("forces: not finite numbers");
  if (!(f.linear_drag >= 0.0F) || !(f.quadratic_drag >= 0.0F)) return fail("forces: drag must be >= 0");
  for (std::size_t i = 0; i < desc.emitters.size(); ++i) {
    const Emitter& e = desc.emitters[i];
    const std::string at = "emitters[" + std::to_string(i) + "]";
    if (!finite(e.position) || !finite(e.extent) || !finite(e.direction) || !finite(e.color) || !finite(e.initial_force)) {
      return fail(at + ": position, extent, direction, colour and initial force must be finite");
    }
    if (!(e.rate >= 0.0F) || !std::isfinite(e.rate)) return fail(at + ".rate: expected particles per second >= 0, found " + to_text(e.rate));
    if (!(e.spread >= 0.0F && e.spread <= std::numbers::pi_v<float>)) return fail(at + ".spread: expected 0 to pi radians, found " + to_text(e.spread));
    if (!(e.initial_force_time >= 0.0F) || !std::isfinite(e.initial_force_time)) return fail(at + ".initialForceTime: expected seconds >= 0");
    if (e.shape == EmitterShape::Cone && !(e.spread < std::numbers::pi_v<float> / 2)) {
      return fail(at + ".spread: a cone's half-angle must be below pi/2, found " + to_text(e.spread));
    }
    if (e.shape == EmitterShape::Mesh) {
      if (!e.mesh) return fail(at + ".mesh: a mesh emitter needs a mesh");
      if (auto ok = SurfaceSampler::build(*e.mesh); !ok) return tl::unexpected(ok.error().within(at + ".mesh"));
    }
    for (auto [r, name, positive] : {std::tuple{&e.speed, "speed", false}, {&e.lifetime, "lifetime", true}, {&e.mass, "mass", true},
                                     {&e.size, "size", false}, {&e.alpha, "alpha", false}, {&e.rotation, "rotation", false},
                                     {&e.spin, "spin", false}}) {
      if (auto ok = check_range(*r, at + "." + name, positive); !ok) return tl::unexpected(ok.error());
    }
    for (std::size_t b = 0; b < e.bursts.size(); ++b) {
      if (!std::isfinite(e.bursts[b].time) || e.bursts[b].count < 0 || e.bursts[b].count > 100'000'000) {
        return fail(at + ".bursts[" + std::to_string(b) + "]: expected a finite time and a count from 0 to 1e8");
      }
    }
    for (std::size_t k = 0; k < e.sub_emitters.size(); ++k) {
      const SubEmitter& sub = e.sub_emitters[k];
      const std::string where = at + ".subEmitters[" + std::to_string(k) + "]";
      if (sub.emitters.empty()) return fail(where + ".emitters: expected at least one emitter index");
      for (int target : sub.emitters) {
        if (target < 0 || static_cast<std::size_t>(target) >= desc.emitters.size()) {
          return fail(where + ".emitters: no emitter " + std::to_string(target) + " (there are " + std::to_string(desc.emitters.size()) + ")");
        }
      }
      if (sub.count < 0 || sub.count > 1'000'000) return fail(where + ".count: expected 0 to 1e6, found " + std::to_string(sub.count));
      if (!(sub.inherit_velocity >= 0.0F && sub.inherit_velocity <= 1.0F)) return fail(where + ".inheritVelocity: expected 0 to 1");
    }
  }
  for (std::size_t i = 0; i < desc.colliders.size(); ++i) {
    const Collider& c = desc.colliders[i];
    const std::string at = "colliders[" + std::to_string(i) + "]";
    if (c.shape == Collider::Shape::Plane && (!finite(c.normal) || !(length(c.normal) > 0.0F))) return fail(at + ".normal: expected a non-zero finite vector");
    if (!std::isfinite(c.offset) || !finite(c.center)) return fail(at + ": offset and centre must be finite");
    if (c.shape == Collider::Shape::Sphere && !(c.radius > 0.0F && std::isfinite(c.radius))) return fail(at + ".radius: expected > 0, found " + to_text(c.radius));
    if (c.shape == Collider::Shape::Box && !(finite(c.half_extent) && c.half_extent.x > 0.0F && c.half_extent.y > 0.0F && c.half_extent.z > 0.0F)) {
      return fail(at + ".halfExtent: expected three sizes > 0");
    }
    if (c.shape == Collider::Shape::Mesh) {
      if (!c.mesh) return fail(at + ".mesh: a mesh collider needs a mesh");
      if (auto ok = c.mesh->validate(); !ok) return tl::unexpected(ok.error().within(at + ".mesh"));
      if (c.mesh->triangles.empty()) return fail(at + ".mesh: no triangles");
    }
    if (!(c.restitution >= 0.0F && c.restitution <= 1.0F)) return fail(at + ".restitution: expected 0 to 1, found " + to_text(c.restitution));
    if (!(c.friction >= 0.0F && c.friction <= 1.0F)) return fail(at + ".friction: expected 0 to 1, found " + to_text(c.friction));
  }
  for (std::size_t i = 0; i < f.vortices.size(); ++i) {
    const Vortex& w = f.vortices[i];
    const std::string at = "forces.vortices[" + std::to_string(i) + "]";
    if (!finite(w.center) || !finite(w.axis) || !(length(w.axis) > 0.0F)) return fail(at + ": expected a finite centre and a non-zero axis");
    if (!std::isfinite(w.strength) || !std::isfinite(w.pull) || !(w.radius >= 0.0F) || !std::isfinite(w.radius)) {
      return fail(at + ": expected finite strength and pull and a radius >= 0");
    }
  }
  for (std::size_t i = 0; i < f.attractors.size(); ++i) {
    const Attractor& p = f.attractors[i];
    const std::string at = "forces.attractors[" + std::to_string(i) + "]";
    if (!finite(p.center) || !std::isfinite(p.strength)) return fail(at + ": expected a finite centre and strength");
    if (!(p.softening > 0.0F) || !std::isfinite(p.softening)) return fail(at + ".softening: expected > 0, found " + to_text(p.softening));
    if (!(p.radius >= 0.0F) || !std::isfinite(p.radius)) return fail(at + ".radius: expected >= 0");
  }
  if (!std::isfinite(f.turbulence.amplitude) || !finite(f.turbulence.scroll)) return fail("forces.turbulence: expected finite numbers");
  if (!(f.turbulence.scale > 0.0F) || !std::isfinite(f.turbulence.scale)) return fail("forces.turbulence.scale: expected > 0, found " + to_text(f.turbulence.scale));
  for (std::size_t i = 0; i < desc.ropes.size(); ++i) {
    const Rope& r = desc.ropes[i];
    const std::string at = "ropes[" + std::to_string(i) + "]";
    if (!finite(r.start) || !finite(r.end) || !finite(r.color)) return fail(at + ": start, end and colour must be finite");
    if (r.segments < 1 || r.segments > 100000) return fail(at + ".segments: expected 1 to 100000, found " + std::to_string(r.segments));
    if (!(r.mass > 0.0F) || !std::isfinite(r.mass)) return fail(at + ".mass: expected kg > 0");
    if (!(r.stiffness >= 0.0F && r.damping >= 0.0F && r.bend >= 0.0F && r.size >= 0.0F) ||
        !std::isfinite(r.stiffness + r.damping + r.bend + r.size)) {
      return fail(at + ": stiffness, damping, bend and size must be finite and >= 0");
    }
  }
  for (std::size_t i = 0; i < desc.cloths.size(); ++i) {
    const Cloth& c = desc.cloths[i];
    const std::string at = "cloths[" + std::to_string(i) + "]";
    if (!finite(c.origin) || !finite(c.u_edge) || !finite(c.v_edge) || !finite(c.color)) return fail(at + ": origin, edges and colour must be finite");
    if (c.columns < 2 || c.columns > 2000 || c.rows < 2 || c.rows > 2000) return fail(at + ": expected 2 to 2000 columns and rows");
    if (!(c.mass > 0.0F) || !std::isfinite(c.mass)) return fail(at + ".mass: expected kg > 0");
    if (!(c.structural >= 0.0F && c.shear >= 0.0F && c.bend >= 0.0F && c.damping >= 0.0F && c.size >= 0.0F) ||
        !std::isfinite(c.structural + c.shear + c.bend + c.damping + c.size)) {
      return fail(at + ": spring constants, damping and size must be finite and >= 0");
    }
  }
  if (const std::size_t need = SpringNetwork::particle_count(desc.ropes, desc.cloths); need > desc.capacity) {
    return fail("capacity: the ropes and cloths need " + std::to_string(need) + " particles, found " + std::to_string(desc.capacity));
  }
  const SpriteSheet& sheet = desc.sprite_sheet;
  if (sheet.frames != 0 && (sheet.columns < 1 || sheet.rows < 1 || sheet.frames < 0 || sheet.frames > sheet.columns * sheet.rows ||
                            !(sheet.cycles > 0.0F) || !std::isfinite(sheet.cycles))) {
    return fail("spriteSheet: expected columns, rows >= 1, frames from 1 to columns x rows and cycles > 0");
  }
  const auto check_curve = [](const anim::RawTrack& t, anim::ValueType type, const char* name) -> Status {
    if (t.keys.empty()) return {};
    if (t.type != type) return fail(std::string("overLife.") + name + ": expected a " + anim::to_string(type) + " track");
    if (auto built = anim::Track::build(t); !built) return tl::unexpected(built.error().within(std::string("overLife.") + name));
    return {};
  };
  if (auto ok = check_curve(desc.over_life.color, anim::ValueType::Color3, "color"); !ok) return ok;
  if (auto ok = check_curve(desc.over_life.alpha, anim::ValueType::Alpha, "alpha"); !ok) return ok;
  if (auto ok = check_curve(desc.over_life.size, anim::ValueType::Float, "size"); !ok) return ok;
  if (auto ok = check_curve(desc.over_life.speed, anim::ValueType::Float, "speed"); !ok) return ok;
  if (auto ok = check_curve(desc.over_life.spin, anim::ValueType::Float, "spin"); !ok) return ok;
  return {};
}

Result<ParticleSystem> ParticleSystem::create(SystemDesc desc) {
  if (auto ok = validate(desc); !ok) return tl::unexpected(ok.error());
  auto store = ParticleStore::create(desc.capacity);
  if (!store) return tl::unexpected(store.error());
  ParticleSystem s;
  const auto column = [&](const char* name) { return static_cast<int>(store->add_column(name).value()); };
  const auto track = [](const anim::RawTrack& t) { return t.keys.empty() ? std::nullopt : std::optional(anim::Track::build(t).value()); };
  s.color_over_life_ = track(desc.over_life.color);
  s.alpha_over_life_ = track(desc.over_life.alpha);
  s.size_over_life_ = track(desc.over_life.size);
  s.speed_over_life_ = track(desc.over_life.speed);
  s.spin_over_life_ = track(desc.over_life.spin);
  if (s.size_over_life_) s.birth_size_column_ = column("birth_size");
  bool spins = s.spin_over_life_.has_value();
  bool subs = false;
  for (const Emitter& e : desc.emitters) {
    spins |= e.spin.mean != 0.0F || e.spin.variance != 0.0F;
    subs |= !e.sub_emitters.empty();
  }
  if (spins) s.spin_column_ = column("spin");
  if (s.spin_over_life_) s.birth_spin_column_ = column("birth_spin");
  if (s.speed_over_life_) s.speed_factor_column_ = column("speed_factor");
  if (desc.sprite_sheet.frames > 0) s.frame_column_ = column("frame");
  if (subs) s.emitter_column_ = column("emitter");
  bool swept = false;
  for (const Collider& c : desc.colliders) swept |= c.shape != Collider::Shape::Plane;
  if (swept) {
    s.previous_column_ = column("previous_x");
    column("previous_y");
    column("previous_z");
  }
  for (const Emitter& e : desc.emitters) {
    s.samplers_.push_back(e.shape == EmitterShape::Mesh ? std::optional(SurfaceSampler::build(*e.mesh).value()) : std::nullopt);
  }
  for (const Collider& c : desc.colliders) {
    if (c.shape != Collider::Shape::Mesh) {
      s.grids_.emplace_back();
      continue;
    }
    auto grid = TriangleGrid::build(*c.mesh);
    if (!grid) return tl::unexpected(grid.error().within("colliders[" + std::to_string(s.grids_.size()) + "].mesh"));
    s.grids_.emplace_back(std::move(*grid));
  }
  auto network = SpringNetwork::build(desc.ropes, desc.cloths, *store);
  if (!network) return tl::unexpected(network.error());
  s.network_ = std::move(*network);
  s.coupled_path_ = !desc.ropes.empty() || !desc.cloths.empty() || !desc.user_forces.empty();
  if (s.coupled_path_) s.coupled_ = CoupledIntegrator(desc.capacity);
  s.subs_of_.resize(desc.emitters.size());
  for (std::size_t k = 0; k < desc.emitters.size(); ++k) {
    for (const SubEmitter& sub : desc.emitters[k].sub_emitters) {
      s.subs_of_[k].push_back(static_cast<std::uint32_t>(s.subs_.size()));
      s.subs_.push_back(sub);
    }
  }
  if (desc.threads != 1) s.tasks_ = std::make_unique<TaskSystem>(desc.threads);
  s.store_ = std::move(*store);
  s.rng_ = Pcg32(desc.seed);
  s.carry_.assign(desc.emitters.size(), 0.0);
  s.expired_.reserve(desc.capacity);
  s.expired_scratch_.resize(desc.capacity);
  s.block_found_.reserve(desc.capacity / kFusedBlock + 1);
  s.desc_ = std::move(desc);
  return s;
}

void ParticleSystem::emit(std::size_t emitter, int count, const Vec3f* at, const Vec3f* parent_velocity, float inherit) {
  const Emitter& e = desc_.emitters[emitter];
  const auto [first, n] = store_.spawn(static_cast<std::size_t>(std::max(0, count)));
  // One 24-bit draw per random number (the same floats natively and in wasm); none for a fixed value.
  const auto draw = [&](const Range& r) { return r.variance == 0.0F ? r.mean : r.mean + r.variance * (2.0F * rng_.uniform_float() - 1.0F); };
  const Vec3f dir = normalized(e.direction);
  const Vec3f origin = at != nullptr ? *at : e.position;
  Vec3f u, v;
  basis(dir, u, v);
  const auto [px, py, pz, vx, vy, vz] = store_.kinematics();
  const auto r01 = [&] { return rng_.uniform_float(); };
  // A point uniform in the unit disc by rejection from the square (about 1.27 tries): no sine or
  // cosine, so the same bits natively and in wasm (their libm differ) and cheaper than a libm call.
  const auto unit_disc = [&](float& a, float& b) {
    do {
      a = 2.0F * r01() - 1.0F;
      b = 2.0F * r01() - 1.0F;
    } while (a * a + b * b > 1.0F);
  };
  // A direction uniform on the unit circle: a disc point scaled to length 1 (not the centre).
  const auto unit_circle = [&](float& c, float& s) {
    float r2 = 0.0F;
    do {
      unit_disc(c, s);
      r2 = c * c + s * s;
    } while (r2 < 1e-12F);
    const float inv = 1.0F / std::sqrt(r2);
    c *= inv;
    s *= inv;
  };
  // Once per call, in double and rounded to float: the same bits from glibc and from wasm's libc.
  const float cap = static_cast<float>(1.0 - std::cos(static_cast<double>(e.spread)));  // the height of the cap of directions
  const float tilt_at_rim = static_cast<float>(std::tan(static_cast<double>(e.spread)));
  for (std::size_t i = first; i < first + n; ++i) {
    Vec3f p{0.0F, 0.0F, 0.0F};  // offset from the origin
    Vec3f axis = dir;           // the centre of the cone of directions
    bool spread_cap = true;
    switch (e.shape) {
      case EmitterShape::Point: break;
      case EmitterShape::Line: {
        const float t = r01();
        p = {e.extent.x * t, e.extent.y * t, e.extent.z * t};
        break;
      }
      case EmitterShape::Box: p = {e.extent.x * (2 * r01() - 1), e.extent.y * (2 * r01() - 1), e.extent.z * (2 * r01() - 1)}; break;
      case EmitterShape::Sphere: {
        // Uniform in the ball by rejection from the cube (about 1.91 tries), no cube root.
        Vec3f q;
        do {
          q = {2 * r01() - 1, 2 * r01() - 1, 2 * r01() - 1};
        } while (dot(q, q) > 1.0F);
        p = {e.extent.x * q.x, e.extent.x * q.y, e.extent.x * q.z};
        if (e.along_normal) axis = normalized(q);
        break;
      }
      case EmitterShape::SphereSurface: {
        // Marsaglia (1972): (a, b) uniform in the unit disc, s = a^2 + b^2, gives the uniform point
        // (2a sqrt(1 - s), 2b sqrt(1 - s), 1 - 2s) on the sphere.
        float a, b;
        unit_disc(a, b);
        const float s2 = a * a + b * b, k = 2.0F * std::sqrt(1.0F - s2);
        const Vec3f out{a * k, b * k, 1.0F - 2.0F * s2};
        p = {e.extent.x * out.x, e.extent.x * out.y, e.extent.x * out.z};
        if (e.along_normal) axis = out;
        break;
      }
      case EmitterShape::Disc: {
        float a, b;
        unit_disc(a, b);
        a *= e.extent.x;
        b *= e.extent.x;
        p = {a * u.x + b * v.x, a * u.y + b * v.y, a * u.z + b * v.z};
        break;
      }
      case EmitterShape::Cone: {
        // Rays of a cone: from the base disc, tilted outward by up to spread at the rim.
        if (e.extent.x > 0.0F) {
          float a, b;
          unit_disc(a, b);
          const float s = std::sqrt(a * a + b * b);  // the distance from the axis, a fraction of the radius
          float c = 1.0F, sn = 0.0F;
          if (s > 0.0F) c = a / s, sn = b / s;
          const Vec3f radial{c * u.x + sn * v.x, c * u.y + sn * v.y, c * u.z + sn * v.z};
          const float r = e.extent.x * s, tilt = tilt_at_rim * s;
          p = {radial.x * r, radial.y * r, radial.z * r};
          axis = normalized({dir.x + radial.x * tilt, dir.y + radial.y * tilt, dir.z + radial.z * tilt});
          spread_cap = false;
        }
        break;
      }
      case EmitterShape::Mesh: {
        glm::vec3 point, normal;
        samplers_[emitter]->sample(r01(), r01(), r01(), point, normal);
        p = {point.x, point.y, point.z};
        if (e.along_normal) axis = {normal.x, normal.y, normal.z};
        break;
      }
    }
    Vec3f d = axis;
    if (spread_cap && e.spread > 0.0F) {
      // A direction uniform over the spherical cap of half-angle spread around the axis: its height
      // uniform (Archimedes), its angle around the axis uniform.
      Vec3f au = u, av = v;
      if (axis.x != dir.x || axis.y != dir.y || axis.z != dir.z) basis(axis, au, av);
      const float cz = 1 - r01() * cap;
      const float sz = std::sqrt(std::max(0.0F, 1 - cz * cz));
      float c, sn;
      unit_circle(c, sn);
      const float cx = sz * c, cy = sz * sn;
      d = {axis.x * cz + au.x * cx + av.x * cy, axis.y * cz + au.y * cx + av.y * cy, axis.z * cz + au.z * cx + av.z * cy};
    }
    const float speed = draw(e.speed);
    const float mass = std::max(1e-6F, draw(e.mass));
    const float push = e.initial_force_time / mass;
    px[i] = origin.x + p.x;
    py[i] = origin.y + p.y;
    pz[i] = origin.z + p.z;
    vx[i] = d.x * speed + e.initial_force.x * push;
    vy[i] = d.y * speed + e.initial_force.y * push;
    vz[i] = d.z * speed + e.initial_force.z * push;
    if (parent_velocity != nullptr) {
      vx[i] += inherit * parent_velocity->x;
      vy[i] += inherit * parent_velocity->y;
      vz[i] += inherit * parent_velocity->z;
    }
    store_.column(Column::Lifetime)[i] = std::max(0.0F, draw(e.lifetime));
    store_.column(Column::Mass)[i] = mass;
    store_.column(Column::Size)[i] = std::max(0.0F, draw(e.size));
    store_.column(Column::Rotation)[i] = draw(e.rotation);
    if (birth_size_column_ >= 0) store_.column(static_cast<std::size_t>(birth_size_column_))[i] = store_.column(Column::Size)[i];
    if (spin_column_ >= 0) {
      const float spin = draw(e.spin);
      store_.column(static_cast<std::size_t>(spin_column_))[i] = spin;
      if (birth_spin_column_ >= 0) store_.column(static_cast<std::size_t>(birth_spin_column_))[i] = spin;
    }
    if (speed_factor_column_ >= 0) {
      float c0 = 1.0F;
      anim::TrackCursor cursor;
      speed_over_life_->sample(0.0, cursor, std::span<float>(&c0, 1));
      store_.column(static_cast<std::size_t>(speed_factor_column_))[i] = c0;
    }
    if (emitter_column_ >= 0) store_.column(static_cast<std::size_t>(emitter_column_))[i] = static_cast<float>(emitter);
    store_.column(Column::ColorR)[i] = e.color.x;
    store_.column(Column::ColorG)[i] = e.color.y;
    store_.column(Column::ColorB)[i] = e.color.z;
    store_.column(Column::ColorA)[i] = std::clamp(draw(e.alpha), 0.0F, 1.0F);
    if (!subs_of_[emitter].empty()) queue(SubEmitterEvent::Birth, i);
  }
}

void ParticleSystem::queue(SubEmitterEvent event, std::size_t i) {
  if (emitter_column_ < 0) return;
  const auto emitter = static_cast<std::size_t>(store_.column(static_cast<std::size_t>(emitter_column_))[i]);
  if (emitter >= subs_of_.size()) return;
  for (std::uint32_t k : subs_of_[emitter]) {
    if (subs_[k].event != event) continue;
    events_.push_back({k,
                       {store_.column(Column::PositionX)[i], store_.column(Column::PositionY)[i], store_.column(Column::PositionZ)[i]},
                       {store_.column(Column::VelocityX)[i], store_.column(Column::VelocityY)[i], store_.column(Column::VelocityZ)[i]}});
  }
}

void ParticleSystem::remove_expired() {
  // expired_ lists the particles to go in ascending order; death sub-emitters fire for each (at its
  // place before anything moves), then all go at once.
  if (emitter_column_ >= 0) {
    for (std::uint32_t i : expired_) queue(SubEmitterEvent::Death, i);
  }
  store_.kill_all(expired_);
  expired_.clear();
}

void ParticleSystem::apply_over_life(float dt) {
  const std::size_t n = store_.size();
  if (spin_column_ >= 0) {
    float* rotation = store_.column(Column::Rotation).data();
    const float* spin = store_.column(static_cast<std::size_t>(spin_column_)).data();
    for (std::size_t i = network_.particles; i < n; ++i) rotation[i] += spin[i] * dt;
  }
  const bool curves = color_over_life_ || alpha_over_life_ || size_over_life_ || speed_over_life_ || spin_over_life_;
  if (!curves && frame_column_ < 0) return;
  const float* age = store_.column(Column::Age).data();
  const float* life = store_.column(Column::Lifetime).data();
  float* r = store_.column(Column::ColorR).data();
  float* g = store_.column(Column::ColorG).data();
  float* b = store_.column(Column::ColorB).data();
  float* a = store_.column(Column::ColorA).data();
  float* size = store_.column(Column::Size).data();
  float* vel[3] = {store_.column(Column::VelocityX).data(), store_.column(Column::VelocityY).data(), store_.column(Column::VelocityZ).data()};
  const auto col = [&](int c) { return c >= 0 ? store_.column(static_cast<std::size_t>(c)).data() : nullptr; };
  const float* birth = col(birth_size_column_);
  float* spin = col(spin_column_);
  const float* birth_spin = col(birth_spin_column_);
  float* speed_factor = col(speed_factor_column_);
  float* frame = col(frame_column_);
  const SpriteSheet& sheet = desc_.sprite_sheet;
  anim::TrackCursor cc, ca, cs, cv, cw;
  float v[3];
  for (std::size_t i = network_.particles; i < n; ++i) {
    const double u = life[i] > 0.0F && std::isfinite(life[i]) ? std::min(1.0, static_cast<double>(age[i]) / life[i]) : 0.0;
    if (color_over_life_) {
      color_over_life_->sample(u, cc, std::span<float>(v, 3));
      r[i] = v[0];
      g[i] = v[1];
      b[i] = v[2];
    }
    if (alpha_over_life_) {
      alpha_over_life_->sample(u, ca, std::span<float>(v, 1));
      a[i] = v[0];
    }
    if (size_over_life_) {
      size_over_life_->sample(u, cs, std::span<float>(v, 1));
      size[i] = birth[i] * v[0];
    }
    if (speed_over_life_) {
      speed_over_life_->sample(u, cv, std::span<float>(v, 1));
      // Scale by the curve's change since the last step, so forces still act in between.
      const float before = speed_factor[i];
      const float k = before != 0.0F ? v[0] / before : 0.0F;
      for (float* c : vel) c[i] *= k;
      speed_factor[i] = v[0];
    }
    if (spin_over_life_) {
      spin_over_life_->sample(u, cw, std::span<float>(v, 1));
      spin[i] = birth_spin[i] * v[0];
    }
    if (frame != nullptr) {
      const double f = std::floor(u * sheet.frames * sheet.cycles);
      frame[i] = static_cast<float>(std::fmod(std::min(f, 1e9), static_cast<double>(sheet.frames)));
    }
  }
}

void ParticleSystem::collide() {
  // Named pointers, not a structured binding: lambdas below capture them (clang 14, wasm).
  const Kinematics k = store_.kinematics();
  float *px = k.px, *py = k.py, *pz = k.pz, *vx = k.vx, *vy = k.vy, *vz = k.vz;
  const auto prev = [&](int c) { return previous_column_ >= 0 ? store_.column(static_cast<std::size_t>(previous_column_ + c)).data() : nullptr; };
  float* qx = prev(0);
  float* qy = prev(1);
  float* qz = prev(2);
  // The response at a contact: the particle at point (already off the surface), n the unit normal
  // facing where it came from. Returns false when the particle was killed (i now holds another).
  const auto respond = [&](const Collider& c, std::size_t i, const Vec3f& point, const Vec3f& n) {
    if (c.response == Collider::Response::Kill && i >= network_.particles) {
      px[i] = point.x;
      py[i] = point.y;
      pz[i] = point.z;
      queue(SubEmitterEvent::Collision, i);
      store_.kill(i);
      return false;
    }
    px[i] = point.x;
    py[i] = point.y;
    pz[i] = point.z;
    const float vn = n.x * vx[i] + n.y * vy[i] + n.z * vz[i];
    if (c.response == Collider::Response::Stick) {
      vx[i] = vy[i] = vz[i] = 0.0F;
    } else if (vn < 0.0F) {
      const float tx = vx[i] - vn * n.x, ty = vy[i] - vn * n.y, tz = vz[i] - vn * n.z;
      const float keep = 1.0F - c.friction;
      const float out = -c.restitution * vn;
      vx[i] = tx * keep + out * n.x;
      vy[i] = ty * keep + out * n.y;
      vz[i] = tz * keep + out * n.z;
    }
    queue(SubEmitterEvent::Collision, i);
    return true;
  };
  for (std::size_t ci = 0; ci < desc_.colliders.size(); ++ci) {
    const Collider& c = desc_.colliders[ci];
    for (std::size_t i = 0; i < store_.size();) {
      const Vec3f p1{px[i], py[i], pz[i]};
      std::optional<std::pair<Vec3f, Vec3f>> contact;  // point, normal
      switch (c.shape) {
        case Collider::Shape::Plane: {
          // A half-space cannot be tunnelled through: a particle behind it is projected back onto it.
          const Vec3f n = normalized(c.normal);
          const float depth = c.offset - dot(n, p1);
          if (depth > 0.0F) contact = {{p1.x + n.x * depth, p1.y + n.y * depth, p1.z + n.z * depth}, n};
          break;
        }
        case Collider::Shape::Sphere: {
          const Vec3f p0{qx[i], qy[i], qz[i]};
          const Vec3f o{p0.x - c.center.x, p0.y - c.center.y, p0.z - c.center.z};
          const Vec3f d{p1.x - p0.x, p1.y - p0.y, p1.z - p0.z};
          const Vec3f e{p1.x - c.center.x, p1.y - c.center.y, p1.z - c.center.z};
          const float r2 = c.radius * c.radius;
          const bool start_in = dot(o, o) < r2, end_in = dot(e, e) < r2;
          // Where the path crosses the sphere: |o + t d| = r.
          const float A = dot(d, d), B = dot(o, d), C = dot(o, o) - r2;
          const float disc = B * B - A * C;
          float t = -1.0F;
          if (!c.inside && !start_in && A > 0.0F && disc >= 0.0F) t = (-B - std::sqrt(disc)) / A;  // entry
          if (c.inside && start_in && !end_in && A > 0.0F && disc >= 0.0F) t = (-B + std::sqrt(disc)) / A;  // exit
          Vec3f hit = p1;
          bool touched = false;
          if (t >= 0.0F && t <= 1.0F) {
            hit = {p0.x + d.x * t, p0.y + d.y * t, p0.z + d.z * t};
            touched = true;
          } else if (c.inside ? !end_in : end_in) {
            touched = true;  // started on the wrong side (born there): pushed out radially
          }
          if (touched) {
            Vec3f n = normalized({hit.x - c.center.x, hit.y - c.center.y, hit.z - c.center.z});
            const float r = c.inside ? c.radius - kSurfaceGap : c.radius + kSurfaceGap;
            const Vec3f point{c.center.x + n.x * r, c.center.y + n.y * r, c.center.z + n.z * r};
            if (c.inside) n = {-n.x, -n.y, -n.z};
            contact = {point, n};
          }
          break;
        }
        case Collider::Shape::Box: {
          const Vec3f lo{c.center.x - c.half_extent.x, c.center.y - c.half_extent.y, c.center.z - c.half_extent.z};
          const Vec3f hi{c.center.x + c.half_extent.x, c.center.y + c.half_extent.y, c.center.z + c.half_extent.z};
          const float p1a[3] = {p1.x, p1.y, p1.z}, loa[3] = {lo.x, lo.y, lo.z}, hia[3] = {hi.x, hi.y, hi.z};
          if (c.inside) {
            // A container is six half-spaces: each axis is clamped back inside, the deepest one gives the normal.
            float point[3] = {p1a[0], p1a[1], p1a[2]}, normal[3] = {0, 0, 0}, deepest = 0.0F;
            for (int ax = 0; ax < 3; ++ax) {
              const float below = loa[ax] - p1a[ax], above = p1a[ax] - hia[ax];
              if (below > 0.0F) point[ax] = loa[ax] + kSurfaceGap;
              if (above > 0.0F) point[ax] = hia[ax] - kSurfaceGap;
              if (below > deepest) deepest = below, normal[0] = normal[1] = normal[2] = 0.0F, normal[ax] = 1.0F;
              if (above > deepest) deepest = above, normal[0] = normal[1] = normal[2] = 0.0F, normal[ax] = -1.0F;
            }
            if (deepest > 0.0F) {
              // Every violated axis loses its outward velocity; the deepest one is the contact normal.
              float* va[3] = {vx, vy, vz};
              for (int ax = 0; ax < 3; ++ax) {
                if (normal[ax] != 0.0F) continue;
                if ((p1a[ax] < loa[ax] && va[ax][i] < 0.0F) || (p1a[ax] > hia[ax] && va[ax][i] > 0.0F)) va[ax][i] *= -c.restitution;
              }
              contact = {{point[0], point[1], point[2]}, {normal[0], normal[1], normal[2]}};
            }
            break;
          }
          // A solid box: the slab test along the path gives the entry time and face.
          const float p0a[3] = {qx[i], qy[i], qz[i]};
          float t_in = -INFINITY, t_out = INFINITY;
          int face = -1;
          bool start_inside = true;
          for (int ax = 0; ax < 3; ++ax) {
            start_inside &= p0a[ax] > loa[ax] && p0a[ax] < hia[ax];
            const float dd = p1a[ax] - p0a[ax];
            if (dd == 0.0F) {
              if (p0a[ax] <= loa[ax] || p0a[ax] >= hia[ax]) t_in = INFINITY;
              continue;
            }
            float t0 = (loa[ax] - p0a[ax]) / dd, t1 = (hia[ax] - p0a[ax]) / dd;
            if (t0 > t1) std::swap(t0, t1);
            if (t0 > t_in) t_in = t0, face = ax;
            t_out = std::min(t_out, t1);
          }
          float normal[3] = {0, 0, 0};
          float point[3];
          if (start_inside) {
            // Born inside: out through the nearest face.
            float best = INFINITY;
            for (int ax = 0; ax < 3; ++ax) {
              for (int side = 0; side < 2; ++side) {
                const float dist = side == 0 ? p1a[ax] - loa[ax] : hia[ax] - p1a[ax];
                if (dist < best) best = dist, face = ax * 2 + side;
              }
            }
            for (int ax = 0; ax < 3; ++ax) point[ax] = p1a[ax];
            const int ax = face / 2;
            normal[ax] = face % 2 == 0 ? -1.0F : 1.0F;
            point[ax] = face % 2 == 0 ? loa[ax] - kSurfaceGap : hia[ax] + kSurfaceGap;
            contact = {{point[0], point[1], point[2]}, {normal[0], normal[1], normal[2]}};
          } else if (face >= 0 && t_in <= t_out && t_in >= 0.0F && t_in <= 1.0F) {
            const float dd = p1a[face] - p0a[face];
            normal[face] = dd > 0.0F ? -1.0F : 1.0F;
            for (int ax = 0; ax < 3; ++ax) point[ax] = p0a[ax] + (p1a[ax] - p0a[ax]) * t_in + normal[ax] * kSurfaceGap;
            contact = {{point[0], point[1], point[2]}, {normal[0], normal[1], normal[2]}};
          }
          break;
        }
        case Collider::Shape::Mesh: {
          const glm::vec3 p0(qx[i], qy[i], qz[i]);
          if (const auto hit = grids_[ci]->first_hit(p0, glm::vec3(p1.x, p1.y, p1.z))) {
            const glm::vec3 point = p0 + (glm::vec3(p1.x, p1.y, p1.z) - p0) * hit->t + hit->normal * kSurfaceGap;
            contact = {{point.x, point.y, point.z}, {hit->normal.x, hit->normal.y, hit->normal.z}};
          }
          break;
        }
      }
      if (contact && !respond(c, i, contact->first, contact->second)) continue;
      ++i;
    }
  }
}

Status ParticleSystem::blow_up(float dt) const {
  // A NaN or a runaway speed stops the run with a message instead of writing garbage. The scan is a
  // branch-free reduction (it vectorises); only a bad step looks for the particle to name.
  const std::size_t n = store_.size();
  const float* __restrict px = store_.column(Column::PositionX).data();
  const float* __restrict py = store_.column(Column::PositionY).data();
  const float* __restrict pz = store_.column(Column::PositionZ).data();
  const float* __restrict vx = store_.column(Column::VelocityX).data();
  const float* __restrict vy = store_.column(Column::VelocityY).data();
  const float* __restrict vz = store_.column(Column::VelocityZ).data();
  const float limit2 = desc_.max_speed * desc_.max_speed;
  const auto bad = [&](std::size_t i) {
    const float s2 = vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i];
    const float p = px[i] + py[i] + pz[i];
    return static_cast<bool>(static_cast<int>(!(s2 <= limit2)) | static_cast<int>(!(p - p == 0.0F)));  // p - p is NaN for inf or NaN
  };
  int any = 0;
  for (std::size_t i = 0; i < n; ++i) any |= bad(i) ? 1 : 0;
  if (any == 0) return {};
  std::size_t i = 0;
  while (!bad(i)) ++i;
  const float s2 = vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i];
  return fail("step " + std::to_string(steps_ + 1) + " (t = " + to_text(time_ + dt) + " s): particle " + std::to_string(i) +
              " blew up (speed " + to_text(std::sqrt(s2)) + " m/s, position " + to_text(px[i]) + ", " + to_text(py[i]) + ", " +
              to_text(pz[i]) + "); try a smaller dt or more substeps");
}

bool ParticleSystem::fused_path() const noexcept {
  if (coupled_path_ || previous_column_ >= 0) return false;
  for (const Collider& c : desc_.colliders) {
    if (c.shape != Collider::Shape::Plane || c.response == Collider::Response::Kill) return false;
  }
  for (const SubEmitter& sub : subs_) {
    if (sub.event == SubEmitterEvent::Collision) return false;
  }
  return true;
}

namespace {

// Planes that bounce or stick, without a branch per particle (the loop vectorises): the same
// arithmetic as ParticleSystem::collide's general loop.
template <bool Stick>
KINEMA_SELECTS_VECTORISE KINEMA_WIDE_CLONES void plane_kernel(float nx, float ny, float nz, float offset, float keep, float e, float* __restrict px, float* __restrict py,
                  float* __restrict pz, float* __restrict vx, float* __restrict vy, float* __restrict vz, std::size_t n) noexcept {
  // Selects, not branches (and & rather than &&): the loop if-converts and vectorises.
  for (std::size_t i = 0; i < n; ++i) {
    const float depth = offset - (nx * px[i] + ny * py[i] + nz * pz[i]);
    const bool hit = depth > 0.0F;
    const float push = hit ? depth : 0.0F;
    px[i] += nx * push;
    py[i] += ny * push;
    pz[i] += nz * push;
    // Both outcomes are computed and one is selected (never a conditional store, which SSE2 cannot
    // vectorise, nor arithmetic inside a conditional, which trapping-math semantics keep a branch).
    const float ox = vx[i], oy = vy[i], oz = vz[i];
    if constexpr (Stick) {
      const float keep_velocity = hit ? 0.0F : 1.0F;  // a product, not a select of a constant (which stays a branch)
      vx[i] = ox * keep_velocity;
      vy[i] = oy * keep_velocity;
      vz[i] = oz * keep_velocity;
    } else {
      const float vn = nx * ox + ny * oy + nz * oz;
      const float out = -e * vn;
      const float bx = (ox - vn * nx) * keep + out * nx, by = (oy - vn * ny) * keep + out * ny, bz = (oz - vn * nz) * keep + out * nz;
      const bool bounce = hit & (vn < 0.0F);
      vx[i] = bounce ? bx : ox;
      vy[i] = bounce ? by : oy;
      vz[i] = bounce ? bz : oz;
    }
  }
}

// The plane collider c on n particles, with the same arithmetic as ParticleSystem::collide.
void plane_kernel(const Collider& c, const Kinematics& k, std::size_t begin, std::size_t n) noexcept {
  const Vec3f nn = normalized(c.normal);
  if (c.response == Collider::Response::Stick) {
    plane_kernel<true>(nn.x, nn.y, nn.z, c.offset, 0.0F, 0.0F, k.px + begin, k.py + begin, k.pz + begin, k.vx + begin, k.vy + begin,
                       k.vz + begin, n);
  } else {
    plane_kernel<false>(nn.x, nn.y, nn.z, c.offset, 1.0F - c.friction, c.restitution, k.px + begin, k.py + begin, k.pz + begin,
                        k.vx + begin, k.vy + begin, k.vz + begin, n);
  }
}

// The health check (any speed over the limit, any non-finite position) and ageing, in one
// branch-free loop.
KINEMA_WIDE_CLONES void health_and_age(const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                                       const float* __restrict vx, const float* __restrict vy, const float* __restrict vz,
                                       float* __restrict age, float limit2, float dt, std::size_t n, int& bad) noexcept {
  int b = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float s2 = vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i];
    const float p = px[i] + py[i] + pz[i];
    b |= static_cast<int>(!(s2 <= limit2)) | static_cast<int>(!(p - p == 0.0F));  // p - p is NaN for an infinite or NaN position
    age[i] += dt;
  }
  bad = b;
}

// Lists the particles of [b, e) with age >= lifetime into out, in order; returns how many. Few expire
// in a step, so chunks of 16 are tested first with a vectorised test, and only a chunk with one
// looks at its particles one by one.
std::uint32_t find_expired(const float* __restrict age, const float* __restrict life, std::size_t b, std::size_t e,
                           std::uint32_t* __restrict out) noexcept {
  constexpr std::size_t kChunk = 16;
  std::uint32_t found = 0;
  std::size_t i = b;
  for (; i + kChunk <= e; i += kChunk) {
    int any = 0;
    for (std::size_t j = 0; j < kChunk; ++j) any |= static_cast<int>(age[i + j] >= life[i + j]);
    if (any == 0) continue;
    for (std::size_t j = i; j < i + kChunk; ++j) {
      out[found] = static_cast<std::uint32_t>(j);
      found += age[j] >= life[j] ? 1U : 0U;
    }
  }
  for (; i < e; ++i) {
    out[found] = static_cast<std::uint32_t>(i);
    found += age[i] >= life[i] ? 1U : 0U;
  }
  return found;
}

}  // namespace

Status ParticleSystem::fused_pass(float dt) {
  // Integration, planes, the health check and ageing, block by block, so each block's columns stay
  // in cache between the passes; the blocks run in parallel when the system has threads. Each block
  // lists its expired particles in its own stretch of expired_, gathered in block order afterwards.
  const std::size_t n = store_.size();
  const std::size_t blocks = (n + kFusedBlock - 1) / kFusedBlock;
  block_found_.resize(blocks);
  std::atomic<int> unhealthy{0};
  const float limit2 = desc_.max_speed * desc_.max_speed;
  const auto block = [&](std::size_t begin, std::size_t end) {
    for (std::size_t b = begin; b < end; b += kFusedBlock) {
      const std::size_t e = std::min(end, b + kFusedBlock);
      integrate_range(store_, desc_.forces, desc_.integrator, dt, desc_.substeps, time_, b, e);
      const Kinematics k = store_.kinematics();
      for (const Collider& c : desc_.colliders) plane_kernel(c, k, b, e - b);
      int bad = 0;
      health_and_age(k.px + b, k.py + b, k.pz + b, k.vx + b, k.vy + b, k.vz + b, store_.column(Column::Age).data() + b, limit2, dt, e - b,
                     bad);
      if (bad != 0) unhealthy.store(1, std::memory_order_relaxed);
      block_found_[b / kFusedBlock] = find_expired(store_.column(Column::Age).data(), store_.column(Column::Lifetime).data(), b, e,
                                                   expired_scratch_.data() + b);
    }
  };
  if (tasks_ && tasks_->thread_count() > 1 && n >= 4 * kFusedBlock) {
    tasks_->parallel_for(n, 4 * kFusedBlock, block);
  } else {
    block(0, n);
  }
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const auto from = expired_scratch_.begin() + static_cast<std::ptrdiff_t>(blk * kFusedBlock);
    expired_.insert(expired_.end(), from, from + block_found_[blk]);  // within the reserved capacity
  }
  if (unhealthy.load() != 0) {
    expired_.clear();
    return blow_up(dt);
  }
  return {};
}

void ParticleSystem::depth_order(const Vec3f& eye, const Vec3f& forward, std::vector<std::uint32_t>& order) {
  const std::size_t n = store_.size();
  const Vec3f f = normalized(forward);
  const float* px = store_.column(Column::PositionX).data();
  const float* py = store_.column(Column::PositionY).data();
  const float* pz = store_.column(Column::PositionZ).data();
  keys_.resize(n);
  sort_keys_.resize(n);
  order.resize(n);
  sort_order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Far first: sort ascending on the negated depth, as an unsigned key that orders like the float.
    const float depth = -((px[i] - eye.x) * f.x + (py[i] - eye.y) * f.y + (pz[i] - eye.z) * f.z);
    std::uint32_t bits;
    std::memcpy(&bits, &depth, sizeof bits);
    keys_[i] = (bits & 0x80000000U) != 0U ? ~bits : bits | 0x80000000U;
    order[i] = static_cast<std::uint32_t>(i);
  }
  // Stable, so equal depths keep store order.
  radix_sort(keys_, order, 32, sort_keys_, sort_order_);
}

Status ParticleSystem::step(float dt) {
  if (!(dt > 0.0F) || !std::isfinite(dt)) return fail("dt: expected a time step > 0, found " + to_text(dt));
  events_.clear();
  // Emission: the rate's share of this step (fractions carried over), and the bursts due in it.
  for (std::size_t k = 0; k < desc_.emitters.size(); ++k) {
    const Emitter& e = desc_.emitters[k];
    carry_[k] += static_cast<double>(e.rate) * dt;
    const int n = static_cast<int>(std::floor(carry_[k]));
    carry_[k] -= n;
    int burst = 0;
    for (const Burst& b : e.bursts) {
      if (b.time >= time_ && b.time < time_ + dt) burst += b.count;
    }
    emit(k, n + burst);
  }
  expired_.clear();
  if (fused_path()) {
    if (auto ok = fused_pass(dt); !ok) return ok;
  } else {
    // Particles coupled by springs collide at every substep: a cloth must not sink into a ball
    // between collision tests, or its neighbours end up on both sides of it. Free particles collide
    // once per step.
    const int rounds = coupled_path_ ? desc_.substeps : 1;
    const float h = dt / static_cast<float>(rounds);
    for (int k = 0; k < rounds; ++k) {
      if (previous_column_ >= 0) {
        for (int c = 0; c < 3; ++c) {
          const auto from = store_.column(static_cast<Column>(static_cast<int>(Column::PositionX) + c));
          std::copy(from.begin(), from.end(), store_.column(static_cast<std::size_t>(previous_column_ + c)).begin());
        }
      }
      if (coupled_path_) {
        coupled_.step(store_, desc_.forces, network_, desc_.user_forces, desc_.integrator, h, 1, time_ + static_cast<double>(h) * k);
      } else {
        integrate(store_, desc_.forces, desc_.integrator, dt, desc_.substeps, tasks_.get(), time_);
      }
      collide();
    }
    // The health check, ageing and the expired: the fused pass's own loops, over the whole store.
    const std::size_t n = store_.size();
    const Kinematics k = store_.kinematics();
    int bad = 0;
    health_and_age(k.px, k.py, k.pz, k.vx, k.vy, k.vz, store_.column(Column::Age).data(), desc_.max_speed * desc_.max_speed, dt, n, bad);
    if (bad != 0) return blow_up(dt);
    const std::uint32_t found =
        find_expired(store_.column(Column::Age).data(), store_.column(Column::Lifetime).data(), 0, n, expired_scratch_.data());
    expired_.assign(expired_scratch_.begin(), expired_scratch_.begin() + found);  // within the reserved capacity
  }
  if (!expired_.empty()) remove_expired();
  // Sub-emitters: the events of this step (births, collisions, deaths) emit now, at age 0. Births
  // they cause are emitted too, for a few generations (a birth chain ends at the capacity anyway).
  for (std::size_t done = 0, generation = 0; done < events_.size() && generation < 4; ++generation) {
    const std::size_t end = events_.size();
    for (; done < end; ++done) {
      const Event ev = events_[done];
      const SubEmitter& sub = subs_[ev.sub];
      const std::size_t pick = sub.emitters.size() == 1 ? 0 : rng_.bounded(static_cast<std::uint32_t>(sub.emitters.size()));
      emit(static_cast<std::size_t>(sub.emitters[pick]), sub.count, &ev.position, &ev.velocity, sub.inherit_velocity);
    }
  }
  apply_over_life(dt);
  time_ += dt;
  ++steps_;
  return {};
}

}  // namespace kinema::particles

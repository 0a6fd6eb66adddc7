// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/particles/system.h"

#include <array>
#include <cmath>
#include <numbers>

#include "kinema/core/format.h"

namespace kinema::particles {
namespace {

constexpr std::array<const char*, 6> kShapes = {"point", "line", "box", "sphere", "sphereSurface", "disc"};

bool finite(const Vec3f& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
float length(const Vec3f& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }
Vec3f normalized(const Vec3f& v) {
  const float l = length(v);
  return l > 0.0F ? Vec3f{v.x / l, v.y / l, v.z / l} : Vec3f{0.0F, 1.0F, 0.0F};
}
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
  if (!(desc.max_speed > 0.0F)) return fail("maxSpeed: expected > 0");
  const Forces& f = desc.forces;
  if (!finite(f.gravity) || !finite(f.force) || !finite(f.wind)) return fail("forces: not finite numbers");
  if (!(f.linear_drag >= 0.0F) || !(f.quadratic_drag >= 0.0F)) return fail("forces: drag must be >= 0");
  for (std::size_t i = 0; i < desc.emitters.size(); ++i) {
    const Emitter& e = desc.emitters[i];
    const std::string at = "emitters[" + std::to_string(i) + "]";
    if (!finite(e.position) || !finite(e.extent) || !finite(e.direction) || !finite(e.color)) {
      return fail(at + ": position, extent, direction and colour must be finite");
    }
    if (!(e.rate >= 0.0F) || !std::isfinite(e.rate)) return fail(at + ".rate: expected particles per second >= 0, found " + to_text(e.rate));
    if (!(e.spread >= 0.0F && e.spread <= std::numbers::pi_v<float>)) return fail(at + ".spread: expected 0 to pi radians, found " + to_text(e.spread));
    for (auto [r, name, positive] : {std::tuple{&e.speed, "speed", false}, {&e.lifetime, "lifetime", true},
                                     {&e.mass, "mass", true}, {&e.size, "size", false}, {&e.alpha, "alpha", false}}) {
      if (auto ok = check_range(*r, at + "." + name, positive); !ok) return tl::unexpected(ok.error());
    }
    for (std::size_t b = 0; b < e.bursts.size(); ++b) {
      if (!std::isfinite(e.bursts[b].time) || e.bursts[b].count < 0 || e.bursts[b].count > 100'000'000) {
        return fail(at + ".bursts[" + std::to_string(b) + "]: expected a finite time and a count from 0 to 1e8");
      }
    }
  }
  for (std::size_t i = 0; i < desc.planes.size(); ++i) {
    const PlaneCollider& p = desc.planes[i];
    const std::string at = "planes[" + std::to_string(i) + "]";
    if (!finite(p.normal) || !(length(p.normal) > 0.0F)) return fail(at + ".normal: expected a non-zero finite vector");
    if (!(p.restitution >= 0.0F && p.restitution <= 1.0F)) return fail(at + ".restitution: expected 0 to 1, found " + to_text(p.restitution));
    if (!(p.friction >= 0.0F && p.friction <= 1.0F)) return fail(at + ".friction: expected 0 to 1, found " + to_text(p.friction));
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
  return {};
}

Result<ParticleSystem> ParticleSystem::create(SystemDesc desc) {
  if (auto ok = validate(desc); !ok) return tl::unexpected(ok.error());
  auto store = ParticleStore::create(desc.capacity);
  if (!store) return tl::unexpected(store.error());
  ParticleSystem s;
  if (!desc.over_life.color.keys.empty()) s.color_over_life_ = anim::Track::build(desc.over_life.color).value();
  if (!desc.over_life.alpha.keys.empty()) s.alpha_over_life_ = anim::Track::build(desc.over_life.alpha).value();
  if (!desc.over_life.size.keys.empty()) {
    s.size_over_life_ = anim::Track::build(desc.over_life.size).value();
    s.birth_size_column_ = static_cast<int>(store->add_column("birth_size").value());
  }
  s.store_ = std::move(*store);
  s.rng_ = Pcg32(desc.seed);
  s.carry_.assign(desc.emitters.size(), 0.0);
  s.desc_ = std::move(desc);
  return s;
}

void ParticleSystem::emit(const Emitter& e, int count) {
  const auto [first, n] = store_.spawn(static_cast<std::size_t>(std::max(0, count)));
  const auto draw = [&](const Range& r) { return r.mean + r.variance * static_cast<float>(rng_.uniform(-1.0, 1.0)); };
  const Vec3f dir = normalized(e.direction);
  Vec3f u, v;
  basis(dir, u, v);
  float* px = store_.column(Column::PositionX).data();
  float* py = store_.column(Column::PositionY).data();
  float* pz = store_.column(Column::PositionZ).data();
  float* vx = store_.column(Column::VelocityX).data();
  float* vy = store_.column(Column::VelocityY).data();
  float* vz = store_.column(Column::VelocityZ).data();
  for (std::size_t i = first; i < first + n; ++i) {
    Vec3f p = e.position;
    const auto r01 = [&] { return static_cast<float>(rng_.uniform()); };
    switch (e.shape) {
      case EmitterShape::Point: break;
      case EmitterShape::Line: {
        const float s = r01();
        p = {p.x + e.extent.x * s, p.y + e.extent.y * s, p.z + e.extent.z * s};
        break;
      }
      case EmitterShape::Box:
        p = {p.x + e.extent.x * (2 * r01() - 1), p.y + e.extent.y * (2 * r01() - 1), p.z + e.extent.z * (2 * r01() - 1)};
        break;
      case EmitterShape::Sphere:
      case EmitterShape::SphereSurface: {
        // A uniform direction (Marsaglia's method by z and angle), and a radius with density r^2.
        const float z = 2 * r01() - 1, phi = 2 * std::numbers::pi_v<float> * r01();
        const float s = std::sqrt(std::max(0.0F, 1 - z * z));
        const float radius = e.shape == EmitterShape::Sphere ? e.extent.x * std::cbrt(r01()) : e.extent.x;
        p = {p.x + radius * s * std::cos(phi), p.y + radius * s * std::sin(phi), p.z + radius * z};
        break;
      }
      case EmitterShape::Disc: {
        const float radius = e.extent.x * std::sqrt(r01()), phi = 2 * std::numbers::pi_v<float> * r01();
        const float a = radius * std::cos(phi), b = radius * std::sin(phi);
        p = {p.x + a * u.x + b * v.x, p.y + a * u.y + b * v.y, p.z + a * u.z + b * v.z};
        break;
      }
    }
    // A direction uniform over the spherical cap of half-angle spread around dir.
    const float cos_max = std::cos(e.spread);
    const float cz = 1 - r01() * (1 - cos_max), phi = 2 * std::numbers::pi_v<float> * r01();
    const float sz = std::sqrt(std::max(0.0F, 1 - cz * cz));
    const float cx = sz * std::cos(phi), cy = sz * std::sin(phi);
    const Vec3f d{dir.x * cz + u.x * cx + v.x * cy, dir.y * cz + u.y * cx + v.y * cy, dir.z * cz + u.z * cx + v.z * cy};
    const float speed = draw(e.speed);
    px[i] = p.x;
    py[i] = p.y;
    pz[i] = p.z;
    vx[i] = d.x * speed;
    vy[i] = d.y * speed;
    vz[i] = d.z * speed;
    store_.column(Column::Lifetime)[i] = std::max(0.0F, draw(e.lifetime));
    store_.column(Column::Mass)[i] = std::max(1e-6F, draw(e.mass));
    store_.column(Column::Size)[i] = std::max(0.0F, draw(e.size));
    if (birth_size_column_ >= 0) store_.column(static_cast<std::size_t>(birth_size_column_))[i] = store_.column(Column::Size)[i];
    store_.column(Column::ColorR)[i] = e.color.x;
    store_.column(Column::ColorG)[i] = e.color.y;
    store_.column(Column::ColorB)[i] = e.color.z;
    store_.column(Column::ColorA)[i] = std::clamp(draw(e.alpha), 0.0F, 1.0F);
  }
}

void ParticleSystem::apply_over_life() {
  if (!color_over_life_ && !alpha_over_life_ && !size_over_life_) return;
  const float* age = store_.column(Column::Age).data();
  const float* life = store_.column(Column::Lifetime).data();
  float* r = store_.column(Column::ColorR).data();
  float* g = store_.column(Column::ColorG).data();
  float* b = store_.column(Column::ColorB).data();
  float* a = store_.column(Column::ColorA).data();
  float* size = store_.column(Column::Size).data();
  const float* birth = birth_size_column_ >= 0 ? store_.column(static_cast<std::size_t>(birth_size_column_)).data() : nullptr;
  anim::TrackCursor cc, ca, cs;
  float v[3];
  for (std::size_t i = 0; i < store_.size(); ++i) {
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
  }
}

void ParticleSystem::collide() {
  for (const PlaneCollider& plane : desc_.planes) {
    const Vec3f n = normalized(plane.normal);
    float* px = store_.column(Column::PositionX).data();
    float* py = store_.column(Column::PositionY).data();
    float* pz = store_.column(Column::PositionZ).data();
    float* vx = store_.column(Column::VelocityX).data();
    float* vy = store_.column(Column::VelocityY).data();
    float* vz = store_.column(Column::VelocityZ).data();
    for (std::size_t i = 0; i < store_.size();) {
      const float depth = plane.offset - (n.x * px[i] + n.y * py[i] + n.z * pz[i]);
      if (depth <= 0.0F) {
        ++i;
        continue;
      }
      if (plane.response == PlaneCollider::Response::Kill) {
        store_.kill(i);
        continue;
      }
      // Back onto the plane; the normal velocity reflected (bounce) or removed (stick).
      px[i] += n.x * depth;
      py[i] += n.y * depth;
      pz[i] += n.z * depth;
      const float vn = n.x * vx[i] + n.y * vy[i] + n.z * vz[i];
      if (plane.response == PlaneCollider::Response::Stick) {
        vx[i] = vy[i] = vz[i] = 0.0F;
      } else if (vn < 0.0F) {
        const float tx = vx[i] - vn * n.x, ty = vy[i] - vn * n.y, tz = vz[i] - vn * n.z;
        const float keep = 1.0F - plane.friction;
        const float out = -plane.restitution * vn;
        vx[i] = tx * keep + out * n.x;
        vy[i] = ty * keep + out * n.y;
        vz[i] = tz * keep + out * n.z;
      }
      ++i;
    }
  }
}

Status ParticleSystem::step(float dt) {
  if (!(dt > 0.0F) || !std::isfinite(dt)) return fail("dt: expected a time step > 0, found " + to_text(dt));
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
    emit(e, n + burst);
  }
  integrate(store_, desc_.forces, desc_.integrator, dt, desc_.substeps);
  collide();
  // Health: a NaN or a runaway speed stops the run with a message instead of writing garbage.
  const float* px = store_.column(Column::PositionX).data();
  const float* py = store_.column(Column::PositionY).data();
  const float* pz = store_.column(Column::PositionZ).data();
  const float* vx = store_.column(Column::VelocityX).data();
  const float* vy = store_.column(Column::VelocityY).data();
  const float* vz = store_.column(Column::VelocityZ).data();
  const float limit2 = desc_.max_speed * desc_.max_speed;
  for (std::size_t i = 0; i < store_.size(); ++i) {
    const float s2 = vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i];
    if (!(s2 <= limit2) || !std::isfinite(px[i] + py[i] + pz[i])) {
      return fail("step " + std::to_string(steps_ + 1) + " (t = " + to_text(time_ + dt) + " s): particle " + std::to_string(i) +
                  " blew up (speed " + to_text(std::sqrt(s2)) + " m/s, position " + to_text(px[i]) + ", " + to_text(py[i]) +
                  ", " + to_text(pz[i]) + "); try a smaller dt or more substeps");
    }
  }
  store_.kill_expired();
  apply_over_life();
  time_ += dt;
  ++steps_;
  return {};
}

}  // namespace kinema::particles

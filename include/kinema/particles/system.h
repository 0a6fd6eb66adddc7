// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// A particle system as a world: a store, emitters, forces, an integrator and colliders, advanced by
// step(dt). Every random initial attribute is a mean plus a uniform variance (Reeves 1983, "Particle
// Systems: A Technique for Modeling a Class of Fuzzy Objects"), drawn from a seeded PCG32, so a run
// repeats exactly.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/anim/track.h"
#include "kinema/core/random.h"
#include "kinema/core/result.h"
#include "kinema/particles/integrate.h"
#include "kinema/particles/store.h"

namespace kinema::particles {

/// A random attribute: mean + variance * r with r uniform in [-1, 1] (Reeves 1983).
struct Range {
  float mean = 0.0F;
  float variance = 0.0F;
};

/// Where new particles appear.
enum class EmitterShape : std::uint8_t {
  Point,          ///< At the emitter's position.
  Line,           ///< On the segment from position to position + extent.
  Box,            ///< In the box of half-sizes extent around the position.
  Sphere,         ///< In the ball of radius extent.x.
  SphereSurface,  ///< On the sphere of radius extent.x.
  Disc,           ///< In the disc of radius extent.x, perpendicular to the direction.
};

const char* to_string(EmitterShape s) noexcept;
std::optional<EmitterShape> emitter_shape_from_string(std::string_view name) noexcept;

/// A number of particles born at one time.
struct Burst {
  float time = 0.0F;  ///< Seconds from the start.
  int count = 0;
};

/// A source of particles and their initial attributes.
struct Emitter {
  EmitterShape shape = EmitterShape::Point;
  Vec3f position{0.0F, 0.0F, 0.0F};
  Vec3f extent{0.0F, 0.0F, 0.0F};          ///< Size of the shape (see EmitterShape).
  Vec3f direction{0.0F, 1.0F, 0.0F};       ///< Mean direction of the initial velocity (normalised on use).
  float spread = 0.0F;                     ///< Half-angle of the cone of directions, radians.
  float rate = 0.0F;                       ///< Particles per second, emitted evenly.
  std::vector<Burst> bursts;
  Range speed{1.0F, 0.0F};                 ///< m/s along the drawn direction.
  Range lifetime{2.0F, 0.0F};              ///< Seconds.
  Range mass{1.0F, 0.0F};                  ///< kg; drawn values are kept above 1e-6.
  Range size{0.05F, 0.0F};                 ///< m.
  Vec3f color{1.0F, 1.0F, 1.0F};           ///< Linear RGB.
  Range alpha{1.0F, 0.0F};
};

/// An infinite plane the particles cannot pass: the points x with normal . x >= offset stay in.
struct PlaneCollider {
  enum class Response : std::uint8_t { Bounce, Stick, Kill };
  Vec3f normal{0.0F, 1.0F, 0.0F};  ///< Normalised on use.
  float offset = 0.0F;             ///< m along the normal.
  float restitution = 0.5F;        ///< Normal speed kept after a bounce, [0, 1].
  float friction = 0.0F;           ///< Tangential speed lost at a bounce, [0, 1].
  Response response = Response::Bounce;
};

/// Attributes over a particle's life, as key-frame tracks of the anim module over its normalised age
/// u = age / lifetime in [0, 1] (so any interpolation and easing of the anim module applies). Each is
/// optional (empty: unchanged).
struct OverLife {
  anim::RawTrack color;  ///< Color3: the particle's colour (linear RGB).
  anim::RawTrack alpha;  ///< Alpha: the particle's alpha.
  anim::RawTrack size;   ///< Float: a multiplier of the size the particle was born with.
};

/// What a system is made of; validated by ParticleSystem::create.
struct SystemDesc {
  std::size_t capacity = 10000;
  std::vector<Emitter> emitters;
  Forces forces;
  Integrator integrator = Integrator::SemiImplicitEuler;
  int substeps = 1;
  std::vector<PlaneCollider> planes;
  OverLife over_life;
  std::uint64_t seed = 1;
  float max_speed = 1.0e4F;  ///< m/s: a faster particle is a blow-up, and the step fails.
};

class ParticleSystem {
 public:
  /// The largest capacity: 2^26 particles (about 4 GB of columns).
  static constexpr std::size_t kMaxCapacity = std::size_t{1} << 26;

  /// Checks a description without allocating anything; errors name the field.
  static Status validate(const SystemDesc& desc);
  /// Checks the description and makes the store.
  static Result<ParticleSystem> create(SystemDesc desc);

  /// Emits, moves, collides and ages every particle by dt seconds, then removes the expired. Fails,
  /// naming the step and the particle, when a position or velocity is not finite or too fast; the
  /// store then holds the state before the failing step's integration.
  Status step(float dt);

  [[nodiscard]] const ParticleStore& store() const noexcept { return store_; }
  [[nodiscard]] ParticleStore& store() noexcept { return store_; }
  [[nodiscard]] double time() const noexcept { return time_; }
  [[nodiscard]] std::uint64_t steps() const noexcept { return steps_; }
  [[nodiscard]] const SystemDesc& desc() const noexcept { return desc_; }

  ParticleSystem() = default;

 private:
  void emit(const Emitter& e, int count);
  void collide();
  void apply_over_life();

  SystemDesc desc_;
  ParticleStore store_;
  Pcg32 rng_{1};
  std::vector<double> carry_;  // per emitter: fractional particles owed by its rate
  std::optional<anim::Track> color_over_life_, alpha_over_life_, size_over_life_;
  int birth_size_column_ = -1;  // the size drawn at birth, when a size curve scales it
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
};

}  // namespace kinema::particles

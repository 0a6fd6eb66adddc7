// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// A particle system as a world: a store, emitters, forces, an integrator and colliders, advanced by
// step(dt). Every random initial attribute is a mean plus a uniform variance (Reeves 1983, "Particle
// Systems: A Technique for Modeling a Class of Fuzzy Objects"), drawn from a seeded PCG32, so a run
// repeats exactly.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/anim/track.h"
#include "kinema/core/random.h"
#include "kinema/core/result.h"
#include "kinema/core/task.h"
#include "kinema/core/triangle_mesh.h"
#include "kinema/particles/integrate.h"
#include "kinema/particles/springs.h"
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
  Cone,           ///< At the apex (position), directions within spread of the axis: a point with a spread;
                  ///< with extent.x > 0 the base disc of that radius (a truncated cone, Unity's "Cone").
  Mesh,           ///< On the surface of a triangle mesh, uniform by area (Emitter::mesh).
};

const char* to_string(EmitterShape s) noexcept;
std::optional<EmitterShape> emitter_shape_from_string(std::string_view name) noexcept;

/// A number of particles born at one time.
struct Burst {
  float time = 0.0F;  ///< Seconds from the start.
  int count = 0;
};

/// When a sub-emitter fires: a particle's birth, its death by age, or its bounce off a collider.
enum class SubEmitterEvent : std::uint8_t { Birth, Death, Collision };

/// Particles born where another particle is born, dies or collides (fireworks, splashes, trails):
/// `count` particles of one of `emitters` (chosen at random per event), placed at the particle and
/// given the emitter's velocity plus inherit_velocity times the particle's velocity.
struct SubEmitter {
  SubEmitterEvent event = SubEmitterEvent::Death;
  std::vector<int> emitters;     ///< Indices into SystemDesc::emitters (usually ones with no rate of their own).
  int count = 10;                ///< Particles per event, 0 to 1e6.
  float inherit_velocity = 0.0F; ///< 0 to 1.
};

/// A source of particles and their initial attributes.
struct Emitter {
  EmitterShape shape = EmitterShape::Point;
  Vec3f position{0.0F, 0.0F, 0.0F};
  Vec3f extent{0.0F, 0.0F, 0.0F};          ///< Size of the shape (see EmitterShape).
  Vec3f direction{0.0F, 1.0F, 0.0F};       ///< Mean direction of the initial velocity (normalised on use).
  float spread = 0.0F;                     ///< Half-angle of the cone of directions, radians.
  bool along_normal = false;               ///< Mesh and sphere surfaces: the direction is the surface normal.
  float rate = 0.0F;                       ///< Particles per second, emitted evenly.
  std::vector<Burst> bursts;
  Range speed{1.0F, 0.0F};                 ///< m/s along the drawn direction.
  Vec3f initial_force{0.0F, 0.0F, 0.0F};   ///< N, applied at birth for initial_force_time: v += F t / m.
  float initial_force_time = 0.1F;         ///< s.
  Range lifetime{2.0F, 0.0F};              ///< Seconds.
  Range mass{1.0F, 0.0F};                  ///< kg; drawn values are kept above 1e-6.
  Range size{0.05F, 0.0F};                 ///< m.
  Range rotation{0.0F, 0.0F};              ///< Radians, the sprite's angle at birth.
  Range spin{0.0F, 0.0F};                  ///< Radians per second.
  Vec3f color{1.0F, 1.0F, 1.0F};           ///< Linear RGB.
  Range alpha{1.0F, 0.0F};
  std::shared_ptr<const TriangleMesh> mesh;  ///< The surface of a Mesh emitter.
  std::vector<SubEmitter> sub_emitters;
};

/// A solid the particles cannot pass. Planes keep particles on the side normal . x >= offset; spheres
/// and boxes keep them outside (or, with inside = true, inside: a container); meshes are thin two-sided
/// surfaces. Every shape but the plane is tested along each particle's path over the step (swept), so
/// a fast particle does not tunnel through thin geometry. A hit puts the particle at the contact point
/// (1e-4 m off the surface) and reflects its normal velocity by restitution and its tangential
/// velocity by (1 - friction); stick stops it; kill removes it.
struct Collider {
  enum class Shape : std::uint8_t { Plane, Sphere, Box, Mesh };
  enum class Response : std::uint8_t { Bounce, Stick, Kill };
  Shape shape = Shape::Plane;
  Response response = Response::Bounce;
  float restitution = 0.5F;          ///< Normal speed kept after a bounce, [0, 1].
  float friction = 0.0F;             ///< Tangential speed lost at a bounce, [0, 1].
  Vec3f normal{0.0F, 1.0F, 0.0F};    ///< Plane: normalised on use.
  float offset = 0.0F;               ///< Plane: m along the normal.
  Vec3f center{0.0F, 0.0F, 0.0F};    ///< Sphere and box, m.
  float radius = 1.0F;               ///< Sphere, m.
  Vec3f half_extent{1.0F, 1.0F, 1.0F};  ///< Box (axis-aligned), m.
  bool inside = false;               ///< Sphere and box: keep particles inside instead of outside.
  std::shared_ptr<const TriangleMesh> mesh;  ///< Mesh, in world space.
};

/// A sprite sheet: the texture is columns x rows tiles read left to right, top to bottom; a particle
/// shows frame floor(u frames cycles) mod frames at normalised age u (the Frame column).
struct SpriteSheet {
  int columns = 1, rows = 1;
  int frames = 0;      ///< 0: no sheet; at most columns x rows.
  float cycles = 1.0F; ///< Times the animation plays over a life, > 0.
};

/// Attributes over a particle's life, as key-frame tracks of the anim module over its normalised age
/// u = age / lifetime in [0, 1] (so any interpolation and easing of the anim module applies). Each is
/// optional (empty: unchanged).
struct OverLife {
  anim::RawTrack color;  ///< Color3: the particle's colour (linear RGB).
  anim::RawTrack alpha;  ///< Alpha: the particle's alpha.
  anim::RawTrack size;   ///< Float: a multiplier of the size the particle was born with.
  anim::RawTrack speed;  ///< Float: a multiplier of the speed: velocity scales by c(u') / c(u) each step.
  anim::RawTrack spin;   ///< Float: a multiplier of the spin the particle was born with.
};

/// What a system is made of; validated by ParticleSystem::create.
struct SystemDesc {
  std::size_t capacity = 10000;
  std::vector<Emitter> emitters;
  Forces forces;
  Integrator integrator = Integrator::SemiImplicitEuler;
  int substeps = 1;
  std::vector<Collider> colliders;
  std::vector<Rope> ropes;    ///< Their particles come first in the store and never die.
  std::vector<Cloth> cloths;
  std::vector<UserForce> user_forces;  ///< Called at every integrator stage (the library only, not JSON).
  OverLife over_life;
  SpriteSheet sprite_sheet;
  std::uint64_t seed = 1;
  int threads = 1;           ///< Threads step() uses, the caller's included (0: one per hardware thread), up to 256.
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
  /// store then holds the failing step's state (moved and aged, nothing removed), for inspection.
  Status step(float dt);

  [[nodiscard]] const ParticleStore& store() const noexcept { return store_; }
  [[nodiscard]] ParticleStore& store() noexcept { return store_; }
  [[nodiscard]] double time() const noexcept { return time_; }
  [[nodiscard]] std::uint64_t steps() const noexcept { return steps_; }
  [[nodiscard]] const SystemDesc& desc() const noexcept { return desc_; }
  [[nodiscard]] const SpringNetwork& springs() const noexcept { return network_; }
  /// The index of the Frame (sprite sheet), Spin or Emitter column, or -1 when the system has none.
  [[nodiscard]] int frame_column() const noexcept { return frame_column_; }
  [[nodiscard]] int emitter_column() const noexcept { return emitter_column_; }

  /// Indices of the live particles ordered back to front along the view direction from eye (for alpha
  /// blending), into `order` (resized; a radix sort over depth keys, no allocation once it is large enough).
  void depth_order(const Vec3f& eye, const Vec3f& forward, std::vector<std::uint32_t>& order);

  ParticleSystem() = default;

 private:
  struct Event {  // a sub-emitter's trigger, queued during a step and emitted after it
    std::uint32_t sub;  // index into subs_
    Vec3f position, velocity;
  };
  void emit(std::size_t emitter, int count, const Vec3f* at = nullptr, const Vec3f* parent_velocity = nullptr,
            float inherit = 0.0F);
  void collide();
  void apply_over_life(float dt);
  void queue(SubEmitterEvent event, std::size_t i);
  void remove_expired();
  [[nodiscard]] bool fused_path() const noexcept;
  Status fused_pass(float dt);
  Status blow_up(float dt) const;

  SystemDesc desc_;
  ParticleStore store_;
  Pcg32 rng_{1};
  std::vector<double> carry_;  // per emitter: fractional particles owed by its rate
  std::optional<anim::Track> color_over_life_, alpha_over_life_, size_over_life_, speed_over_life_, spin_over_life_;
  int birth_size_column_ = -1;   // the size drawn at birth, when a size curve scales it
  int spin_column_ = -1;         // rad/s drawn at birth
  int birth_spin_column_ = -1;   // when a spin curve scales it
  int speed_factor_column_ = -1; // the speed curve's value at the last step
  int frame_column_ = -1;
  int emitter_column_ = -1;      // which emitter made the particle (sub-emitters need it)
  std::vector<std::optional<SurfaceSampler>> samplers_;     // per emitter: Mesh shapes
  std::vector<std::optional<TriangleGrid>> grids_;          // per collider: Mesh shapes
  int previous_column_ = -1;     // positions before the step (3 columns from here), for swept tests
  SpringNetwork network_;
  CoupledIntegrator coupled_;
  bool coupled_path_ = false;
  std::unique_ptr<TaskSystem> tasks_;
  std::vector<SubEmitter> subs_;                     // all emitters' sub-emitters, flattened
  std::vector<std::vector<std::uint32_t>> subs_of_;  // per emitter: indices into subs_
  std::vector<Event> events_;
  std::vector<std::uint32_t> keys_, sort_keys_, sort_order_;  // depth sort scratch
  std::vector<std::uint32_t> expired_;      // indices of the particles that expired this step (capacity reserved)
  std::vector<std::uint32_t> expired_scratch_;  // capacity entries: each block's stretch of candidates
  std::vector<std::uint32_t> block_found_;  // per block of the fused pass: how many expired
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
};

}  // namespace kinema::particles

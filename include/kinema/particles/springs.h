// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Forces between particles: mass-spring ropes and cloths (structural, shear and bend springs with
// damping, after Provot 1995, "Deformation Constraints in a Mass-Spring Model to Describe Rigid Cloth
// Behavior"), and forces a user writes. These couple particles, so a system that has any is advanced
// by a whole-system integrator (every stage of RK4 or Verlet sees every particle's stage state).
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "kinema/core/result.h"
#include "kinema/particles/integrate.h"
#include "kinema/particles/store.h"

namespace kinema::particles {

/// A damped spring between particles a and b: the force on a is (stiffness (L - rest) + damping
/// (v_b - v_a) . d) d, with L the distance and d the unit vector from a to b; b gets the opposite.
struct Spring {
  std::uint32_t a = 0, b = 0;  ///< Store indices.
  float rest = 1.0F;           ///< Rest length, m.
  float stiffness = 100.0F;    ///< N/m.
  float damping = 0.0F;        ///< N s/m, along the spring.
};

/// A rope: segments + 1 particles on the line from start to end, joined by springs.
struct Rope {
  Vec3f start{0.0F, 2.0F, 0.0F};  ///< m.
  Vec3f end{2.0F, 2.0F, 0.0F};    ///< m.
  int segments = 20;              ///< 1 to 100000.
  float mass = 0.5F;              ///< kg, the whole rope (spread evenly over its particles).
  float stiffness = 2000.0F;      ///< N/m of each segment's spring.
  float damping = 0.5F;           ///< N s/m.
  float bend = 0.0F;              ///< N/m of springs that skip a particle (resist bending); 0: none.
  bool pin_start = true;          ///< The first particle stays where it is.
  bool pin_end = false;           ///< The last particle stays where it is.
  float size = 0.04F;             ///< m (sprite diameter).
  Vec3f color{0.9F, 0.75F, 0.5F}; ///< Linear RGB.
};

/// A cloth: a grid of columns x rows particles spanning origin + s u_edge + t v_edge (s, t in [0, 1]),
/// with structural springs to the four neighbours, shear springs on the diagonals and bend springs to
/// the second neighbours.
struct Cloth {
  enum class Pin : std::uint8_t { None, Corners, Edge };  ///< Edge: the whole t = 0 row.
  Vec3f origin{-1.0F, 2.0F, 0.0F};  ///< m.
  Vec3f u_edge{2.0F, 0.0F, 0.0F};   ///< m.
  Vec3f v_edge{0.0F, 0.0F, 2.0F};   ///< m.
  int columns = 20;                 ///< Particles along u_edge, 2 to 2000.
  int rows = 20;                    ///< Particles along v_edge, 2 to 2000.
  float mass = 1.0F;                ///< kg, the whole cloth.
  float structural = 2000.0F;       ///< N/m.
  float shear = 500.0F;             ///< N/m.
  float bend = 50.0F;               ///< N/m.
  float damping = 0.5F;             ///< N s/m on every spring.
  Pin pin = Pin::Corners;           ///< Corners: the two corners of the t = 0 row.
  float size = 0.04F;               ///< m.
  Vec3f color{0.8F, 0.3F, 0.3F};    ///< Linear RGB.
};

/// What a user force sees: the state of the n live particles at one integrator stage, and the
/// accelerations (m/s^2) it adds to.
struct ForceState {
  std::span<const float> px, py, pz, vx, vy, vz, mass;
  double time = 0.0;  ///< s, at this stage.
  std::span<float> ax, ay, az;
};
/// A force a user writes; called once per integrator stage. It must add to ax, ay, az only.
using UserForce = std::function<void(const ForceState&)>;

/// The springs and pinned particles of a system's ropes and cloths.
struct SpringNetwork {
  std::vector<Spring> springs;
  std::vector<std::uint32_t> pinned;  ///< Store indices of particles that do not move.
  std::size_t particles = 0;          ///< The ropes' and cloths' particles are store indices [0, particles).

  /// The particles (spawned into an empty store) and springs of the ropes and cloths, in order.
  static Result<SpringNetwork> build(std::span<const Rope> ropes, std::span<const Cloth> cloths, ParticleStore& store);
  /// How many particles the ropes and cloths need (checked against a capacity before building).
  static std::size_t particle_count(std::span<const Rope> ropes, std::span<const Cloth> cloths) noexcept;
};

/// Advances a store whose forces couple particles (springs, user forces) by dt in `substeps` steps from
/// time t, with any integrator (ageing is the system's). Holds its scratch columns (allocated once
/// for the capacity), so a step allocates nothing.
class CoupledIntegrator {
 public:
  explicit CoupledIntegrator(std::size_t capacity = 0);
  void step(ParticleStore& store, const Forces& forces, const SpringNetwork& network, std::span<const UserForce> user,
            Integrator integrator, float dt, int substeps, double t);

 private:
  void evaluate(const ParticleStore& store, const Forces& forces, const SpringNetwork& network, std::span<const UserForce> user,
                double t);
  std::vector<float> scratch_;  // 15 columns of capacity floats: x0, v0, sum x, sum v, a (3 each)
  std::size_t capacity_ = 0;
  float* column(int k) noexcept { return scratch_.data() + static_cast<std::size_t>(k) * capacity_; }
};

}  // namespace kinema::particles

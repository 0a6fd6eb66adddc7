// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// A fluid world: Smoothed Particle Hydrodynamics with static triangle-mesh boundaries.
//
// Particles of radius r sit at a rest spacing of 2r; the kernel's support is h = 4r by default, so
// a particle inside the fluid has about 30 neighbours. The boundaries are triangle meshes sampled
// with boundary particles (Akinci, Ihmsen, Akinci, Solenthaler and Teschner 2012, "Versatile rigid-
// fluid coupling for incompressible SPH"), whose volumes make the density and the pressure hold at a
// wall; every position update is also swept against the meshes, so no particle passes a wall, however
// thin, whatever the solver did.
//
// A step follows the lecture's order: build the spatial structure (and keep every column in its
// Z-curve order); for each particle find neighbours and compute density; for each particle compute
// forces and update velocity; for each particle find nearby triangles, resolve collisions and update
// position. The solvers, each named after its paper:
//   WcsphMuller2003   Mueller, Charypar and Gross 2003: density by poly6, p = k (rho - rho0), the
//                     pressure force -sum m_j (p_i + p_j) / (2 rho_j) grad W_spiky, viscosity
//                     mu sum m_j (v_j - v_i) / rho_j lap W_visc, gravity rho g.
//   WcsphBecker2007   Becker and Teschner 2007: the Tait equation p = B ((rho / rho0)^7 - 1) and the
//                     symmetric pressure force -sum m_j (p_i / rho_i^2 + p_j / rho_j^2) grad W.
//   DfsphBender2015   Bender and Koschier 2015, "Divergence-free smoothed particle hydrodynamics":
//                     a divergence solve on the velocities and a density solve to a target error
//                     (0.1% by default). The quality default.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "kinema/core/result.h"
#include "kinema/core/triangle_mesh.h"
#include "kinema/particles/store.h"
#include "kinema/sph/kernels.h"
#include "kinema/sph/neighbours.h"

namespace kinema {
class TaskSystem;
}

namespace kinema::sph {

enum class Solver : std::uint8_t { WcsphMuller2003, WcsphBecker2007, DfsphBender2015 };
/// How DFSPH solves its two pressure systems: conjugate gradients preconditioned by the DFSPH factor,
/// with an active set for the free surface and a two-sided divergence solve (the default: a column
/// comes to rest), or the Jacobi iteration of Bender and Koschier's paper and SPlisHSPlasH (one-sided;
/// a column at rest rocks every other step). See docs/sph.md.
enum class LinearSolver : std::uint8_t { ConjugateGradient, Jacobi };
/// "jacobi", "cg".
[[nodiscard]] std::string_view to_string(LinearSolver s) noexcept;
[[nodiscard]] bool linear_solver_from_string(std::string_view name, LinearSolver& s) noexcept;
/// "mueller2003", "becker2007", "dfsph".
[[nodiscard]] std::string_view to_string(Solver s) noexcept;
[[nodiscard]] bool solver_from_string(std::string_view name, Solver& s) noexcept;

/// Everything that describes a fluid but its particles and boundaries. SI units.
struct FluidDesc {
  float particle_radius = 0.01F;  ///< r, metres (rest spacing 2r); 1e-4 .. 1.
  float support_factor = 4.0F;    ///< h = support_factor r; 2.5 .. 8.
  float rest_density = 1000.0F;   ///< rho0, kg/m^3 (water).
  Solver solver = Solver::DfsphBender2015;
  /// The kernel for density and pressure (WcsphMuller2003 always uses its paper's kernels).
  KernelKind kernel = KernelKind::CubicSpline;
  NeighbourStructure structure = NeighbourStructure::HashedGrid;
  glm::vec3 gravity{0.0F, -9.81F, 0.0F};  ///< m/s^2.

  /// Kinematic viscosity nu, m^2/s, by the Laplacian of Monaghan 2005 (not WcsphMuller2003); >= 0.
  float viscosity = 1.0e-6F;
  /// Dynamic viscosity mu, Pa s, of WcsphMuller2003's viscosity force; >= 0.
  float mueller_viscosity = 0.5F;
  /// XSPH velocity smoothing (Monaghan 1989), 0 .. 1: each particle's velocity moves this fraction
  /// of the way to its neighbourhood's kernel-weighted mean every step.
  float xsph = 0.0F;
  /// Surface tension gamma of Akinci, Akinci and Teschner 2013 (cohesion plus curvature, both pairwise
  /// and symmetric, so momentum is kept), in their units: particle i accelerates by
  /// -gamma sum_j K_ij (m_j C(|x_ij|) x_ij / |x_ij| + n_i - n_j), K_ij = 2 rho0 / (rho_i + rho_j), n the
  /// surface normal h sum_j m_j / rho_j grad W_ij. 0 (none) .. 100; about 0.1-2 pulls water drops round at
  /// millimetre radii (the force grows as the particles shrink: Akinci's gamma is not the physical
  /// surface tension in N/m).
  float surface_tension = 0.0F;
  /// WcsphMuller2003's gas constant k (p = k (rho - rho0)), m^2/s^2; > 0.
  float mueller_stiffness = 1000.0F;
  /// WcsphBecker2007's stiffness B (p = B ((rho / rho0)^7 - 1)), Pa; > 0.
  float tait_stiffness = 50000.0F;

  /// DFSPH: the mean density error the density solve stops at (0.001 = 0.1%), and the mean rate of
  /// density change times dt the divergence solve stops at.
  float max_density_error = 0.001F;
  float max_divergence_error = 0.001F;
  int min_iterations = 2;
  int max_iterations = 100;
  bool divergence_solve = true;
  LinearSolver linear_solver = LinearSolver::ConjugateGradient;
  /// DFSPH: start each solve from the last step's stiffnesses (half of them, where compressing, for
  /// Jacobi as SPlisHSPlasH does; all of them for conjugate gradients); without it a tall column's
  /// pressure is rebuilt from zero every step.
  bool warm_start = true;

  /// The time step: the CFL condition dt = cfl 2r / v_max (and, for the weakly compressible
  /// solvers, cfl h / c with c the speed of sound), within [min_dt, max_dt] seconds.
  float cfl = 0.4F;
  float min_dt = 1.0e-5F;
  float max_dt = 0.005F;

  /// A particle faster than this (m/s), or with a coordinate that is not finite, stops the run.
  float max_speed = 200.0F;
  /// Threads for the parallel loops (1: the caller's only).
  int threads = 1;
  /// A task system to run the parallel loops on instead (not owned; it must outlive the fluid), for
  /// callers that keep one for many fluids: the studio's threaded wasm module, whose page thread
  /// must not join threads. `threads` is then ignored. Any thread count gives the same bits.
  TaskSystem* tasks = nullptr;
  /// At most this many fluid particles.
  std::uint32_t capacity = 1U << 20U;
};

/// How fluid meets a boundary mesh.
struct BoundaryDesc {
  /// True for a container (the fluid belongs inside the closed mesh, like a tank); false for an
  /// obstacle (the fluid belongs outside). Fluid placed on the wrong side at the start is removed.
  bool container = false;
  /// Only the swept collision, for normal velocity: 0 (the fluid stops at the wall) .. 1.
  float restitution = 0.0F;
  /// Fraction of the tangential velocity lost at a collision, 0 .. 1.
  float friction = 0.0F;
  /// The spacing of the boundary particles over the mesh in rest spacings (2r), 0.25 .. 2.
  float spacing = 1.0F;
  /// Kinematic viscosity between the fluid and this wall, m^2/s (no-slip, Monaghan's form against
  /// boundary particles at rest); 0: the wall is free-slip.
  float viscosity = 0.0F;
  /// Adhesion beta of Akinci 2013 (eq. 6): fluid within h of the wall is drawn towards its boundary
  /// particles, -beta sum_b rho0 V_b A(|x_ib|) x_ib / |x_ib|; 0 (none) .. 100.
  float adhesion = 0.0F;
};

/// What a step did, for the summary and the studio.
struct StepStats {
  double time = 0.0;                  ///< Simulated seconds so far.
  std::uint64_t steps = 0;            ///< Time steps so far.
  float dt = 0.0F;                    ///< The last time step, s.
  int pressure_iterations = 0;        ///< The last step's density-solve iterations (DFSPH).
  int divergence_iterations = 0;      ///< And divergence-solve iterations.
  float density_error = 0.0F;         ///< The last step's mean relative compression (rho - rho0) / rho0, >= 0.
  float max_speed = 0.0F;             ///< m/s.
  std::uint64_t neighbours = 0;       ///< Fluid-fluid pairs in the last step's lists.
  std::uint64_t collisions = 0;       ///< Swept collisions with the meshes so far.
};

/// The fluid world. Create it, add boundaries, add fluid, then step.
class Fluid {
 public:
  static Result<Fluid> create(const FluidDesc& desc);
  Fluid(Fluid&&) noexcept;
  Fluid& operator=(Fluid&&) noexcept;
  ~Fluid();

  /// Adds a boundary mesh (world space). Before any fluid is added.
  Status add_boundary(const TriangleMesh& mesh, const BoundaryDesc& desc = {});
  /// Fills the box [lo, hi] with particles on a cubic lattice of spacing 2r (the first a radius in
  /// from lo), at rest density, with the given velocity. Particles on the wrong side of a boundary
  /// are left out; returns how many were left out for that reason.
  Result<std::uint32_t> add_block(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& velocity = glm::vec3(0.0F));
  /// Adds one particle (at rest density).
  Status add_particle(const glm::vec3& position, const glm::vec3& velocity);

  /// Advances by `seconds` (> 0) in time steps of the CFL condition; the last one is shortened to
  /// land on the end exactly. Errors name the step and the particle that blew up (the state is then
  /// that of the failed step and should not be written out).
  Status advance(double seconds);
  /// One time step of the CFL condition's length (at most max_dt).
  Status step();

  /// The studio's mouse, for the next steps until cleared with strength and rate 0: particles within
  /// `radius` of `centre` accelerate away from it at up to `strength` m/s^2 (negative: towards it),
  /// and relax towards `velocity` at up to `rate` per second (the pointer dragging the water along);
  /// both fade linearly to nothing at the radius. Non-finite input clears it.
  void set_push(const glm::vec3& centre, float radius, float strength, const glm::vec3& velocity = glm::vec3(0.0F), float rate = 0.0F) noexcept;

  [[nodiscard]] std::uint32_t size() const noexcept;
  [[nodiscard]] const particles::ParticleStore& store() const noexcept;
  /// Columns of the live particles (valid until the next step): density kg/m^3, pressure Pa.
  [[nodiscard]] std::span<const float> density() const noexcept;
  [[nodiscard]] std::span<const float> pressure() const noexcept;
  /// The boundary particles (world space, metres) and their volumes (m^3).
  [[nodiscard]] std::span<const float> boundary_x() const noexcept;
  [[nodiscard]] std::span<const float> boundary_y() const noexcept;
  [[nodiscard]] std::span<const float> boundary_z() const noexcept;
  [[nodiscard]] std::span<const float> boundary_volume() const noexcept;
  [[nodiscard]] const FluidDesc& desc() const noexcept;
  [[nodiscard]] const StepStats& stats() const noexcept;
  /// The mass of one particle, kg: rho0 (2r)^3.
  [[nodiscard]] float particle_mass() const noexcept;
  [[nodiscard]] float support() const noexcept;
  /// The neighbour lists of the last step (fluid-fluid).
  [[nodiscard]] const NeighbourLists& neighbours() const noexcept;

  struct State;

 private:
  explicit Fluid(std::unique_ptr<State> s);
  std::unique_ptr<State> s_;
};

/// Samples a mesh's surface with points about `spacing` apart: each triangle on a barycentric
/// lattice fine enough for its longest edge, points shared by neighbouring triangles kept once.
std::vector<glm::vec3> sample_surface(const TriangleMesh& mesh, float spacing);

/// Whether a point is inside a closed mesh (parity of crossings along a ray; the ray's direction is
/// skewed so that it does not run along edges of axis-aligned meshes).
bool inside_mesh(const TriangleMesh& mesh, const glm::vec3& p);

/// A closed box mesh [lo, hi] (12 triangles, normals facing out); a container when used as one.
TriangleMesh box_mesh(const glm::vec3& lo, const glm::vec3& hi);

}  // namespace kinema::sph

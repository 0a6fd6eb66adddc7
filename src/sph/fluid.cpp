// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The fluid world and its three solvers. Densities are kept normalised (rho / rho0) inside the
// solvers, as in SPlisHSPlasH: every particle has the rest volume V = (2r)^3 and the mass rho0 V, a
// boundary particle b the volume V_b of Akinci 2012 (1 / sum_k W_bk over its boundary neighbours).
//
// Sums over neighbours run per particle and write only that particle's values, so the parallel
// loops need no atomics and give the same bits on any number of threads; reductions (errors,
// speeds) are summed per fixed chunk and then in chunk order, for the same reason.
#include "kinema/sph/fluid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_set>

#include "kinema/core/format.h"
#include "kinema/core/task.h"
#include "sph/pair_sums.h"
#include "sph/search_common.h"

namespace kinema::sph {

using particles::Column;
using particles::ParticleStore;

std::string_view to_string(Solver s) noexcept {
  switch (s) {
    case Solver::WcsphMuller2003: return "mueller2003";
    case Solver::WcsphBecker2007: return "becker2007";
    case Solver::DfsphBender2015: return "dfsph";
  }
  return "dfsph";
}

bool solver_from_string(std::string_view name, Solver& s) noexcept {
  if (name == "mueller2003" || name == "wcsph-mueller2003") {
    s = Solver::WcsphMuller2003;
  } else if (name == "becker2007" || name == "wcsph" || name == "tait") {
    s = Solver::WcsphBecker2007;
  } else if (name == "dfsph") {
    s = Solver::DfsphBender2015;
  } else {
    return false;
  }
  return true;
}

std::string_view to_string(LinearSolver s) noexcept { return s == LinearSolver::Jacobi ? "jacobi" : "cg"; }

bool linear_solver_from_string(std::string_view name, LinearSolver& s) noexcept {
  if (name == "jacobi") {
    s = LinearSolver::Jacobi;
  } else if (name == "cg") {
    s = LinearSolver::ConjugateGradient;
  } else {
    return false;
  }
  return true;
}

namespace {

constexpr std::size_t kGrain = 1024;  // particles per chunk of every parallel loop
// A particle at this fraction of rest density or more is in the bulk: the walls' hydrostatic share
// acts on it (below it, at the free surface or in spray, there is no column above it to hold up).
constexpr float kBulk = 0.99F;
// DFSPH's divergence solve works on particles with at least this many neighbours (fluid and boundary):
// inside the fluid or at a wall, not at the free surface (about 30 in the bulk at h = 4r).
constexpr std::uint32_t kFullNeighbourhood = 20;

struct BoundaryMesh {
  TriangleGrid grid;
  BoundaryDesc desc;
};

}  // namespace

namespace {
// Calls fn with the kernel object for a kind and support.
template <class Fn>
decltype(auto) with_kernel(KernelKind kind, Solver solver, float h, const Fn& fn) {
  if (solver == Solver::WcsphMuller2003 || kind == KernelKind::Mueller2003) return fn(Mueller2003Kernel(h));
  if (kind == KernelKind::WendlandQuinticC2) return fn(WendlandQuinticC2(h));
  return fn(CubicSpline(h));
}
}  // namespace

struct Fluid::State {
  FluidDesc d;
  float r = 0.0F, h = 0.0F, spacing = 0.0F, volume = 0.0F, mass = 0.0F;
  ParticleStore store;
  std::size_t c_density = 0, c_pressure = 0, c_stiffness = 0, c_div_stiffness = 0;
  std::unique_ptr<TaskSystem> own_tasks;
  TaskSystem* tasks = nullptr;
  HashedGrid sorter;                        // the Z-curve order, and the search when structure is the grid
  std::unique_ptr<NeighbourSearch> search;  // the k-d tree or the octree, when chosen
  NeighbourLists fluid_nb, boundary_nb;

  std::vector<float> bx, by, bz, bvol;
  std::vector<float> bnu;  // each boundary particle's wall viscosity, m^2/s
  float max_wall_viscosity = 0.0F;
  std::vector<float> badh;  // and its wall's adhesion (Akinci 2013)
  float max_adhesion = 0.0F;
  HashedGrid boundary_grid;
  bool boundary_ready = false;
  std::vector<BoundaryMesh> meshes;

  std::vector<float> ax, ay, az, factor, kappa, tx, ty, tz, gbx, gby, gbz, hbx, hby, hbz, cg_b, cg_r, cg_p, cg_q, cg_ax, snx, sny, snz;
  std::vector<std::uint8_t> active;
  std::vector<std::size_t> pair_start;  // DFSPH: where each particle's pairs begin in pgx, pgy, pgz
  std::vector<float> pgx, pgy, pgz;     // and each pair's kernel gradient, grad W_ij, by component
  std::vector<double> partial;  // per chunk
  struct Sums2Max {  // two sums and a maximum over a chunk
    double a = 0.0, b = 0.0, m = 0.0;
  };
  std::vector<Sums2Max> partial3;  // per chunk
  StepStats stats;
  glm::vec3 push_centre{0.0F};
  float push_radius = 0.0F, push_strength = 0.0F;
  glm::vec3 push_velocity{0.0F};  // the velocity the pushed particles are dragged towards, m/s
  float push_rate = 0.0F;         // and how fast, 1/s
  double step_left = std::numeric_limits<double>::infinity();  // advance()'s time left to its end, s

  TaskSystem* pool() const { return tasks; }
  [[nodiscard]] PointSet points() const {
    return {store.column(Column::PositionX).data(), store.column(Column::PositionY).data(),
            store.column(Column::PositionZ).data(), static_cast<std::uint32_t>(store.size())};
  }
  void resize_scratch(std::size_t n) {
    for (auto* v : {&ax, &ay, &az, &factor, &kappa, &tx, &ty, &tz, &gbx, &gby, &gbz, &hbx, &hby, &hbz, &cg_b, &cg_r, &cg_p, &cg_q, &cg_ax, &snx, &sny, &snz}) v->resize(n);
    active.resize(n);
  }
  template <class Fn>
  void each(const Fn& fn) {
    detail::for_chunks(pool(), store.size(), kGrain, fn);
  }
  // fn(begin, end) -> double over fixed chunks, combined in chunk order (the same bits on any
  // number of threads).
  template <class Fn, class Combine>
  double reduce(const Fn& fn, const Combine& combine) {
    const std::size_t n = store.size();
    partial.assign((n + kGrain - 1) / kGrain, 0.0);
    detail::for_chunks(pool(), n, kGrain, [&](std::size_t c, std::size_t b, std::size_t e) { partial[c] = fn(b, e); });
    double acc = 0.0;
    for (const double p : partial) acc = combine(acc, p);
    return acc;
  }
  template <class Fn>
  double sum(const Fn& fn) {
    return reduce(fn, [](double a, double b) { return a + b; });
  }
  template <class Fn>
  double max(const Fn& fn) {
    return reduce(fn, [](double a, double b) { return std::max(a, b); });
  }
  // Two sums and a maximum from one loop: fn(begin, end) -> Sums2Max, combined in chunk order.
  template <class Fn>
  Sums2Max sums2_max(const Fn& fn) {
    const std::size_t n = store.size();
    partial3.assign((n + kGrain - 1) / kGrain, Sums2Max{});
    detail::for_chunks(pool(), n, kGrain, [&](std::size_t c, std::size_t b, std::size_t e) { partial3[c] = fn(b, e); });
    Sums2Max acc;
    for (const Sums2Max& p : partial3) {
      acc.a += p.a;
      acc.b += p.b;
      acc.m = std::max(acc.m, p.m);
    }
    return acc;
  }

  Status prepare_boundary();
  Status find_neighbours();
  template <class K>
  Status run_step(const K& k);
  float time_step(float sound_speed);
  Status move_and_collide(float dt);
};

// ---------------------------------------------------------------------------------------------------
// Surfaces, boxes, inside tests

namespace {
// sample_surface, and the area each point stands for: its lattice cell, |e1 x e2| / (n1 n2).
void sample_surface(const TriangleMesh& mesh, float spacing, std::vector<glm::vec3>& out, std::vector<float>* areas) {
  std::unordered_set<std::uint64_t> seen;
  const double quantum = static_cast<double>(spacing) * 1.0e-3;
  const auto key = [&](const glm::vec3& p) {
    const auto q = [&](float v) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::llround(v / quantum)) & 0x1fffff); };
    return q(p.x) | (q(p.y) << 21U) | (q(p.z) << 42U);
  };
  for (const auto& t : mesh.triangles) {
    // The lattice spans the two edges at the corner opposite the longest edge (a rectangle's right
    // angle), each divided to at most `spacing`: the two halves of a rectangle then give one lattice.
    glm::vec3 v[3] = {mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]};
    int corner = 0;
    float longest = -1.0F;
    for (int k = 0; k < 3; ++k) {
      const float len = glm::length(v[(k + 2) % 3] - v[(k + 1) % 3]);  // the edge opposite corner k
      if (len > longest) {
        longest = len;
        corner = k;
      }
    }
    const glm::vec3 a = v[corner];
    const glm::vec3 e1 = v[(corner + 1) % 3] - a, e2 = v[(corner + 2) % 3] - a;
    const int n1 = std::max(1, static_cast<int>(std::ceil(glm::length(e1) / spacing - 1.0e-4F)));
    const int n2 = std::max(1, static_cast<int>(std::ceil(glm::length(e2) / spacing - 1.0e-4F)));
    const float cell = glm::length(glm::cross(e1, e2)) / static_cast<float>(n1 * n2);
    for (int i = 0; i <= n1; ++i) {
      for (int j = 0; j <= n2; ++j) {
        const float u = static_cast<float>(i) / static_cast<float>(n1), w = static_cast<float>(j) / static_cast<float>(n2);
        if (u + w > 1.0F + 1.0e-5F) break;
        const glm::vec3 p = a + u * e1 + w * e2;
        if (seen.insert(key(p)).second) {
          out.push_back(p);
          if (areas != nullptr) areas->push_back(cell);
        }
      }
    }
  }
}
}  // namespace

std::vector<glm::vec3> sample_surface(const TriangleMesh& mesh, float spacing) {
  std::vector<glm::vec3> out;
  sample_surface(mesh, spacing, out, nullptr);
  return out;
}

bool inside_mesh(const TriangleMesh& mesh, const glm::vec3& p) {
  const glm::vec3 dir = glm::normalize(glm::vec3(0.5773F, 0.5772F, 0.5776F) + glm::vec3(0.0123F, -0.0311F, 0.0071F));
  const glm::vec3 far = p + dir * 1.0e6F;
  int crossings = 0;
  for (const auto& t : mesh.triangles) {
    if (segment_triangle(p, far, mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]])) ++crossings;
  }
  return (crossings & 1) != 0;
}

TriangleMesh box_mesh(const glm::vec3& lo, const glm::vec3& hi) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k) m.positions.emplace_back((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
  // Two triangles per face, counter-clockwise seen from outside.
  const std::uint32_t faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : faces) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

// ---------------------------------------------------------------------------------------------------
// Creation

namespace {

// The mesh with every vertex moved by `offset` along the sum of the distinct unit normals of its
// triangles (outward for counter-clockwise triangles): exact for boxes, whose faces then still meet.
TriangleMesh inflate(const TriangleMesh& mesh, float offset) {
  std::vector<std::vector<glm::vec3>> normals(mesh.positions.size());
  for (const auto& t : mesh.triangles) {
    const glm::vec3 n = glm::cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]);
    const float len = glm::length(n);
    if (!(len > 0.0F)) continue;
    for (const std::uint32_t v : t) {
      bool seen = false;
      for (const glm::vec3& m : normals[v]) seen = seen || glm::dot(m, n / len) > 0.9999F;
      if (!seen) normals[v].push_back(n / len);
    }
  }
  TriangleMesh out = mesh;
  for (std::size_t v = 0; v < out.positions.size(); ++v) {
    glm::vec3 sum(0.0F);
    for (const glm::vec3& m : normals[v]) sum += m;
    out.positions[v] += offset * sum;
  }
  return out;
}

}  // namespace

Result<Fluid> Fluid::create(const FluidDesc& d) {
  const auto in = [](float v, float lo, float hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  if (!in(d.particle_radius, 1.0e-4F, 1.0F)) return fail("particleRadius: expected 1e-4 .. 1 m, found " + to_text(d.particle_radius));
  if (!in(d.support_factor, 2.5F, 8.0F)) return fail("supportFactor: expected 2.5 .. 8, found " + to_text(d.support_factor));
  if (!in(d.rest_density, 1.0F, 1.0e5F)) return fail("restDensity: expected 1 .. 1e5 kg/m^3, found " + to_text(d.rest_density));
  if (!in(d.viscosity, 0.0F, 10.0F)) return fail("viscosity: expected 0 .. 10 m^2/s, found " + to_text(d.viscosity));
  if (!in(d.mueller_viscosity, 0.0F, 1.0e4F)) return fail("muellerViscosity: expected 0 .. 1e4 Pa s, found " + to_text(d.mueller_viscosity));
  if (!in(d.xsph, 0.0F, 1.0F)) return fail("xsph: expected 0 .. 1, found " + to_text(d.xsph));
  if (!in(d.surface_tension, 0.0F, 100.0F)) return fail("surfaceTension: expected 0 .. 100, found " + to_text(d.surface_tension));
  if (!in(d.mueller_stiffness, 1.0e-3F, 1.0e8F)) return fail("muellerStiffness: expected > 0, found " + to_text(d.mueller_stiffness));
  if (!in(d.tait_stiffness, 1.0e-3F, 1.0e10F)) return fail("taitStiffness: expected > 0, found " + to_text(d.tait_stiffness));
  if (!in(d.max_density_error, 1.0e-6F, 0.5F)) return fail("maxDensityError: expected 1e-6 .. 0.5, found " + to_text(d.max_density_error));
  if (!in(d.max_divergence_error, 1.0e-6F, 0.5F)) return fail("maxDivergenceError: expected 1e-6 .. 0.5, found " + to_text(d.max_divergence_error));
  if (d.min_iterations < 0 || d.max_iterations < 1 || d.min_iterations > d.max_iterations) {
    return fail("iterations: expected 0 <= minIterations <= maxIterations, found " + std::to_string(d.min_iterations) + " and " +
                std::to_string(d.max_iterations));
  }
  if (!in(d.cfl, 0.01F, 1.0F)) return fail("cfl: expected 0.01 .. 1, found " + to_text(d.cfl));
  if (!in(d.min_dt, 1.0e-7F, 1.0F) || !in(d.max_dt, d.min_dt, 1.0F)) {
    return fail("timeStep: expected 1e-7 <= minDt <= maxDt <= 1 s, found " + to_text(d.min_dt) + " and " + to_text(d.max_dt));
  }
  if (!in(d.max_speed, 1.0e-3F, 1.0e6F)) return fail("maxSpeed: expected > 0 m/s, found " + to_text(d.max_speed));
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(d.gravity[a]) || std::abs(d.gravity[a]) > 1.0e4F) return fail("gravity: expected finite components within 1e4 m/s^2");
  }
  if (d.threads < 1 || d.threads > 256) return fail("threads: expected 1 .. 256, found " + std::to_string(d.threads));
  if (d.capacity < 1 || d.capacity > (1U << 26U)) return fail("capacity: expected 1 .. 2^26 particles, found " + std::to_string(d.capacity));

  auto s = std::make_unique<State>();
  s->d = d;
  s->r = d.particle_radius;
  s->spacing = 2.0F * s->r;
  s->h = d.support_factor * s->r;
  s->volume = s->spacing * s->spacing * s->spacing;
  s->mass = d.rest_density * s->volume;
  auto store = ParticleStore::create(d.capacity);
  if (!store) return tl::unexpected(store.error());
  s->store = std::move(*store);
  s->c_density = *s->store.add_column("density");
  s->c_pressure = *s->store.add_column("pressure");
  s->c_stiffness = *s->store.add_column("dfsph_stiffness");
  s->c_div_stiffness = *s->store.add_column("dfsph_divergence_stiffness");
  if (d.tasks != nullptr) {
    s->tasks = d.tasks;
  } else if (d.threads > 1) {
    s->own_tasks = std::make_unique<TaskSystem>(d.threads);
    s->tasks = s->own_tasks.get();
  }
  if (d.structure != NeighbourStructure::HashedGrid) s->search = make_neighbour_search(d.structure);
  return Fluid(std::move(s));
}

Fluid::Fluid(std::unique_ptr<State> s) : s_(std::move(s)) {}
Fluid::Fluid(Fluid&&) noexcept = default;
Fluid& Fluid::operator=(Fluid&&) noexcept = default;
Fluid::~Fluid() = default;

Status Fluid::add_boundary(const TriangleMesh& mesh, const BoundaryDesc& desc) {
  if (s_->store.size() != 0) return fail("boundaries must be added before the fluid");
  if (auto ok = mesh.validate(); !ok) return ok;
  if (mesh.triangles.empty()) return fail("a boundary mesh needs at least one triangle");
  const auto in = [](float v, float lo, float hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  if (!in(desc.restitution, 0.0F, 1.0F)) return fail("restitution: expected 0 .. 1, found " + to_text(desc.restitution));
  if (!in(desc.friction, 0.0F, 1.0F)) return fail("friction: expected 0 .. 1, found " + to_text(desc.friction));
  if (!in(desc.spacing, 0.25F, 2.0F)) return fail("spacing: expected 0.25 .. 2 rest spacings, found " + to_text(desc.spacing));
  if (!in(desc.viscosity, 0.0F, 10.0F)) return fail("viscosity: expected 0 .. 10 m^2/s, found " + to_text(desc.viscosity));
  if (!in(desc.adhesion, 0.0F, 100.0F)) return fail("adhesion: expected 0 .. 100, found " + to_text(desc.adhesion));
  const float spacing = desc.spacing * s_->spacing;
  if (mesh.area() / (static_cast<double>(spacing) * spacing) > 2.0e7) {
    return fail("the mesh's area (" + to_text(mesh.area()) + " m^2) needs over 2e7 boundary particles at this spacing");
  }
  // Cells of the kernel's support: a step moves a particle less than that, so its segment covers at
  // most 8 cells, and only cells near the walls list triangles (with the default cell, about two mean
  // edges, a tank's dozen large triangles all sit in the few cells every particle visits).
  auto grid = TriangleGrid::build(mesh, s_->h);
  if (!grid) return tl::unexpected(grid.error());
  // Boundary particles in layers behind the surface (outside a container, inside an obstacle), at
  // depths sb/2, 3 sb/2, ... for as far as the kernel reaches: the fluid's lattice continued into the
  // wall, so that a fluid particle at a wall has the neighbourhood it would have inside the fluid.
  // Each stands for its lattice cell's area times the layers' spacing: on the fluid's lattice,
  // exactly a fluid particle's volume (Akinci et al. estimate the volume from the neighbours' kernel
  // sum, 1 / sum_k W_bk, which suits one layer but undercounts where layers overlap at edges).
  std::vector<glm::vec3> points;
  std::vector<float> areas;
  for (float depth = 0.5F * spacing; depth < s_->h; depth += spacing) {
    points.clear();
    areas.clear();
    sample_surface(inflate(mesh, desc.container ? depth : -depth), spacing, points, &areas);
    for (std::size_t i = 0; i < points.size(); ++i) {
      s_->bx.push_back(points[i].x);
      s_->by.push_back(points[i].y);
      s_->bz.push_back(points[i].z);
      s_->bvol.push_back(areas[i] * spacing);
      s_->bnu.push_back(desc.viscosity);
      s_->badh.push_back(desc.adhesion);
    }
  }
  s_->max_wall_viscosity = std::max(s_->max_wall_viscosity, desc.viscosity);
  s_->max_adhesion = std::max(s_->max_adhesion, desc.adhesion);
  s_->meshes.push_back({std::move(*grid), desc});
  s_->boundary_ready = false;
  return {};
}


Status Fluid::State::prepare_boundary() {
  if (boundary_ready) return {};
  boundary_ready = true;
  const PointSet b{bx.data(), by.data(), bz.data(), static_cast<std::uint32_t>(bx.size())};
  if (auto ok = boundary_grid.build(b, h, pool()); !ok) return tl::unexpected(ok.error().within("boundary particles"));
  return {};
}

Result<std::uint32_t> Fluid::add_block(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& velocity) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(lo[a]) || !std::isfinite(hi[a]) || !(hi[a] > lo[a])) return fail("a fluid block needs finite corners with lo < hi");
    if (!std::isfinite(velocity[a])) return fail("a fluid block's velocity must be finite");
  }
  const float sp = s_->spacing;
  const glm::ivec3 n(static_cast<int>(std::floor((hi.x - lo.x) / sp + 1.0e-4F)), static_cast<int>(std::floor((hi.y - lo.y) / sp + 1.0e-4F)),
                     static_cast<int>(std::floor((hi.z - lo.z) / sp + 1.0e-4F)));
  const double count = static_cast<double>(std::max(n.x, 0)) * std::max(n.y, 0) * std::max(n.z, 0);
  if (count + static_cast<double>(s_->store.size()) > s_->store.capacity()) {
    return fail("the block holds " + to_text(count) + " particles; the fluid has room for " +
                std::to_string(s_->store.capacity() - s_->store.size()) + " more (capacity)");
  }
  std::uint32_t left_out = 0;
  for (int k = 0; k < n.z; ++k) {
    for (int j = 0; j < n.y; ++j) {
      for (int i = 0; i < n.x; ++i) {
        const glm::vec3 p = lo + glm::vec3(s_->r) + sp * glm::vec3(static_cast<float>(i), static_cast<float>(j), static_cast<float>(k));
        bool keep = true;
        for (const BoundaryMesh& m : s_->meshes) keep = keep && inside_mesh(m.grid.mesh(), p) == m.desc.container;
        if (!keep) {
          ++left_out;
          continue;
        }
        (void)add_particle(p, velocity);
      }
    }
  }
  return left_out;
}

Status Fluid::add_particle(const glm::vec3& position, const glm::vec3& velocity) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(position[a]) || !std::isfinite(velocity[a])) return fail("a particle's position and velocity must be finite");
  }
  const auto [first, count] = s_->store.spawn(1);
  if (count == 0) return fail("the fluid is full (capacity " + std::to_string(s_->store.capacity()) + ")");
  ParticleStore& st = s_->store;
  st.column(Column::PositionX)[first] = position.x;
  st.column(Column::PositionY)[first] = position.y;
  st.column(Column::PositionZ)[first] = position.z;
  st.column(Column::VelocityX)[first] = velocity.x;
  st.column(Column::VelocityY)[first] = velocity.y;
  st.column(Column::VelocityZ)[first] = velocity.z;
  st.column(Column::Mass)[first] = s_->mass;
  st.column(s_->c_density)[first] = s_->d.rest_density;
  return {};
}

// ---------------------------------------------------------------------------------------------------
// The step

Status Fluid::State::find_neighbours() {
  if (auto ok = sorter.build(points(), h, pool()); !ok) return ok;
  if (!sorter.was_sorted()) {
    // Every column in Z-curve order (the order stays valid until the next build); the grid then
    // finds them sorted.
    store.permute(sorter.z_order());
    if (auto ok = sorter.build(points(), h, pool()); !ok) return ok;
  }
  if (search) {
    if (auto ok = search->build(points(), h, pool()); !ok) return ok;
    search->find_all(fluid_nb, pool());
  } else {
    sorter.find_all(fluid_nb, pool());
  }
  if (!bx.empty()) boundary_grid.find(points(), boundary_nb, pool());
  return {};
}

float Fluid::State::time_step(float sound_speed) {
  const float* vx = store.column(Column::VelocityX).data();
  const float* vy = store.column(Column::VelocityY).data();
  const float* vz = store.column(Column::VelocityZ).data();
  // The velocities a step from now, at most.
  const float ahead = static_cast<float>(std::min(static_cast<double>(d.max_dt), step_left));
  const double vmax2 = max([&](std::size_t b, std::size_t e) {
    double m = 0.0;
    for (std::size_t i = b; i < e; ++i) {
      const float x = vx[i] + ax[i] * ahead, y = vy[i] + ay[i] * ahead, z = vz[i] + az[i] * ahead;
      m = std::max(m, static_cast<double>(x * x + y * y + z * z));
    }
    return m;
  });
  const float vmax = static_cast<float>(std::sqrt(vmax2));
  float free = d.max_dt;
  if (vmax > 0.0F) free = std::min(free, d.cfl * spacing / vmax);
  if (sound_speed > 0.0F) free = std::min(free, d.cfl * h / sound_speed);
  // The explicit viscosity's own limit, dt <= 0.125 l^2 / nu with the smoothing length l = h / 2.
  const float nu = std::max(d.solver == Solver::WcsphMuller2003 ? d.mueller_viscosity / d.rest_density : d.viscosity, max_wall_viscosity);
  if (nu > 0.0F) free = std::min(free, 0.125F * 0.25F * h * h / nu);
  float dt = std::max(free, d.min_dt);
  // Landing on advance()'s end exactly, and never by a sliver: a step much shorter than the CFL length
  // is a hazard for DFSPH, whose density solve corrects the whole density error within the step (a
  // velocity of error x h / dt: a 3 us step at a frame's end set a dam break's particles moving at
  // 150 m/s). Where a full step would leave less than half a step, what is left is taken in two
  // halves; so every step is at least half the CFL length (or the whole of a short advance()).
  if (std::isfinite(step_left)) {
    const auto left = static_cast<float>(step_left);
    if (dt >= left) {
      dt = left;
    } else if (left - dt < 0.5F * dt) {
      dt = 0.5F * left;
    }
  }
  return dt;
}

Status Fluid::State::move_and_collide(float dt) {
  float* px = store.column(Column::PositionX).data();
  float* py = store.column(Column::PositionY).data();
  float* pz = store.column(Column::PositionZ).data();
  float* vx = store.column(Column::VelocityX).data();
  float* vy = store.column(Column::VelocityY).data();
  float* vz = store.column(Column::VelocityZ).data();
  const float limit2 = d.max_speed * d.max_speed;
  const std::size_t n = store.size();
  const std::size_t chunks = (n + kGrain - 1) / kGrain;
  std::vector<std::uint32_t> bad(chunks, std::numeric_limits<std::uint32_t>::max());
  std::vector<float> fastest(chunks, 0.0F);  // per chunk: the largest |v|^2 after the move
  // The earliest crossing of p0 -> p1 with any mesh, and that mesh's description.
  const auto earliest = [&](const glm::vec3& p0, const glm::vec3& p1, const BoundaryDesc*& desc) {
    std::optional<TriangleGrid::Hit> best;
    for (const BoundaryMesh& m : meshes) {
      if (auto hit = m.grid.first_hit(p0, p1); hit && (!best || hit->t < best->t)) {
        best = hit;
        desc = &m.desc;
      }
    }
    return best;
  };
  const double hits = sum([&](std::size_t b, std::size_t e) {
    double collided = 0.0;
    for (std::size_t i = b; i < e; ++i) {
      const glm::vec3 p0(px[i], py[i], pz[i]);
      glm::vec3 v(vx[i], vy[i], vz[i]);
      glm::vec3 p1 = p0 + dt * v;
      const BoundaryDesc* desc = nullptr;
      if (const auto hit = earliest(p0, p1, desc)) {
        collided += 1.0;
        const float vn = glm::dot(v, hit->normal);
        if (vn < 0.0F) {
          const glm::vec3 tangential = v - vn * hit->normal;
          v = tangential * (1.0F - desc->friction) - desc->restitution * vn * hit->normal;
        }
        // Half a radius off the wall, on the side the particle came from: at the wall itself the
        // boundary particles coincide and their kernel gradients vanish. Where the way there crosses
        // another wall (a corner), the particle stays where it was.
        p1 = p0 + hit->t * (p1 - p0) + hit->normal * (0.5F * r);
        if (earliest(p0, p1, desc)) p1 = p0;
      }
      px[i] = p1.x;
      py[i] = p1.y;
      pz[i] = p1.z;
      vx[i] = v.x;
      vy[i] = v.y;
      vz[i] = v.z;
      const float s2 = glm::dot(v, v);
      fastest[b / kGrain] = std::max(fastest[b / kGrain], s2);
      if (!(s2 <= limit2) || !std::isfinite(p1.x) || !std::isfinite(p1.y) || !std::isfinite(p1.z)) {
        bad[b / kGrain] = std::min(bad[b / kGrain], static_cast<std::uint32_t>(i));
      }
    }
    return collided;
  });
  stats.collisions += static_cast<std::uint64_t>(hits);
  for (const std::uint32_t i : bad) {
    if (i == std::numeric_limits<std::uint32_t>::max()) continue;
    const float sp = std::sqrt(vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
    return fail("the fluid blew up at step " + std::to_string(stats.steps + 1) + " (t = " + to_text(stats.time) +
                " s): particle " + std::to_string(i) + " at (" + to_text(px[i]) + ", " + to_text(py[i]) + ", " + to_text(pz[i]) +
                ") m moves at " + to_text(sp) + " m/s (the limit, maxSpeed, is " + to_text(d.max_speed) +
                " m/s); try a smaller maxDt or a stiffer solver");
  }
  float top = 0.0F;
  for (const float f : fastest) top = std::max(top, f);
  stats.max_speed = static_cast<float>(std::sqrt(static_cast<double>(top)));
  return {};
}

template <class K>
Status Fluid::State::run_step(const K& k) {
  if (auto ok = prepare_boundary(); !ok) return ok;
  if (auto ok = find_neighbours(); !ok) return ok;
  const std::size_t n = store.size();
  resize_scratch(n);
  const float* px = store.column(Column::PositionX).data();
  const float* py = store.column(Column::PositionY).data();
  const float* pz = store.column(Column::PositionZ).data();
  float* vx = store.column(Column::VelocityX).data();
  float* vy = store.column(Column::VelocityY).data();
  float* vz = store.column(Column::VelocityZ).data();
  float* rho = store.column(c_density).data();
  float* pressure = store.column(c_pressure).data();
  const float rho0 = d.rest_density;
  const float V = volume;
  const bool has_boundary = !bx.empty();
  const float* BX = bx.data();
  const float* BY = by.data();
  const float* BZ = bz.data();
  const float* BV = bvol.data();
  const auto rij = [&](std::size_t i, std::uint32_t j) { return glm::vec3(px[i] - px[j], py[i] - py[j], pz[i] - pz[j]); };
  const auto rib = [&](std::size_t i, std::uint32_t b) { return glm::vec3(px[i] - BX[b], py[i] - BY[b], pz[i] - BZ[b]); };
  const auto vel = [&](std::size_t i) { return glm::vec3(vx[i], vy[i], vz[i]); };

  const bool dfsph = d.solver == Solver::DfsphBender2015;
  const glm::vec3 g = d.gravity;
  // The walls. A boundary particle stands for fluid at the pressure its fluid neighbour i would see
  // there: p_b = p_i + rho0 g . (x_b - x_i) (the pressure mirrored, plus the hydrostatic rise into the
  // wall, as Adami, Hu and Adams 2012 extrapolate it). In the stiffness units of the symmetric force
  // (kappa = rho0 p / rho^2) its share of particle i's pressure acceleration is then
  //   sum_b V_b (kappa_i + kappa_b) grad W_ib = 2 kappa_i gb_i + hb_i,
  // gb_i = sum_b V_b grad W_ib, hb_i = sum_b V_b (g . (x_b - x_i)) grad W_ib: a fluid at rest against a
  // wall then sees a pressure field with no kink at the wall, and a column stands still at exactly
  // the hydrostatic pressure. hb_i acts only in the bulk (a lone droplet by a wall has no column above)
  // and near rest (below).
  // Fading from full at rest to none at a gravity wave's speed at the kernel's scale, sqrt(g h).
  const float calm_speed = std::sqrt(glm::length(g) * h);
  // DFSPH reads every pair's kernel gradient in each of its few dozen passes: computed once per step,
  // each particle's pairs from pair_start[i] on, padded to the vector lanes with zero gradients.
  static_assert(NeighbourLists::kSlack >= 3, "the pair sums read up to three indices past a list");
  if (dfsph) {
    pair_start.resize(n + 1);
    std::size_t total = 0;
    for (std::size_t i = 0; i < n; ++i) {
      pair_start[i] = total;
      total += detail::padded_pairs(fluid_nb.count(static_cast<std::uint32_t>(i)));
    }
    pair_start[n] = total;
    for (auto* v : {&pgx, &pgy, &pgz}) v->resize(total);
  }
  // One pass, each particle reading its own pairs only: its density, its walls' sums and, for DFSPH,
  // its pairs' kernel gradients and its factor (four passes would each walk every pair's positions
  // again and, on threads, cost a wake-up and a wait).
  each([&](std::size_t, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      // Density, normalised: rho_i / rho0 = V (W(0) + sum_j W_ij) + sum_b V_b W_ib.
      // With DFSPH the same loop stores the pairs' gradients, g_i = sum_j V grad W_ij and
      // sum_j |V grad W_ij|^2 (for the factor, below).
      const auto nb = fluid_nb.of(static_cast<std::uint32_t>(i));
      float s = k.w_zero();
      glm::vec3 gf(0.0F);
      float s2 = 0.0F;
      if (dfsph) {
        const std::size_t at = pair_start[i];
        for (std::size_t q = 0; q < nb.size(); ++q) {
          const glm::vec3 x = rij(i, nb[q]);
          s += k.w(x);
          const glm::vec3 gw = k.grad(x);
          pgx[at + q] = gw.x;
          pgy[at + q] = gw.y;
          pgz[at + q] = gw.z;
          const glm::vec3 gj = V * gw;
          gf += gj;
          s2 += glm::dot(gj, gj);
        }
        for (std::size_t q = nb.size(); q < detail::padded_pairs(nb.size()); ++q) pgx[at + q] = pgy[at + q] = pgz[at + q] = 0.0F;
      } else {
        for (const std::uint32_t j : nb) s += k.w(rij(i, j));
      }
      s *= V;
      glm::vec3 gs(0.0F), hs(0.0F);
      if (has_boundary) {
        for (const std::uint32_t j : boundary_nb.of(static_cast<std::uint32_t>(i))) {
          const glm::vec3 x = rib(i, j);
          s += BV[j] * k.w(x);
          const glm::vec3 gw = BV[j] * k.grad(x);
          gs += gw;
          hs -= glm::dot(g, x) * gw;
        }
      }
      rho[i] = s * rho0;
      // hb in the bulk only, and faded out with speed: the term stands for the hydrostatic part of the
      // wall's pressure, which is what matters near rest; switched on and off in a fast film along a
      // floor it pumps energy into it (the dam break's front ran at 3.7 m/s, past the inviscid limit
      // 2 sqrt(g 2a) = 2.8 m/s). (hs is 0 without walls.)
      const float wgt = rho[i] >= kBulk * rho0 ? std::max(0.0F, 1.0F - glm::length(vel(i)) / calm_speed) : 0.0F;
      gbx[i] = gs.x;
      gby[i] = gs.y;
      gbz[i] = gs.z;
      hbx[i] = wgt * hs.x;
      hby[i] = wgt * hs.y;
      hbz[i] = wgt * hs.z;
      if (dfsph) {
        // Bender and Koschier 2015, eq. 11, with the mirrored walls: factor_i is the inverse diagonal
        // of the pressure system below, 1 / (|g_i + 2 gb_i|^2 + sum_j |V grad W_ij|^2).
        const glm::vec3 a = gf + 2.0F * gs;
        const float total = glm::dot(a, a) + s2;
        factor[i] = total > 1.0e-6F ? 1.0F / total : 0.0F;
      }
    }
  });
  const auto gb = [&](std::size_t i) { return glm::vec3(gbx[i], gby[i], gbz[i]); };
  // grad W_ij for particle i's q-th pair, x = x_i - x_j: stored by DFSPH, computed by the other solvers.
  const auto pair_grad = [&](std::size_t i, std::size_t q, const glm::vec3& x) {
    if (dfsph) {
      const std::size_t at = pair_start[i] + q;
      return glm::vec3(pgx[at], pgy[at], pgz[at]);
    }
    return k.grad(x);
  };
  // sum_q (u_i - u_j) . grad W_ij and sum_q (x_i + x_j) grad W_ij over particle i's pairs.
  const auto pair_difference_dot = [&](std::size_t i, const float* ux, const float* uy, const float* uz) {
    const std::size_t at = pair_start[i];
    return detail::gather_difference_dot(fluid_nb.of(static_cast<std::uint32_t>(i)).data(), pgx.data() + at, pgy.data() + at,
                                         pgz.data() + at, fluid_nb.count(static_cast<std::uint32_t>(i)), ux, uy, uz, ux[i], uy[i], uz[i]);
  };
  const auto pair_sum_scale = [&](std::size_t i, const float* x) {
    const std::size_t at = pair_start[i];
    glm::vec3 out;
    detail::gather_sum_scale(fluid_nb.of(static_cast<std::uint32_t>(i)).data(), pgx.data() + at, pgy.data() + at, pgz.data() + at,
                             fluid_nb.count(static_cast<std::uint32_t>(i)), x, x[i], out.x, out.y, out.z);
    return out;
  };
  // The rate of change of the normalised density at the current velocities (> 0 where compressing):
  // sum_j V (v_i - v_j) . grad W_ij, and the walls' mirror particles moving at -v_i (no-slip ghosts,
  // as Adami et al. mirror them), 2 v_i . gb_i. With the walls' pressure above this is the transpose
  // of the pressure gradient, so the system both DFSPH solves is symmetric.
  const auto density_rate = [&](std::size_t i) {
    return pair_difference_dot(i, vx, vy, vz) * V + 2.0F * glm::dot(vel(i), gb(i));
  };
  // New velocities staged in tx, ty, tz by a pass that reads its neighbours' velocities, adopted
  // only after every particle has read the old ones (Jacobi).
  const auto adopt_staged = [&] {
    each([&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        vx[i] = tx[i];
        vy[i] = ty[i];
        vz[i] = tz[i];
      }
    });
  };
  // The pressure-stiffness gradient (G x)_i = sum_j V (x_i + x_j) grad W_ij + x_i gb_i into tx, ty, tz:
  // the velocity change of stiffnesses x over a step dt is -dt G x.
  const auto gradient_at = [&](std::size_t i, const float* x) { return pair_sum_scale(i, x) * V + (2.0F * x[i]) * gb(i); };
  const auto gradient = [&](const float* x) {
    each([&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        const glm::vec3 u = gradient_at(i, x);
        tx[i] = u.x;
        ty[i] = u.y;
        tz[i] = u.z;
      }
    });
  };
  // v -= dt G x, for every i (in one pass: G x reads x only).
  const auto apply_stiffness = [&](const float* x, float dt) {
    each([&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        const glm::vec3 u = gradient_at(i, x);
        vx[i] -= dt * u.x;
        vy[i] -= dt * u.y;
        vz[i] -= dt * u.z;
      }
    });
  };
  const auto apply_kappa = [&](float dt) { apply_stiffness(kappa.data(), dt); };
  const double count = std::max<double>(1.0, static_cast<double>(n));

  // The pressure system of both solves, (G^T G) x = b on the active particles (x = 0 on the rest):
  // G^T is the divergence D u_i = sum_j V (u_i - u_j) . grad W_ij + u_i . gb_i, so the matrix is
  // symmetric and positive semi-definite, and the DFSPH factor is its inverse diagonal. Bender and
  // Koschier solve it by Jacobi steps, which carry information one neighbourhood per iteration, so a
  // column L particles tall needs on the order of L^2 of them; conjugate gradients (preconditioned by
  // the factor) need on the order of L, at the same two neighbour passes per iteration.
  //
  // out = D G in, at every particle; returns in . out (the conjugate gradients' p . A p), summed in
  // the same loop.
  const auto product = [&](const float* in, float* out) {
    gradient(in);
    return sum([&](std::size_t b, std::size_t e) {
      double s = 0.0;
      for (std::size_t i = b; i < e; ++i) {
        const glm::vec3 ui(tx[i], ty[i], tz[i]);
        out[i] = pair_difference_dot(i, tx.data(), ty.data(), tz.data()) * V + 2.0F * glm::dot(ui, gb(i));
        s += static_cast<double>(in[i]) * out[i];
      }
      return s;
    });
  };
  // Conjugate gradients on the active set, preconditioned by the factor. x holds the start (the warm
  // start) on entry and the solution on exit; cg_b and active are set, and cg_ax holds A x at every
  // particle (active or not: the active-set loop reads it), kept up to date along with x rather than
  // recomputed. Stops once the residual times `scale` (the density deviation it leaves) is at most tol
  // on average over all particles and at most 10 tol at every particle (after min_it iterations).
  const auto solve_cg = [&](float* x, float scale, float tol, int min_it, int max_it) {
    const float* B = cg_b.data();
    float* R = cg_r.data();
    float* P = cg_p.data();
    float* Q = cg_q.data();
    float* AX = cg_ax.data();
    const std::uint8_t* act = active.data();
    // The residual's mean and largest size, in density deviation.
    double mean = 0.0, worst = 0.0;
    const auto measure = [&](const Sums2Max& res) {
      mean = res.b * scale / count;
      worst = res.m * scale;
    };
    const Sums2Max start = sums2_max([&](std::size_t b, std::size_t e) {
      Sums2Max s;
      for (std::size_t i = b; i < e; ++i) {
        R[i] = act[i] != 0 ? B[i] - AX[i] : 0.0F;
        P[i] = factor[i] * R[i];
        s.a += static_cast<double>(R[i]) * P[i];
        s.b += std::fabs(R[i]);
        s.m = std::max(s.m, static_cast<double>(std::fabs(R[i])));
      }
      return s;
    });
    measure(start);
    double rz = start.a;
    // x += a P, A x += a Q, and the residual with it (on the active set); returns the new r . z
    // and measures the residual, in one loop (a loop costs the threads a wake-up and a wait).
    const auto update = [&](float a) {
      const Sums2Max res = sums2_max([&](std::size_t b, std::size_t e) {
        Sums2Max s;
        for (std::size_t i = b; i < e; ++i) {
          x[i] += a * P[i];
          AX[i] += a * Q[i];
          if (act[i] != 0) R[i] -= a * Q[i];
          s.a += static_cast<double>(R[i]) * factor[i] * R[i];
          s.b += std::fabs(R[i]);
          s.m = std::max(s.m, static_cast<double>(std::fabs(R[i])));
        }
        return s;
      });
      measure(res);
      return res.a;
    };
    const double initial = mean;
    int it = 0;
    while (it < max_it && (it < min_it || mean > tol || worst > 10.0 * tol) && rz > 0.0) {
      const double pq = product(P, Q);  // P is 0 off the set
      if (!(pq > 0.0)) break;
      const auto alpha = static_cast<float>(rz / pq);
      const double rz_next = update(alpha);
      if (mean > 2.0 * initial && initial > 0.0) {
        // Diverging: a system with no solution (a closed container filled with fluid that the kernel
        // sum calls compressed has nowhere to expand to). The last update is taken back.
        update(-alpha);
        break;
      }
      const auto beta = static_cast<float>(rz_next / rz);
      rz = rz_next;
      each([&](std::size_t, std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) P[i] = factor[i] * R[i] + beta * P[i];
      });
      ++it;
    }
    return it;
  };
  // The active-set loop around it: `deviation` (per particle, the density deviation before the solve,
  // in the units of the residual) compresses inactive particles too once the active ones push;
  // those the solution compresses by more than tol join and the solve goes on from there.
  const auto solve = [&](float* x, const float* deviation, float scale, float tol, int min_it, int max_it) {
    int it = 0;
    product(x, cg_ax.data());
    for (int round = 0; round < 4; ++round) {
      it += solve_cg(x, scale, tol, round == 0 ? min_it : 0, max_it - it);
      if (it >= max_it) break;
      const float* AX = cg_ax.data();
      const double joined = sum([&](std::size_t b, std::size_t e) {
        double s = 0.0;
        for (std::size_t i = b; i < e; ++i) {
          if (active[i] == 0 && (deviation[i] - AX[i]) * scale > tol) {
            active[i] = 1;
            cg_b[i] = deviation[i];
            s += 1.0;
          }
        }
        return s;
      });
      if (joined == 0.0) break;
    }
    return it;
  };

  // Divergence solve (Bender and Koschier 2015, algorithm 2) with the last step's length. Bender and
  // Koschier (and SPlisHSPlasH, and the Jacobi option here) correct only compressing particles; by
  // conjugate gradients every particle with a full neighbourhood is corrected both ways, expanding too.
  // One-sided, the density solve's correction of a step (a velocity that moves particles back to rest
  // density) is left in the velocities, the next step reverses it, and a column at rest rocks up and
  // down every other step (2 mm/s in a 20-layer column, for ever); two-sided, the divergence solve
  // takes it out and the column settles.
  const auto neighbourhood = [&](std::size_t i) {
    return fluid_nb.count(static_cast<std::uint32_t>(i)) + (has_boundary ? boundary_nb.count(static_cast<std::uint32_t>(i)) : 0U);
  };
  int div_iterations = 0;
  if (dfsph && d.divergence_solve && stats.steps > 0 && n > 0) {
    const float dt = stats.dt;
    double err = 0.0;
    if (d.linear_solver == LinearSolver::ConjugateGradient) {
      // (G^T G) x = D v / dt in every full neighbourhood, from the last step's x.
      float* x = store.column(c_div_stiffness).data();
      each([&](std::size_t, std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
          const bool full = neighbourhood(i) >= kFullNeighbourhood;
          const float rate = full ? density_rate(i) : 0.0F;
          active[i] = full ? 1 : 0;
          kappa[i] = rate / dt;
          cg_b[i] = rate / dt;
          if (!d.warm_start || !full) x[i] = 0.0F;
        }
      });
      div_iterations = solve(x, kappa.data(), dt * dt, d.max_divergence_error, 1, d.max_iterations);
      apply_stiffness(x, dt);
    } else do {
      err = sum([&](std::size_t b, std::size_t e) {
        double s = 0.0;
        for (std::size_t i = b; i < e; ++i) {
          // The paper's one-sided form: Jacobi steps with negative stiffness diverge.
          const float rate = neighbourhood(i) >= kFullNeighbourhood ? std::max(density_rate(i), 0.0F) : 0.0F;
          kappa[i] = rate * factor[i] / dt;
          s += rate;
        }
        return s;
      }) / count * dt;
      if (div_iterations >= 1 && err <= d.max_divergence_error) break;
      if (div_iterations >= d.max_iterations) break;
      apply_kappa(dt);
      ++div_iterations;
    } while (true);
  }

  // Non-pressure accelerations: gravity, the walls' hydrostatic share (hb; WcsphMuller2003's force is
  // half the symmetric one, so half of it), viscosity, the push.
  const bool mueller = d.solver == Solver::WcsphMuller2003;
  const ViscosityKernel visc_kernel(h);
  const float nu = d.viscosity;
  const bool wall_viscosity = has_boundary && max_wall_viscosity > 0.0F;
  const float* BNU = bnu.data();
  const float h2 = h * h;
  const glm::vec3 pc = push_centre;
  const float pr = push_radius, ps = push_strength;
  // The drag's relaxation, explicit: at most 1 / max_dt (it cannot overshoot the target velocity).
  const float prate = std::min(push_rate, 1.0F / d.max_dt);
  const glm::vec3 pv = push_velocity;
  // Surface tension (Akinci, Akinci and Teschner 2013): the surface normals n_i = h sum_j V_j grad W_ij
  // (V_j = m / rho_j; about 0 inside the fluid, pointing out of it at the surface), then per pair the
  // cohesion and the curvature force, each symmetric, scaled by K_ij (stronger where the
  // neighbourhood is thin, at the surface).
  const float gamma = d.surface_tension;
  const bool tension = gamma > 0.0F;
  const AkinciCohesion cohesion(h);
  if (tension) {
    each([&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        glm::vec3 nrm(0.0F);
        const auto nb = fluid_nb.of(static_cast<std::uint32_t>(i));
        for (std::size_t q = 0; q < nb.size(); ++q) nrm += (mass / rho[nb[q]]) * pair_grad(i, q, rij(i, nb[q]));
        snx[i] = h * nrm.x;
        sny[i] = h * nrm.y;
        snz[i] = h * nrm.z;
      }
    });
  }
  const bool adhesion = has_boundary && max_adhesion > 0.0F;
  const AkinciAdhesion adhesion_kernel(h);
  const float* BADH = badh.data();
  each([&](std::size_t, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      glm::vec3 a = g - (mueller ? 0.5F : 1.0F) * glm::vec3(hbx[i], hby[i], hbz[i]);
      const glm::vec3 vi = vel(i);
      if (tension) {
        const glm::vec3 ni(snx[i], sny[i], snz[i]);
        glm::vec3 f(0.0F);
        for (const std::uint32_t j : fluid_nb.of(static_cast<std::uint32_t>(i))) {
          const glm::vec3 x = rij(i, j);
          const float len = glm::length(x);
          glm::vec3 fij = ni - glm::vec3(snx[j], sny[j], snz[j]);
          if (len > 1.0e-6F * h) fij += (mass * cohesion.c(len) / len) * x;
          f += (2.0F * rho0 / (rho[i] + rho[j])) * fij;
        }
        a -= gamma * f;
      }
      if (adhesion) {
        // Akinci 2013, eq. 6: towards the walls' boundary particles, each of mass rho0 V_b.
        glm::vec3 f(0.0F);
        for (const std::uint32_t j : boundary_nb.of(static_cast<std::uint32_t>(i))) {
          const glm::vec3 x = rib(i, j);
          const float len = glm::length(x);
          if (len > 1.0e-6F * h) f += (BADH[j] * rho0 * BV[j] * adhesion_kernel.a(len) / len) * x;
        }
        a -= f;
      }
      if (mueller) {
        // mu sum_j m_j (v_j - v_i) / rho_j lap W_visc, divided by rho_i.
        glm::vec3 f(0.0F);
        for (const std::uint32_t j : fluid_nb.of(static_cast<std::uint32_t>(i))) {
          f += (mass / rho[j]) * visc_kernel.laplacian(rij(i, j)) * (vel(j) - vi);
        }
        a += d.mueller_viscosity * f / rho[i];
      } else if (nu > 0.0F) {
        // Monaghan 2005: 2 (d + 2) nu sum_j (m_j / rho_j) (v_ij . x_ij) / (|x_ij|^2 + 0.01 h^2) grad W_ij.
        glm::vec3 f(0.0F);
        const auto nb = fluid_nb.of(static_cast<std::uint32_t>(i));
        for (std::size_t q = 0; q < nb.size(); ++q) {
          const std::uint32_t j = nb[q];
          const glm::vec3 x = rij(i, j);
          f += ((mass / rho[j]) * glm::dot(vi - vel(j), x) / (glm::dot(x, x) + 0.01F * h2)) * pair_grad(i, q, x);
        }
        a += 10.0F * nu * f;
      }
      if (wall_viscosity) {
        // The walls no-slip: the same form against boundary particles at rest, with each wall's nu.
        glm::vec3 f(0.0F);
        for (const std::uint32_t j : boundary_nb.of(static_cast<std::uint32_t>(i))) {
          const glm::vec3 x = rib(i, j);
          f += (BNU[j] * BV[j] * glm::dot(vi, x) / (glm::dot(x, x) + 0.01F * h2)) * k.grad(x);
        }
        a += 10.0F * f;
      }
      if (ps != 0.0F || prate > 0.0F) {
        // The push: away from the centre (a curl-free field, which the pressure cancels inside
        // incompressible fluid: it parts the water near its surface), and the drag towards the
        // pointer's velocity (which moves the water along, at depth too). Both fade to 0 at the radius.
        const glm::vec3 off = glm::vec3(px[i], py[i], pz[i]) - pc;
        const float dist = glm::length(off);
        if (dist < pr) {
          const float fade = 1.0F - dist / pr;
          if (dist > 1.0e-6F) a += (ps * fade / dist) * off;
          a += (prate * fade) * (pv - vi);
        }
      }
      ax[i] = a.x;
      ay[i] = a.y;
      az[i] = a.z;
    }
  });

  float sound = 0.0F;
  if (mueller) sound = std::sqrt(d.mueller_stiffness);
  if (d.solver == Solver::WcsphBecker2007) sound = std::sqrt(7.0F * d.tait_stiffness / rho0);
  const float dt = time_step(sound);

  // v += dt a (non-pressure).
  each([&](std::size_t, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      vx[i] += dt * ax[i];
      vy[i] += dt * ay[i];
      vz[i] += dt * az[i];
    }
  });

  int iterations = 0;
  double error = 0.0;
  if (dfsph) {
    // Density solve (Bender and Koschier 2015, algorithm 3): predicted densities rho* = rho + dt Drho/Dt
    // to rho0 on average within max_density_error.
    if (d.linear_solver == LinearSolver::ConjugateGradient) {
      // (G^T G) x = (rho* / rho0 - 1) / dt^2 where the predicted density rho* is above rest (the rest
      // keep x = 0, as Jacobi's clamp keeps them; those the solution compresses join), from the last
      // step's x. The mean |residual| dt^2 is the mean density deviation left, in compression and in
      // expansion, so the stop is stricter than Jacobi's.
      float* x = store.column(c_stiffness).data();
      const float inv_dt2 = 1.0F / (dt * dt);
      each([&](std::size_t, std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
          const float predicted = rho[i] / rho0 + dt * density_rate(i);
          const bool on = predicted > 1.0F;
          active[i] = on ? 1 : 0;
          kappa[i] = (predicted - 1.0F) * inv_dt2;
          cg_b[i] = on ? (predicted - 1.0F) * inv_dt2 : 0.0F;
          if (!d.warm_start || !on) x[i] = 0.0F;
        }
      });
      iterations = solve(x, kappa.data(), dt * dt, d.max_density_error, d.min_iterations, d.max_iterations);
      apply_stiffness(x, dt);
      const float* R = cg_r.data();
      error = sum([&](std::size_t b, std::size_t e) {
        double s = 0.0;
        for (std::size_t i = b; i < e; ++i) s += std::max(R[i] * dt * dt, 0.0F);
        return s;
      }) / count;
    } else {
    // Warm start (as SPlisHSPlasH does): half of each particle's last stiffness, only where it is
    // compressing now. The stiffness is dt-independent (it is rho0 p / rho^2), so it carries over a
    // change of step; it lives in a store column, so the Z-order permutation moves it along.
    float* stiffness_sum = store.column(c_stiffness).data();
    const float inv_dt2 = 1.0F / (dt * dt);
    if (d.warm_start) {
      each([&](std::size_t, std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
          const bool compressing = rho[i] / rho0 + dt * density_rate(i) > 1.0F;
          kappa[i] = compressing ? 0.5F * stiffness_sum[i] : 0.0F;
        }
      });
      apply_kappa(dt);
      each([&](std::size_t, std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) stiffness_sum[i] = kappa[i];
      });
    } else {
      std::fill(stiffness_sum, stiffness_sum + n, 0.0F);
    }
    while (true) {
      error = sum([&](std::size_t b, std::size_t e) {
        double s = 0.0;
        for (std::size_t i = b; i < e; ++i) {
          const float predicted = std::max(rho[i] / rho0 + dt * density_rate(i), 1.0F);  // no tension
          kappa[i] = (predicted - 1.0F) * factor[i] * inv_dt2;
          s += predicted - 1.0F;
        }
        return s;
      }) / count;
      if (iterations >= d.min_iterations && error <= d.max_density_error) break;
      if (iterations >= d.max_iterations) break;
      apply_kappa(dt);
      each([&](std::size_t, std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) stiffness_sum[i] += kappa[i];
      });
      ++iterations;
    }
    }
    // The pressure these stiffnesses stand for: dt sum kappa = rho0 p / rho^2 (the symmetric pressure force).
    each([&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) pressure[i] = store.column(c_stiffness)[i] * rho[i] * rho[i] / rho0;
    });
  } else {
    // Weakly compressible: pressure from the state equation, then the pressure acceleration.
    each([&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        if (mueller) {
          pressure[i] = d.mueller_stiffness * (rho[i] - rho0);
        } else {
          const float ratio = std::max(rho[i] / rho0, 1.0F);
          const float r2 = ratio * ratio, r4 = r2 * r2;
          pressure[i] = d.tait_stiffness * (r4 * r2 * ratio - 1.0F);
        }
      }
    });
    each([&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        glm::vec3 a(0.0F);
        const float pi = pressure[i];
        if (mueller) {
          // -sum_j m_j (p_i + p_j) / (2 rho_j) grad W_spiky, and the boundary mirrored (p_b = p_i, rho_b = rho_i).
          for (const std::uint32_t j : fluid_nb.of(static_cast<std::uint32_t>(i))) {
            a -= (mass * (pi + pressure[j]) / (2.0F * rho[j])) * k.grad(rij(i, j));
          }
          a -= (rho0 * pi / rho[i]) * gb(i);  // the walls, gb_i = sum_b V_b grad W_ib (0 without walls)
          a /= rho[i];
        } else {
          const float di = pi / (rho[i] * rho[i]);
          for (const std::uint32_t j : fluid_nb.of(static_cast<std::uint32_t>(i))) {
            a -= (mass * (di + pressure[j] / (rho[j] * rho[j]))) * k.grad(rij(i, j));
          }
          a -= (2.0F * rho0 * di) * gb(i);  // the walls
        }
        // The pressure acceleration reads positions and pressures only, so no staging.
        vx[i] += dt * a.x;
        vy[i] += dt * a.y;
        vz[i] += dt * a.z;
      }
    });
    error = sum([&](std::size_t b, std::size_t e) {
      double s = 0.0;
      for (std::size_t i = b; i < e; ++i) s += std::max(rho[i] / rho0 - 1.0F, 0.0F);
      return s;
    }) / count;
  }

  // XSPH: v_i += c sum_j (m_j / rho_j) (v_j - v_i) W_ij.
  if (d.xsph > 0.0F) {
    each([&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        const glm::vec3 vi = vel(i);
        glm::vec3 s(0.0F);
        for (const std::uint32_t j : fluid_nb.of(static_cast<std::uint32_t>(i))) s += (mass / rho[j]) * k.w(rij(i, j)) * (vel(j) - vi);
        tx[i] = vi.x + d.xsph * s.x;
        ty[i] = vi.y + d.xsph * s.y;
        tz[i] = vi.z + d.xsph * s.z;
      }
    });
    adopt_staged();
  }

  if (auto ok = move_and_collide(dt); !ok) return ok;
  stats.dt = dt;
  stats.time += dt;
  ++stats.steps;
  stats.pressure_iterations = iterations;
  stats.divergence_iterations = div_iterations;
  stats.density_error = static_cast<float>(error);
  stats.neighbours = fluid_nb.total();
  return {};
}

Status Fluid::step() {
  if (s_->store.size() == 0) {
    const auto dt = static_cast<float>(std::min(static_cast<double>(s_->d.max_dt), s_->step_left));
    s_->stats.time += dt;
    ++s_->stats.steps;
    s_->stats.dt = dt;
    return {};
  }
  return with_kernel(s_->d.kernel, s_->d.solver, s_->h, [&](const auto& k) { return s_->run_step(k); });
}

Status Fluid::advance(double seconds) {
  if (!(seconds > 0.0) || !std::isfinite(seconds)) return fail("advance: expected a time > 0 s, found " + to_text(seconds));
  const double end = s_->stats.time + seconds;
  while (s_->stats.time < end - 1.0e-9) {
    s_->step_left = end - s_->stats.time;  // time_step lands on the end
    const Status ok = step();
    s_->step_left = std::numeric_limits<double>::infinity();
    if (!ok) return ok;
  }
  return {};
}

void Fluid::set_push(const glm::vec3& centre, float radius, float strength, const glm::vec3& velocity, float rate) noexcept {
  const bool finite = std::isfinite(centre.x) && std::isfinite(centre.y) && std::isfinite(centre.z);
  s_->push_centre = finite ? centre : glm::vec3(0.0F);
  s_->push_radius = finite && std::isfinite(radius) ? std::max(radius, 0.0F) : 0.0F;
  s_->push_strength = std::isfinite(strength) ? strength : 0.0F;
  const bool moving = std::isfinite(velocity.x) && std::isfinite(velocity.y) && std::isfinite(velocity.z) && std::isfinite(rate);
  s_->push_velocity = moving ? velocity : glm::vec3(0.0F);
  s_->push_rate = moving ? std::max(rate, 0.0F) : 0.0F;
}

std::uint32_t Fluid::size() const noexcept { return static_cast<std::uint32_t>(s_->store.size()); }
const ParticleStore& Fluid::store() const noexcept { return s_->store; }
std::span<const float> Fluid::density() const noexcept { return s_->store.column(s_->c_density); }
std::span<const float> Fluid::pressure() const noexcept { return s_->store.column(s_->c_pressure); }
std::span<const float> Fluid::boundary_x() const noexcept { return s_->bx; }
std::span<const float> Fluid::boundary_y() const noexcept { return s_->by; }
std::span<const float> Fluid::boundary_z() const noexcept { return s_->bz; }
std::span<const float> Fluid::boundary_volume() const noexcept { return s_->bvol; }
const FluidDesc& Fluid::desc() const noexcept { return s_->d; }
const StepStats& Fluid::stats() const noexcept { return s_->stats; }
float Fluid::particle_mass() const noexcept { return s_->mass; }
float Fluid::support() const noexcept { return s_->h; }
const NeighbourLists& Fluid::neighbours() const noexcept { return s_->fluid_nb; }

}  // namespace kinema::sph

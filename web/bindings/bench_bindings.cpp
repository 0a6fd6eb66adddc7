// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Hot loops for the wasm benchmarks (web/bench/curves.bench.mjs, ..., surface.bench.mjs): each runs a fixed amount of work
// inside wasm and returns a checksum so that nothing is optimised away; JavaScript times the call.
// The fixtures are those of the native benchmarks (bench/curve_fixtures.h).
#include <emscripten/bind.h>

#include <vector>

#include <optional>
#include <string>

#include "anim_fixtures.h"
#include "curve_fixtures.h"
#include "kinema/particles/integrate.h"
#include "kinema/particles/scene_json.h"
#include "kinema/mocap/bvh.h"
#include "kinema/skeleton/ik_two_bone.h"
#include "particles_fixtures.h"
#include "skeleton_fixtures.h"
#include "surface_fixtures.h"
#include "kinema/surface/particle_surface.h"

namespace kinema::web {
namespace {

using bench::kLectureCubic;

// `reps` batch evaluations of `curve` over its domain.
template <class Curve>
double batch(const Curve& curve, int reps) {
  const auto u = bench::uniform_params(curve.domain());
  std::vector<Vec2> out(u.size());
  double s = 0.0;
  for (int r = 0; r < reps; ++r) {
    curve.evaluate(u, out);
    s += out[static_cast<std::size_t>(r) % out.size()].x;
  }
  for (const auto& p : out) s += p.x + p.y;
  return s;
}

double bezier_batch(int reps) { return batch(kLectureCubic, reps); }
double catmull_rom_batch(int reps) { return batch(bench::catmull_rom(), reps); }
double bspline_batch(int reps) { return batch(bench::uniform_bspline(), reps); }

double bezier_one_by_one(int reps) {
  const auto u = bench::uniform_params(kLectureCubic.domain());
  double s = 0.0;
  for (int r = 0; r < reps; ++r)
    for (double x : u) {
      const Vec2 p = kLectureCubic.evaluate(x);
      s += p.x + p.y;
    }
  return s;
}

double bezier_arc_length(int count, double rel_tol) {
  double s = 0.0;
  for (int i = 0; i < count; ++i) s += kLectureCubic.arc_length(rel_tol);
  return s;
}

// Key-frame sampling of the 1000-track clip (bench/anim_fixtures.h): `frames` forward updates at
// 60 fps (kind 0 linear, 1 cubic, 2 slerp), or `frames` random seeks.
const anim::Clip& anim_clip(int kind) {
  static const anim::Clip linear = bench::benchmark_clip(anim::Interpolation::Linear);
  static const anim::Clip cubic = bench::benchmark_clip(anim::Interpolation::CatmullRom);
  static const anim::Clip slerp = bench::benchmark_clip(anim::Interpolation::Linear, anim::ValueType::Rotation);
  return kind == 0 ? linear : (kind == 1 ? cubic : slerp);
}

double anim_forward(int kind, int frames) {
  const anim::Clip& clip = anim_clip(kind);
  static anim::ClipCursor cursor;
  std::vector<float> out(clip.value_count());
  static double t = 0.0;
  double s = 0.0;
  for (int f = 0; f < frames; ++f) {
    clip.sample(t, cursor, out);
    s += out[static_cast<std::size_t>(f) % out.size()];
    t += 1.0 / 60.0;
    if (t > bench::kClipEnd) t -= bench::kClipEnd;
  }
  return s;
}

double anim_seek(int kind, int count) {
  const anim::Clip& clip = anim_clip(kind);
  static const std::vector<double> times = bench::random_times(4096);
  std::vector<float> out(clip.value_count());
  double s = 0.0;
  for (int i = 0; i < count; ++i) {
    clip.sample(times[static_cast<std::size_t>(i) & 4095], out);
    s += out[static_cast<std::size_t>(i) % out.size()];
  }
  return s;
}


// The particle benchmarks (web/bench/particles.bench.mjs): set up once, then step.
struct ParticleBench {
  particles::ParticleStore gravity;
  std::optional<particles::ParticleSystem> fountain;
  float dt = 1.0F / 60.0F;
};
ParticleBench& particle_bench() {
  static ParticleBench b;
  return b;
}
void gravity_setup(int n) { particle_bench().gravity = bench::gravity_store(static_cast<std::size_t>(n)); }
// `steps` simple updates (gravity, the lecture's explicit Euler) of the whole store.
double gravity_step(int steps) {
  auto& s = particle_bench().gravity;
  const particles::Forces f;
  for (int k = 0; k < steps; ++k) particles::integrate(s, f, particles::Integrator::ExplicitEuler, 1.0F / 60.0F);
  return s.column(particles::Column::PositionY)[s.size() / 2];
}
// The fountain at `scale` times its rate from the scene's JSON text; returns the live particles after
// the warm-up, or -1.
int fountain_setup(const std::string& json, int scale) {
  auto scene = particles::scene_from_json_text(json);
  if (!scene) return -1;
  bench::fountain_at_scale(scene->system, scale);
  auto system = particles::ParticleSystem::create(scene->system);
  if (!system) return -1;
  auto& b = particle_bench();
  b.fountain = std::move(*system);
  b.dt = scene->dt;
  for (int k = 0; k < bench::kFountainWarmup; ++k) (void)b.fountain->step(b.dt);
  return static_cast<int>(b.fountain->store().size());
}
// `steps` steps of the fountain; returns the particles stepped.
double fountain_step(int steps) {
  auto& b = particle_bench();
  double stepped = 0.0;
  for (int k = 0; k < steps; ++k) {
    stepped += static_cast<double>(b.fountain->store().size());
    (void)b.fountain->step(b.dt);
  }
  return stepped;
}

// The surface benchmark's particle column (bench/surface_fixtures.h), made once per count.
bench::ParticleColumn& surface_column() {
  static bench::ParticleColumn c;
  return c;
}
void surface_setup(int n) { surface_column() = bench::particle_column(static_cast<std::size_t>(n)); }
// The column's Zhu-Bridson surface at voxel `voxel_tenths` / 10 r (R = 4r); returns its triangles.
double surface_mesh(int voxel_tenths) {
  const auto& c = surface_column();
  surface::ParticleSurfaceDesc d;
  d.particle_radius = bench::kSurfaceRadius;
  d.voxel = 0.1F * static_cast<float>(voxel_tenths) * bench::kSurfaceRadius;
  auto mesh = surface::particle_surface(c.x, c.y, c.z, d);
  return mesh ? static_cast<double>(mesh->triangles.size()) : -1.0;
}

}  // namespace

// Skeletons (bench/skeleton_fixtures.h): `reps` local-to-model passes over 1000 humanoids of 64 joints.
double skeleton_local_to_model(int reps) {
  static const skeleton::Skeleton s = bench::humanoid64();
  static std::vector<skeleton::Pose> poses(1000, s.rest_pose());
  static std::vector<glm::mat4> model(1000 * s.joint_count());
  for (int r = 0; r < reps; ++r) {
    for (std::size_t k = 0; k < poses.size(); ++k) {
      skeleton::local_to_model(s, poses[k], std::span<glm::mat4>(model).subspan(k * s.joint_count(), s.joint_count()));
    }
  }
  return model[77][3].x;
}

// `reps` skinnings of the 100 000-vertex skin, positions only, one thread: 0 linear, 1 dual quaternion.
double skeleton_skin(int method, int reps) {
  static const std::vector<glm::mat4> matrices = [] {
    const skeleton::Skeleton s = bench::humanoid64();
    skeleton::Pose pose = s.rest_pose();
    for (auto& q : pose.rotation) q = glm::normalize(q * glm::angleAxis(0.3F, glm::vec3(0, 0, 1)));
    std::vector<glm::mat4> model(s.joint_count()), m(64);
    skeleton::local_to_model(s, pose, model);
    skeleton::skinning_matrices(bench::big_skin(), model, m);
    return m;
  }();
  static std::vector<float> positions(3 * bench::big_skin().vertex_count());
  for (int r = 0; r < reps; ++r) {
    skeleton::skin_vertices(bench::big_skin(), method == 0 ? skeleton::SkinningMethod::LinearBlend : skeleton::SkinningMethod::DualQuaternionKavan2007,
                            matrices, positions);
  }
  return positions[3000];
}
int skeleton_skin_vertices() { return static_cast<int>(bench::big_skin().vertex_count()); }

// `solves` solves of the 10-joint chain by solver k (0 CCD, 1 FABRIK, 2 Jacobian transpose, 3 DLS,
// 4 SDLS): the sweeps they took in all.
double skeleton_ik(int k, int solves) {
  const bench::Solver solve = skeleton::ik_solvers()[static_cast<std::size_t>(k)].chain;  // the registry's order
  skeleton::Pose pose;
  std::vector<glm::mat4> model(10);
  double sweeps = 0.0;
  for (int i = 0; i < solves; ++i) sweeps += bench::chain10_solve(solve, static_cast<std::size_t>(i), pose, model).iterations;
  return sweeps;
}

double skeleton_two_bone(int solves) {
  const bench::LegCase& c = bench::leg();
  std::vector<glm::mat4> rest(3), model(3);
  skeleton::local_to_model(c.skeleton, c.skeleton.rest_pose(), rest);
  skeleton::Pose pose;
  double s = 0.0;
  for (int i = 0; i < solves; ++i) {
    pose = c.skeleton.rest_pose();
    model = rest;
    s += skeleton::solve_two_bone(c.skeleton, skeleton::IkChain{bench::kLeg}, c.targets[static_cast<std::size_t>(i) % c.targets.size()],
                                  skeleton::TwoBoneSettings{}, pose, model).error;
  }
  return s;
}

// BVH text, handed over once (embind's string conversion of a 2 MB text takes 7 ms, which a page
// avoids by copying the file's bytes into the module's memory), then parsed `reps` times, with the
// skeleton and clip built too when `import` is set: the frames read, as a checksum.
std::string& bvh_text() {
  static std::string text;
  return text;
}
void bvh_set_text(const std::string& text) { bvh_text() = text; }

double bvh_parse(int reps, bool import) {
  double frames = 0.0;
  for (int i = 0; i < reps; ++i) {
    auto bvh = mocap::parse_bvh(bvh_text(), "bench.bvh");
    if (!bvh) return -1.0;
    if (import) {
      auto m = mocap::to_motion_capture(*bvh);
      if (!m) return -1.0;
    }
    frames += static_cast<double>(bvh->frame_count);
  }
  return frames;
}

EMSCRIPTEN_BINDINGS(kinema_bench) {
  emscripten::function("benchBvhSetText", &bvh_set_text);
  emscripten::function("benchBvhParse", &bvh_parse);
  emscripten::function("benchSkeletonLocalToModel", &skeleton_local_to_model);
  emscripten::function("benchSkeletonSkin", &skeleton_skin);
  emscripten::function("benchSkeletonSkinVertices", &skeleton_skin_vertices);
  emscripten::function("benchSkeletonIk", &skeleton_ik);
  emscripten::function("benchSkeletonTwoBone", &skeleton_two_bone);
  emscripten::function("benchSurfaceSetup", &surface_setup);
  emscripten::function("benchSurfaceMesh", &surface_mesh);
  emscripten::function("benchGravitySetup", &gravity_setup);
  emscripten::function("benchGravityStep", &gravity_step);
  emscripten::function("benchFountainSetup", &fountain_setup);
  emscripten::function("benchFountainStep", &fountain_step);
  emscripten::constant("benchAnimTracks", bench::kTracks);
  emscripten::function("benchAnimForward", &anim_forward);
  emscripten::function("benchAnimSeek", &anim_seek);
  emscripten::constant("benchBatchSize", static_cast<int>(bench::kBatch));
  emscripten::function("benchBezierBatch", &bezier_batch);
  emscripten::function("benchBezierOneByOne", &bezier_one_by_one);
  emscripten::function("benchCatmullRomBatch", &catmull_rom_batch);
  emscripten::function("benchBSplineBatch", &bspline_batch);
  emscripten::function("benchBezierArcLength", &bezier_arc_length);
}

}  // namespace kinema::web

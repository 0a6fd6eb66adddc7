// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The fluid's validation runs (docs/sph.md, "Validation"), printing CSV for the plots that
// scripts/plot-sph-validation.mjs draws:
//
//   kinema_sph_validation dam-break [SCENE] [--shift T]
//     runs the dam-break scene (default scenes/fluid-dam-break.json, Martin and Moyce's a = 0.1 m
//     column) and prints, at each time of Martin and Moyce 1952's Table 2, T* = t sqrt(2g/a), their
//     surge front Z* = z/a and the simulated one. The simulated front is the end of the fluid that
//     is connected to the column along the floor (the last particle before the first gap of two
//     spacings in x), so a drop sprayed ahead does not count; it is read at T* - shift, the time
//     the gate took to open (0 by default; the issue allows up to 0.2).
//   kinema_sph_validation hydrostatic [LAYERS] [--seconds S] [--footprint N] [--tolerance E]
//                                     [--xsph C] [--jacobi] [--solver NAME] [--tait B] [--viscosity NU]
//     fills a tank N x N particles wide with LAYERS layers (default 100 x 10 x 10) and prints every
//     0.25 s the mean speed, the pressure averaged over the bottom layer against rho0 g (H - r) (and
//     over the steps of the report's last 0.05 s; the divergence solve's share beside it), the mean
//     density and the fluid's height (its volume, as the tank's section is fixed). --jacobi solves
//     by Jacobi steps as Bender and Koschier (and SPlisHSPlasH) do, instead of conjugate gradients.
//     --solver, --tait and --viscosity set FluidDesc's solver, tait_stiffness and viscosity (docs/sph.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "kinema/sph/scene.h"

using namespace kinema;
using namespace kinema::sph;
using particles::Column;

namespace {

int dam_break(const std::string& path, double shift) {
  auto scene = read_fluid_scene_file(path);
  if (!scene) {
    std::fprintf(stderr, "%s\n", scene.error().message.c_str());
    return 2;
  }
  if (scene->blocks.empty()) {
    std::fprintf(stderr, "%s: the dam break needs its column as the first block\n", path.c_str());
    return 2;
  }
  const float a = scene->blocks[0].max.x - scene->blocks[0].min.x;
  const float floor = scene->blocks[0].min.y, wall = scene->blocks[0].min.x;
  const double g = std::fabs(scene->fluid.gravity.y);
  const double to_t = std::sqrt(a / (2.0 * g));  // t = T* sqrt(a / 2g)
  // Martin and Moyce 1952, Table 2 (a = 2.25 in, the square column).
  const double table_t[] = {0.41, 0.84, 1.19, 1.43, 1.63, 1.83, 1.98, 2.20, 2.32, 2.51, 2.65, 2.83};
  const double table_z[] = {1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44};
  auto run = FluidRun::create(*scene);
  if (!run) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), run.error().message.c_str());
    return 2;
  }
  Fluid& fluid = run->fluid();
  const float r = scene->fluid.particle_radius, gap = 4.0F * r;
  std::printf("tstar,zstar_experiment,zstar_simulated,zstar_farthest\n");
  for (int k = 0; k < 12; ++k) {
    const double t = std::max(0.0, (table_t[k] - shift) * to_t);
    if (t > fluid.stats().time) {
      if (auto ok = fluid.advance(t - fluid.stats().time); !ok) {
        std::fprintf(stderr, "%s: %s\n", path.c_str(), ok.error().message.c_str());
        return 3;
      }
    }
    float farthest = 0.0F;
    for (const float x : fluid.store().column(Column::PositionX)) farthest = std::max(farthest, x - wall);
    const float front = surge_front(fluid, wall, floor, a, gap);
    std::printf("%.2f,%.2f,%.4f,%.4f\n", table_t[k], table_z[k], (front + r) / a, (farthest + r) / a);
  }
  return 0;
}

int hydrostatic(int layers, int footprint, double seconds, float tolerance, float xsph, bool jacobi, const FluidDesc& base) {
  FluidDesc d = base;
  d.particle_radius = 0.005F;
  d.threads = 2;
  d.max_density_error = tolerance;
  d.max_divergence_error = tolerance;
  d.xsph = xsph;
  d.max_iterations = 300;
  if (jacobi) d.linear_solver = LinearSolver::Jacobi;
  const float s = 2.0F * d.particle_radius, width = static_cast<float>(footprint) * s, height = static_cast<float>(layers) * s;
  auto fluid = Fluid::create(d);
  if (!fluid) return 2;
  BoundaryDesc tank;
  tank.container = true;
  if (!fluid->add_boundary(box_mesh(glm::vec3(0.0F), glm::vec3(width, 1.2F * height, width)), tank)) return 2;
  if (!fluid->add_block(glm::vec3(0.0F), glm::vec3(width, height, width))) return 2;
  const double expected = d.rest_density * std::fabs(d.gravity.y) * (height - d.particle_radius);
  // The divergence solve's stiffness is pressure too (the velocity it removes is the one the density
  // solve left): its share of the bottom layer's, in the same units, beside the density solve's.
  std::printf("t,mean_speed,bottom_pressure_ratio,bottom_divergence_pressure_ratio,mean_density,height,pressure_iterations\n");
  const int reports = static_cast<int>(std::lround(seconds / 0.25));
  // The bottom layer's mean pressure (the density solve's, and the divergence solve's beside it).
  const int div_column = fluid->store().find_column("dfsph_divergence_stiffness");
  const auto bottom_layer = [&](double& p, double& p_div) {
    const auto& st = fluid->store();
    int count = 0;
    p = p_div = 0.0;
    for (std::size_t i = 0; i < st.size(); ++i) {
      if (st.column(Column::PositionY)[i] >= s) continue;
      p += fluid->pressure()[i];
      if (div_column >= 0) {
        const double r = fluid->density()[i];
        p_div += st.column_data(static_cast<std::size_t>(div_column))[i] * r * r / d.rest_density;
      }
      ++count;
    }
    p /= std::max(count, 1) * expected;
    p_div /= std::max(count, 1) * expected;
  };
  for (int k = 1; k <= reports; ++k) {
    // To 0.05 s before the report, then CFL steps (none shortened to land) past it, the pressures
    // averaged over those steps: one step's pressure includes its density correction, which grows as
    // 1 / dt^2, so a single (and a short landing) step reads high or low.
    const double report = 0.25 * k;
    if (auto ok = fluid->advance(report - 0.05 - fluid->stats().time); !ok) {
      std::fprintf(stderr, "%s\n", ok.error().message.c_str());
      return 3;
    }
    double bottom = 0.0, bottom_div = 0.0;
    int steps = 0;
    while (fluid->stats().time < report - 1.0e-9) {
      if (auto ok = fluid->step(); !ok) {
        std::fprintf(stderr, "%s\n", ok.error().message.c_str());
        return 3;
      }
      double p = 0.0, p_div = 0.0;
      bottom_layer(p, p_div);
      bottom += p;
      bottom_div += p_div;
      ++steps;
    }
    const auto& st = fluid->store();
    double speed = 0.0, rho = 0.0, top = 0.0;
    for (std::size_t i = 0; i < st.size(); ++i) {
      speed += std::hypot(st.column(Column::VelocityX)[i], st.column(Column::VelocityY)[i], st.column(Column::VelocityZ)[i]);
      rho += fluid->density()[i];
      top = std::max<double>(top, st.column(Column::PositionY)[i]);
    }
    const double n = static_cast<double>(st.size());
    std::printf("%.3f,%.6f,%.4f,%.4f,%.3f,%.5f,%d\n", fluid->stats().time, speed / n, bottom / std::max(steps, 1),
                bottom_div / std::max(steps, 1), rho / n, top + d.particle_radius, fluid->stats().pressure_iterations);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  std::vector<std::string> positional;
  double shift = 0.0, seconds = 5.0;
  int footprint = 10;
  float tolerance = 1.0e-4F, xsph = 0.1F;
  bool jacobi = false;
  FluidDesc base;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--shift" && has_value) {
      shift = std::atof(argv[++i]);
    } else if (arg == "--seconds" && has_value) {
      seconds = std::atof(argv[++i]);
    } else if (arg == "--footprint" && has_value) {
      footprint = std::atoi(argv[++i]);
    } else if (arg == "--tolerance" && has_value) {
      tolerance = static_cast<float>(std::atof(argv[++i]));
    } else if (arg == "--xsph" && has_value) {
      xsph = static_cast<float>(std::atof(argv[++i]));
    } else if (arg == "--solver" && has_value) {
      if (!solver_from_string(argv[++i], base.solver)) {
        std::fprintf(stderr, "--solver: expected mueller2003, becker2007 or dfsph\n");
        return 2;
      }
    } else if (arg == "--tait" && has_value) {
      base.tait_stiffness = static_cast<float>(std::atof(argv[++i]));
    } else if (arg == "--viscosity" && has_value) {
      base.viscosity = static_cast<float>(std::atof(argv[++i]));
    } else if (arg == "--jacobi") {
      jacobi = true;
    } else {
      positional.push_back(arg);
    }
  }
  if (mode == "dam-break") return dam_break(positional.empty() ? "scenes/fluid-dam-break.json" : positional[0], shift);
  if (mode == "hydrostatic") {
    const int layers = positional.empty() ? 100 : std::atoi(positional[0].c_str());
    if (layers < 2 || layers > 1000 || footprint < 2 || footprint > 200) {
      std::fprintf(stderr, "hydrostatic: expected 2 .. 1000 layers and a footprint of 2 .. 200\n");
      return 2;
    }
    return hydrostatic(layers, footprint, seconds, tolerance, xsph, jacobi, base);
  }
  std::fprintf(stderr,
               "usage: kinema_sph_validation dam-break [SCENE] [--shift T]\n"
               "       kinema_sph_validation hydrostatic [LAYERS] [--seconds S] [--footprint N] [--tolerance E] [--xsph C] [--jacobi]\n"
               "                                         [--solver mueller2003|becker2007|dfsph] [--tait B] [--viscosity NU]\n");
  return 2;
}

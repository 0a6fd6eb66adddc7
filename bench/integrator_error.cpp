// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The lecture's point that a smaller dt is more precise, measured: a point mass thrown with drag
// (m = 1 kg, v0 = (4, 6) m/s, gravity, linear drag k = 1.5 N s/m) is integrated for 1 s with each
// integrator at dt = 1/4 ... 1/1024 s, and its position compared with the exact solution
//   v(t) = v_inf + (v0 - v_inf) e^(-k t / m),  x(t) = v_inf t + (v0 - v_inf) m / k (1 - e^(-k t / m)),
// with v_inf = m g / k. Prints CSV: integrator,dt,error (metres). scripts/plot-integrator-error.mjs
// draws docs/img/integrator-error.svg from it.
#include <cmath>
#include <cstdio>

#include "kinema/particles/integrate.h"

using namespace kinema::particles;

int main() {
  const double m = 1.0, k = 1.5, g = -9.81, T = 1.0;
  const double v0x = 4.0, v0y = 6.0;
  const double e = std::exp(-k * T / m);
  const double vinf_y = m * g / k;
  const double exact_x = v0x * m / k * (1.0 - e);
  const double exact_y = vinf_y * T + (v0y - vinf_y) * m / k * (1.0 - e);
  std::printf("integrator,dt,error\n");
  for (Integrator integrator : {Integrator::ExplicitEuler, Integrator::SemiImplicitEuler, Integrator::VelocityVerlet, Integrator::Rk4}) {
    for (int steps = 4; steps <= 1024; steps *= 2) {
      ParticleStore s = ParticleStore::create(1).value();
      s.spawn(1);
      s.column(Column::VelocityX)[0] = static_cast<float>(v0x);
      s.column(Column::VelocityY)[0] = static_cast<float>(v0y);
      s.column(Column::Mass)[0] = static_cast<float>(m);
      Forces f;
      f.gravity = {0.0F, static_cast<float>(g), 0.0F};
      f.linear_drag = static_cast<float>(k);
      const float dt = static_cast<float>(T / steps);
      for (int i = 0; i < steps; ++i) integrate(s, f, integrator, dt);
      const double ex = s.column(Column::PositionX)[0] - exact_x, ey = s.column(Column::PositionY)[0] - exact_y;
      std::printf("%s,%.9g,%.6g\n", to_string(integrator), T / steps, std::sqrt(ex * ex + ey * ey));
    }
  }
  return 0;
}

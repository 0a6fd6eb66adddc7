// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "curve_sample_hash.h"

#include <cstring>

#include "kinema/curve/arc_length.h"
#include "kinema/curve/bspline.h"
#include "kinema/curve/catmull_rom.h"
#include "kinema/curve/spline.h"

namespace kinema::testing {

namespace {
struct Fnv1a {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  void mix(double x) {
    unsigned char b[8];
    std::memcpy(b, &x, 8);
    for (unsigned char c : b) h = (h ^ c) * 0x100000001b3ULL;
  }
  void mix(const Vec3& v) {
    mix(v.x);
    mix(v.y);
    mix(v.z);
  }
};
}  // namespace

std::uint64_t curve_sample_hash() {
  using namespace kinema::curve;
  const std::vector<Vec3> pts{{0, 0, 0}, {1, 2, 0.5}, {3, 2.5, -1}, {4, 0.5, 2}, {6, 1, 0}, {7, 3, 1}};
  const auto bez = BezierCurve<3>::create(pts);
  const CubicBezier<3> cubic(pts[0], pts[1], pts[2], pts[3]);
  const auto cr = CatmullRomSpline<3>::create(pts, 0.5);
  const auto bs = BSpline<3>::uniform(3, pts);
  const auto nat = interpolating_spline<3>(pts, Continuity::kC2);
  Fnv1a f;
  for (int i = 0; i <= 1000; ++i) {
    const double t = i / 1000.0;
    f.mix(bez->evaluate(t));
    f.mix(bez->derivative(t));
    f.mix(cubic.evaluate(t));
    f.mix(cr->evaluate(cr->domain().at_fraction(t)));
    f.mix(bs->evaluate(bs->domain().at_fraction(t)));
    f.mix(nat->evaluate(nat->domain().at_fraction(t)));
  }
  f.mix(bez->arc_length());
  f.mix(cubic.arc_length());      // the quartic-speed path (f64x2 in wasm)
  f.mix(cubic.arc_length(1e-6));
  f.mix(arc_length(*cr));
  const ArcLengthTable<CatmullRomSpline<3>> table(*cr);
  for (int i = 0; i <= 100; ++i) f.mix(table.parameter_at_fraction(i / 100.0));
  return f.h;
}

}  // namespace kinema::testing

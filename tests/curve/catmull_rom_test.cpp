// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/catmull_rom.h"

#include <gtest/gtest.h>

#include <cmath>

#include "curve/test_curves.h"
#include "kinema/core/random.h"

namespace kinema::curve {
namespace {

using testing::expect_near;

// Barry and Goldman's pyramid, evaluated directly as in Yuksel et al. 2011, eq. (2)-(3): the
// reference the Hermite form must reproduce.
Vec2 barry_goldman(const Vec2& p0, const Vec2& p1, const Vec2& p2, const Vec2& p3, double alpha, double s) {
  const double t0 = 0.0;
  const double t1 = t0 + std::pow(glm::length(p1 - p0), alpha);
  const double t2 = t1 + std::pow(glm::length(p2 - p1), alpha);
  const double t3 = t2 + std::pow(glm::length(p3 - p2), alpha);
  const double t = t1 + s * (t2 - t1);
  const Vec2 a1 = (t1 - t) / (t1 - t0) * p0 + (t - t0) / (t1 - t0) * p1;
  const Vec2 a2 = (t2 - t) / (t2 - t1) * p1 + (t - t1) / (t2 - t1) * p2;
  const Vec2 a3 = (t3 - t) / (t3 - t2) * p2 + (t - t2) / (t3 - t2) * p3;
  const Vec2 b1 = (t2 - t) / (t2 - t0) * a1 + (t - t0) / (t2 - t0) * a2;
  const Vec2 b2 = (t3 - t) / (t3 - t1) * a2 + (t - t1) / (t3 - t1) * a3;
  return (t2 - t) / (t2 - t1) * b1 + (t - t1) / (t2 - t1) * b2;
}

TEST(CatmullRomSpline, PassesThroughEveryPoint) {
  const auto pts = testing::zigzag();
  for (double alpha : {0.0, 0.5, 1.0})
    for (bool closed : {false, true}) {
      const auto c = CatmullRomSpline<2>::create(pts, alpha, closed);
      ASSERT_TRUE(c);
      EXPECT_EQ(c->segment_count(), closed ? pts.size() : pts.size() - 1);
      for (std::size_t i = 0; i < pts.size(); ++i) expect_near<2>(c->evaluate(static_cast<double>(i)), pts[i], 1e-12);
    }
}

TEST(CatmullRomSpline, EqualsTheBarryGoldmanPyramid) {
  Pcg32 rng(21, 1);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Vec2> p;
    for (int i = 0; i < 4; ++i) p.push_back({rng.uniform(-5, 5), rng.uniform(-5, 5)});
    for (double alpha : {0.0, 0.25, 0.5, 1.0}) {
      const auto c = CatmullRomSpline<2>::create(p, alpha);
      for (double s = 0.0; s <= 1.0; s += 0.125)
        expect_near<2>(c->evaluate(1.0 + s), barry_goldman(p[0], p[1], p[2], p[3], alpha, s), 1e-9);
    }
  }
}

// Does the polyline through many samples of segment 1 (p1 to p2) cross itself?
bool middle_segment_self_intersects(const CatmullRomSpline<2>& c) {
  std::vector<Vec2> s;
  for (int i = 0; i <= 400; ++i) s.push_back(c.evaluate(1.0 + i / 400.0));
  auto cross = [](Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; };
  for (std::size_t i = 0; i + 1 < s.size(); ++i)
    for (std::size_t j = i + 2; j + 1 < s.size(); ++j) {
      const Vec2 r = s[i + 1] - s[i], q = s[j + 1] - s[j], d = s[j] - s[i];
      const double den = cross(r, q);
      if (den == 0.0) continue;
      const double a = cross(d, q) / den, b = cross(d, r) / den;
      if (a > 0.0 && a < 1.0 && b > 0.0 && b < 1.0) return true;
    }
  return false;
}

// The configuration of Yuksel et al. 2011, Figure 1: a short segment between two long ones.
// Uniform parametrisation overshoots into a loop; centripetal parametrisation cannot form a cusp or
// self-intersection within a segment (their Theorem 1).
TEST(CatmullRomSpline, CentripetalHasNoCuspOnTheExampleOfYukselEtAl) {
  const std::vector<Vec2> p{{-3, -1}, {0, 0}, {0.5, 0}, {3.5, -1}};
  const auto uniform = CatmullRomSpline<2>::create(p, 0.0);
  const auto centripetal = CatmullRomSpline<2>::create(p, 0.5);
  EXPECT_TRUE(middle_segment_self_intersects(*uniform));
  EXPECT_FALSE(middle_segment_self_intersects(*centripetal));
  double min_speed = 1e300;
  for (int i = 0; i <= 1000; ++i) min_speed = std::min(min_speed, glm::length(centripetal->derivative(1.0 + i / 1000.0)));
  EXPECT_GT(min_speed, 0.05);
}

TEST(CatmullRomSpline, CentripetalNeverSelfIntersectsWithinASegment) {
  Pcg32 rng(22, 1);
  int uniform_loops = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Vec2> p;
    for (int i = 0; i < 4; ++i) p.push_back({rng.uniform(-1, 1), rng.uniform(-1, 1)});
    EXPECT_FALSE(middle_segment_self_intersects(*CatmullRomSpline<2>::create(p, 0.5))) << "trial " << trial;
    uniform_loops += middle_segment_self_intersects(*CatmullRomSpline<2>::create(p, 0.0));
  }
  EXPECT_GT(uniform_loops, 0);  // the property is not vacuous on this sample
}

TEST(CatmullRomSpline, BasisWeightsReproduceTheCurveAndSumToOne) {
  const auto pts = testing::zigzag();
  for (double alpha : {0.0, 0.5, 1.0})
    for (bool closed : {false, true}) {
      const auto c = CatmullRomSpline<2>::create(pts, alpha, closed);
      std::vector<double> w(pts.size());
      for (double u = 0.0; u <= c->domain().end; u += 0.1) {
        c->basis(u, w);
        Vec2 sum(0.0);
        double total = 0.0;
        for (std::size_t j = 0; j < pts.size(); ++j) {
          sum += w[j] * pts[j];
          total += w[j];
        }
        EXPECT_NEAR(total, 1.0, 1e-12);
        expect_near<2>(sum, c->evaluate(u), 1e-11);
      }
    }
}

TEST(CatmullRomSpline, IsC1OverItsKnots) {
  const auto c = CatmullRomSpline<2>::create(testing::zigzag(), 0.5);
  const auto s = c->to_bezier_spline();
  EXPECT_EQ(s.claimed_continuity(), Continuity::kC1);
  const auto joints = measure_continuity(s);
  ASSERT_EQ(joints.size(), 4u);
  for (const auto& j : joints) {
    EXPECT_GE(static_cast<int>(j.achieved), 1) << "joint at " << j.u << " tangent gap " << j.tangent_gap;
    EXPECT_TRUE(j.g1);
  }
}

TEST(CatmullRomSpline, RejectsRepeatedPointsWhenTheyWouldGiveAZeroKnotInterval) {
  const std::vector<Vec2> p{{0, 0}, {1, 1}, {1, 1}, {2, 0}};
  const auto bad = CatmullRomSpline<2>::create(p, 0.5);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("points 1 and 2"), std::string::npos) << bad.error().message;
  EXPECT_TRUE(CatmullRomSpline<2>::create(p, 0.0));
  EXPECT_FALSE(CatmullRomSpline<2>::create(p, 1.5));
}

}  // namespace
}  // namespace kinema::curve

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/bezier.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "curve/test_curves.h"
#include "kinema/core/random.h"

namespace kinema::curve {
namespace {

using testing::expect_near;
using testing::lecture_bezier_points;

// The lecture's worked example at u = 0.2.
TEST(Bernstein, ReproducesTheLecturesBasisValuesAtTwoTenths) {
  EXPECT_NEAR(bernstein(3, 0, 0.2), 0.512, 1e-15);
  EXPECT_NEAR(bernstein(3, 1, 0.2), 0.384, 1e-15);
  EXPECT_NEAR(bernstein(3, 2, 0.2), 0.096, 1e-15);
  EXPECT_NEAR(bernstein(3, 3, 0.2), 0.008, 1e-15);
  EXPECT_EQ(bernstein(3, 0, 0.0), 1.0);
  EXPECT_EQ(bernstein(3, 3, 0.0), 0.0);
}

TEST(BezierCurve, ReproducesTheLecturesPointAtTwoTenths) {
  const auto c = BezierCurve<2>::create(lecture_bezier_points());
  ASSERT_TRUE(c);
  expect_near<2>(c->evaluate(0.2), {140.352, 200.96}, 1e-12);
  expect_near<2>(c->evaluate_bernstein(0.2), {140.352, 200.96}, 1e-12);
  const CubicBezier<2> fast(lecture_bezier_points()[0], lecture_bezier_points()[1], lecture_bezier_points()[2],
                            lecture_bezier_points()[3]);
  expect_near<2>(fast.evaluate(0.2), {140.352, 200.96}, 1e-12);
}

TEST(BezierCurve, PassesThroughEndPoints) {
  const auto c = BezierCurve<2>::create(lecture_bezier_points());
  EXPECT_EQ(c->evaluate(0.0), Vec2(100, 260));
  EXPECT_EQ(c->evaluate(1.0), Vec2(404, 260));
}

TEST(Bernstein, FormsAPartitionOfUnityForEveryDegree) {
  for (int n = 1; n <= 12; ++n)
    for (double u = 0.0; u <= 1.0; u += 0.05) {
      double sum = 0.0;
      std::vector<double> all(static_cast<std::size_t>(n) + 1);
      bernstein_all(n, u, all);
      for (int i = 0; i <= n; ++i) {
        const double b = bernstein(n, i, u);
        EXPECT_GE(b, 0.0);
        EXPECT_NEAR(all[static_cast<std::size_t>(i)], b, 1e-14);
        sum += b;
      }
      EXPECT_NEAR(sum, 1.0, 1e-13) << "n " << n << " u " << u;
    }
}

std::vector<Vec2> random_points(Pcg32& rng, int count) {
  std::vector<Vec2> p;
  for (int i = 0; i < count; ++i) p.push_back({rng.uniform(-10, 10), rng.uniform(-10, 10)});
  return p;
}

TEST(BezierCurve, DeCasteljauEqualsBernsteinForm) {
  Pcg32 rng(11, 1);
  for (int n = 1; n <= 10; ++n) {
    const auto c = BezierCurve<2>::create(random_points(rng, n + 1));
    for (double u = 0.0; u <= 1.0; u += 0.0625) expect_near<2>(c->evaluate(u), c->evaluate_bernstein(u), 1e-11);
  }
}

// Every point of the curve lies in the convex hull of its control points.
TEST(BezierCurve, StaysInsideTheConvexHullOfItsControlPoints) {
  Pcg32 rng(12, 1);
  for (int trial = 0; trial < 20; ++trial) {
    auto pts = random_points(rng, 6);
    const auto c = BezierCurve<2>::create(pts);
    // Andrew's monotone chain for the hull, counter-clockwise.
    std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); };
    std::vector<Vec2> hull;
    for (int pass = 0; pass < 2; ++pass) {
      const std::size_t start = hull.size();
      for (const Vec2& p : pts) {
        while (hull.size() >= start + 2 && cross(hull[hull.size() - 2], hull.back(), p) <= 0) hull.pop_back();
        hull.push_back(p);
      }
      hull.pop_back();
      std::reverse(pts.begin(), pts.end());
    }
    for (double u = 0.0; u <= 1.0; u += 0.01) {
      const Vec2 q = c->evaluate(u);
      for (std::size_t i = 0; i < hull.size(); ++i)
        EXPECT_GE(cross(hull[i], hull[(i + 1) % hull.size()], q), -1e-9);
    }
  }
}

TEST(BezierCurve, SplitHalvesTraceTheOriginal) {
  const auto c = BezierCurve<2>::create(lecture_bezier_points());
  const auto [left, right] = c->split(0.3);
  for (double s = 0.0; s <= 1.0; s += 0.1) {
    expect_near<2>(left.evaluate(s), c->evaluate(0.3 * s), 1e-10);
    expect_near<2>(right.evaluate(s), c->evaluate(0.3 + 0.7 * s), 1e-10);
  }
}

TEST(BezierCurve, DegreeElevationKeepsTheCurve) {
  const auto c = BezierCurve<2>::create(lecture_bezier_points());
  const auto e = c->elevate().elevate();
  EXPECT_EQ(e.degree(), 5);
  for (double u = 0.0; u <= 1.0; u += 0.05) expect_near<2>(e.evaluate(u), c->evaluate(u), 1e-10);
}

TEST(BezierCurve, DerivativeCurveIsTheDerivative) {
  Pcg32 rng(13, 1);
  const auto c = BezierCurve<2>::create(random_points(rng, 6));
  const auto d = c->derivative_curve();
  EXPECT_EQ(d.degree(), 4);
  for (double u = 0.05; u < 1.0; u += 0.1) {
    const Vec2 fd = testing::central_difference([&](double x) { return c->evaluate(x); }, u);
    expect_near<2>(d.evaluate(u), fd, 1e-6);
    expect_near<2>(c->derivative(u), d.evaluate(u), 1e-10);
    const Vec2 fd2 = testing::central_difference([&](double x) { return c->derivative(x); }, u);
    expect_near<2>(c->second_derivative(u), fd2, 1e-5);
  }
}

TEST(BezierCurve, BoundingBoxIsTightAroundTheCurveNotThePolygon) {
  const auto c = BezierCurve<2>::create(lecture_bezier_points());
  const Box<2> box = c->bounding_box();
  Vec2 lo(1e300), hi(-1e300);
  for (int i = 0; i <= 200000; ++i) {
    const Vec2 p = c->evaluate(i / 200000.0);
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  expect_near<2>(box.min, lo, 1e-6);
  expect_near<2>(box.max, hi, 1e-6);
  EXPECT_GT(box.min.y, 85.0);  // the polygon reaches y = 85, the curve does not
  EXPECT_LE(box.min.y, lo.y);
  EXPECT_GE(box.max.y, hi.y);
}

TEST(BezierCurve, ClosestPointAgreesWithDenseSampling) {
  Pcg32 rng(14, 1);
  const auto c = BezierCurve<2>::create(lecture_bezier_points());
  for (int trial = 0; trial < 20; ++trial) {
    const Vec2 p(rng.uniform(50, 450), rng.uniform(50, 400));
    const auto cp = c->closest_point(p);
    double best = 1e300;
    for (int i = 0; i <= 20000; ++i) best = std::min(best, glm::length(c->evaluate(i / 20000.0) - p));
    EXPECT_LE(cp.distance, best + 1e-9);
    EXPECT_NEAR(cp.distance, best, 1e-3);
    EXPECT_NEAR(glm::length(cp.point - p), cp.distance, 1e-12);
  }
}

TEST(BezierCurve, ArcLengthOfAStraightCurveIsItsChord) {
  // Control points on one line, unevenly spaced: the speed varies but the length is the chord.
  const auto c = BezierCurve<2>::create({{0, 0}, {1, 1}, {2.5, 2.5}, {3, 3}});
  EXPECT_NEAR(c->arc_length(), 3.0 * std::sqrt(2.0), 1e-12);
  const CubicBezier<3> line(Vec3(0, 0, 0), Vec3(0.2, 0.4, 0.6), Vec3(0.9, 1.8, 2.7), Vec3(1, 2, 3));
  EXPECT_NEAR(line.arc_length(), std::sqrt(14.0), 1e-12);
}

TEST(BezierCurve, ArcLengthOfAParabolaMatchesTheClosedForm) {
  // (u, u^2) for u in [0, 1]: length (2 sqrt 5 + asinh 2) / 4.
  const auto c = BezierCurve<2>::create({{0, 0}, {0.5, 0}, {1, 1}});
  const double exact = (2.0 * std::sqrt(5.0) + std::asinh(2.0)) / 4.0;
  EXPECT_NEAR(c->arc_length(), exact, 1e-12 * exact);
  EXPECT_NEAR(c->arc_length(0.0, 0.5) + c->arc_length(0.5, 1.0), exact, 1e-12 * exact);
}

TEST(CubicBezier, FastArcLengthAgreesWithTheGeneralIntegrator) {
  Pcg32 rng(15, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const auto p = random_points(rng, 4);
    const CubicBezier<2> fast(p[0], p[1], p[2], p[3]);
    const auto general = BezierCurve<2>::create(p);
    const double reference = general->arc_length(1e-13);
    EXPECT_NEAR(fast.arc_length(), reference, 1e-10 * reference);
    EXPECT_NEAR(fast.arc_length(1e-6), reference, 1e-6 * reference);
  }
}

TEST(CubicBezier, BatchAndUniformSamplingEqualSingleEvaluation) {
  const auto p = lecture_bezier_points();
  const CubicBezier<2> c(p[0], p[1], p[2], p[3]);
  const auto slow = BezierCurve<2>::create(p);
  std::vector<double> u;
  for (int i = 0; i <= 100; ++i) u.push_back(i / 100.0);
  std::vector<Vec2> out(u.size()), uni(u.size());
  c.evaluate(u, out);
  c.sample_uniform(uni);
  for (std::size_t i = 0; i < u.size(); ++i) {
    EXPECT_EQ(out[i], c.evaluate(u[i]));
    expect_near<2>(uni[i], slow->evaluate(u[i]), 1e-10);
    expect_near<2>(c.derivative(u[i]), slow->derivative(u[i]), 1e-10);
  }
}

TEST(BezierCurve, RejectsTooFewOrNonFinitePoints) {
  EXPECT_FALSE(BezierCurve<2>::create({{0, 0}}));
  const auto bad = BezierCurve<2>::create({{0, 0}, {std::nan(""), 1}});
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("control point 1"), std::string::npos);
}

}  // namespace
}  // namespace kinema::curve

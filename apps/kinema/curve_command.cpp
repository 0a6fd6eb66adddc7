// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "curve_command.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>

#include <nlohmann/json.hpp>

#include "kinema/curve/arc_length.h"
#include "kinema/curve/bezier.h"
#include "kinema/curve/bspline.h"
#include "kinema/curve/catmull_rom.h"
#include "kinema/curve/linear.h"
#include "kinema/curve/polynomial.h"
#include "kinema/curve/spline.h"
#include "parse.h"

namespace kinema::cli {

namespace {

using curve::Domain;

constexpr const char* kCurveHelp = R"(Evaluates a curve at parameters and prints JSON: {"type": ..., "domain": [a, b],
"parameters": [...], "points": [[x, y], ...]} with one point per parameter, in order.

Types, their points and their parameter domain:
  linear       --points "t:x,y t:x,y ..." keys at increasing times; --at takes times in
               [t_first, t_last]. The lecture's formula P = P1 (t2-t)/(t2-t1) + P2 (t-t1)/(t2-t1).
  polynomial   --coefficients a,b,c,... for y = a + bx + cx^2 + ... (any x), or --points "x,y ..."
               for the interpolating polynomial (least squares with --degree D). --at takes any x;
               each point printed is [x, y(x)]. --arc-length measures over [min x, max x] of the
               points.
  bezier       --points are the n + 1 control points of one Bezier curve of degree n; u in [0, 1].
               With --continuity C0|C1|C2 they are the 3k + 1 points of a piecewise cubic polygon
               made C0, C1 or C2; u in [0, k].
  hermite      --points p_0..p_n and --tangents m_0..m_n (dc/du at each point): a C1 piecewise
               Hermite spline; u in [0, n], u = i + s in segment i.
  catmull-rom  through all --points p_0..p_n, --alpha 0 uniform, 0.5 centripetal (default), 1
               chordal; u in [0, n] ([0, n + 1] with --closed), u = i + s from p_i to p_i+1.
  bspline      --degree p (default 3) over --knots k_0..k_(n+p) (n points; default uniform
               0, 1, 2, ..., or --clamped); u in the knot domain [k_p, k_n].

With --arc-length the parameters are fractions in [0, 1] of the total length: equal steps are
equal distances along the curve. Points are 2D (x,y) or 3D (x,y,z), all alike.
Bad input prints an error naming the argument and exits with status 2.)";

template <int D>
VecN<D> to_vec(const std::vector<double>& p) {
  VecN<D> v(0.0);
  for (int k = 0; k < D; ++k) v[k] = p[static_cast<std::size_t>(k)];
  return v;
}

template <int D>
std::vector<VecN<D>> to_vecs(const std::vector<std::vector<double>>& p) {
  std::vector<VecN<D>> out;
  for (const auto& q : p) out.push_back(to_vec<D>(q));
  return out;
}

// Any curve behind one face, for the command's single code path.
template <int D>
struct AnyCurve {
  Domain dom;
  std::function<VecN<D>(double)> value;
  std::function<VecN<D>(double)> slope;
  Domain domain() const { return dom; }
  VecN<D> evaluate(double u) const { return value(u); }
  VecN<D> derivative(double u) const { return slope(u); }
};

template <class C, int D = 2>
AnyCurve<D> wrap(C curve) {
  auto shared = std::make_shared<C>(std::move(curve));
  return {shared->domain(), [shared](double u) { return shared->evaluate(u); },
          [shared](double u) { return shared->derivative(u); }};
}

// Which argument a library error is about, so that the message names it.
std::string argument_of(const std::string& message) {
  if (message.find("knot") != std::string::npos) return "--knots";
  if (message.find("tangent") != std::string::npos) return "--tangents";
  if (message.find("alpha must") != std::string::npos) return "--alpha";
  if (message.find("degree must") != std::string::npos || message.find("degree 0") != std::string::npos)
    return "--degree";
  return "--points";
}

template <int D, class R>
Result<AnyCurve<D>> wrap_result(R r) {
  if (!r) return fail(argument_of(r.error().message) + ": " + r.error().message);
  return wrap<std::decay_t<decltype(*r)>, D>(std::move(*r));
}

template <int D>
Result<AnyCurve<D>> build(const CurveOptions& o, const std::vector<std::vector<double>>& raw) {
  const auto pts = to_vecs<D>(raw);
  const std::string& t = o.type;
  if (t == "bezier") {
    if (o.continuity.empty()) return wrap_result<D>(curve::BezierCurve<D>::create(pts));
    curve::Continuity c;
    if (o.continuity == "C0") c = curve::Continuity::kC0;
    else if (o.continuity == "C1") c = curve::Continuity::kC1;
    else if (o.continuity == "C2") c = curve::Continuity::kC2;
    else return fail("--continuity: expected C0, C1 or C2, got \"" + o.continuity + "\"");
    return wrap_result<D>(curve::cubic_bezier_spline<D>(pts, c));
  }
  if (t == "hermite") {
    if (o.tangents.empty()) return fail("--tangents: a Hermite spline needs one tangent per point");
    auto tan = parse_points(o.tangents);
    if (!tan) return fail("--tangents: " + tan.error().message);
    if (!tan->empty() && tan->front().size() != static_cast<std::size_t>(D))
      return fail("--tangents: tangents must have as many coordinates as the points (" + std::to_string(D) + ")");
    if (tan->size() != pts.size())
      return fail("--tangents: " + std::to_string(pts.size()) + " points need " + std::to_string(pts.size()) +
                  " tangents, got " + std::to_string(tan->size()));
    return wrap_result<D>(curve::hermite_spline<D>(pts, to_vecs<D>(*tan)));
  }
  if (t == "catmull-rom") return wrap_result<D>(curve::CatmullRomSpline<D>::create(pts, o.alpha, o.closed));
  if (t == "bspline") {
    if (!o.knots.empty()) {
      auto k = parse_number_list(o.knots);
      if (!k) return fail("--knots: " + k.error().message);
      return wrap_result<D>(curve::BSpline<D>::create(o.degree, pts, *k));
    }
    return wrap_result<D>(o.clamped ? curve::BSpline<D>::clamped(o.degree, pts) : curve::BSpline<D>::uniform(o.degree, pts));
  }
  return fail("unknown curve type \"" + t + "\"");
}

nlohmann::ordered_json to_json(const double* v, int d) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (int k = 0; k < d; ++k) a.push_back(for_output(v[k]));
  return a;
}

// Parameters are checked against the domain unless `any_parameter` (polynomials are defined for every
// x); arc length needs a finite domain, which a polynomial given by coefficients lacks.
enum class Bounds { kDomain, kAnyParameter, kUnbounded };

template <int D>
int evaluate_and_print(const CurveOptions& o, const AnyCurve<D>& c, const std::vector<double>& at, Bounds bounds) {
  const bool unbounded = bounds == Bounds::kUnbounded;
  const Domain dom = c.domain();
  std::vector<double> params;
  std::unique_ptr<curve::ArcLengthTable<AnyCurve<D>>> table;
  if (o.arc_length) {
    if (unbounded) {
      std::cerr << "kinema curve: --arc-length: a polynomial given by --coefficients has no finite domain; give --points\n";
      return 2;
    }
    table = std::make_unique<curve::ArcLengthTable<AnyCurve<D>>>(c, 256);
    if (!std::isfinite(table->length())) {
      std::cerr << "kinema curve: --points: the curve's length overflows (coordinates too large to measure)\n";
      return 2;
    }
  }
  for (std::size_t i = 0; i < at.size(); ++i) {
    const double u = at[i];
    if (o.arc_length) {
      if (!(u >= 0.0 && u <= 1.0)) {
        std::cerr << "kinema curve: --at: item " << i << " (" << u
                  << ") is outside [0, 1]; with --arc-length parameters are fractions of the length\n";
        return 2;
      }
      params.push_back(table->parameter_at_fraction(u));
    } else {
      if (bounds == Bounds::kDomain && !dom.contains(u)) {
        std::cerr << "kinema curve: --at: item " << i << " (" << u << ") is outside the domain [" << dom.begin << ", "
                  << dom.end << "] of this " << o.type << " curve\n";
        return 2;
      }
      params.push_back(u);
    }
  }
  nlohmann::ordered_json out;
  out["type"] = o.type;
  if (!unbounded) out["domain"] = {for_output(dom.begin), for_output(dom.end)};
  if (o.arc_length) out["length"] = for_output(table->length());
  nlohmann::ordered_json ps = nlohmann::ordered_json::array(), us = nlohmann::ordered_json::array(),
                         ds = nlohmann::ordered_json::array();
  for (double u : params) {
    const VecN<D> p = c.evaluate(u);
    ps.push_back(to_json(&p[0], D));
    us.push_back(for_output(u));
    if (o.derivatives) {
      const VecN<D> d = c.derivative(u);
      ds.push_back(to_json(&d[0], D));
    }
  }
  out["parameters"] = us;
  out["points"] = ps;
  if (o.derivatives) out["derivatives"] = ds;
  std::cout << out.dump() << "\n";
  return 0;
}

int error(const std::string& message) {
  std::cerr << "kinema curve: " << message << "\n";
  return 2;
}

}  // namespace

CLI::App* add_curve_command(CLI::App& app, CurveOptions& o) {
  CLI::App* cmd = app.add_subcommand("curve", "Evaluate a curve or spline at parameters and print JSON");
  cmd->footer(kCurveHelp);
  cmd->add_option("type", o.type, "linear | polynomial | bezier | hermite | catmull-rom | bspline")
      ->required()
      ->check(CLI::IsMember({"linear", "polynomial", "bezier", "hermite", "catmull-rom", "bspline"}));
  cmd->add_option("--points", o.points, "Points \"x,y[,z] x,y[,z] ...\" (linear: \"t:x,y ...\")");
  cmd->add_option("--tangents", o.tangents, "hermite: one tangent per point, \"x,y ...\"");
  cmd->add_option("--alpha", o.alpha, "catmull-rom: 0 uniform, 0.5 centripetal, 1 chordal")->capture_default_str();
  cmd->add_option("--degree", o.degree, "bspline degree (default 3); polynomial: least-squares degree");
  cmd->add_option("--knots", o.knots, "bspline knot vector k0,k1,... (points + degree + 1 values)");
  cmd->add_flag("--clamped", o.clamped, "bspline: clamped uniform knots (the curve starts and ends at its end points)");
  cmd->add_flag("--closed", o.closed, "catmull-rom: a closed loop");
  cmd->add_option("--continuity", o.continuity, "bezier: piecewise cubic polygon made C0, C1 or C2");
  cmd->add_option("--coefficients", o.coefficients, "polynomial: a,b,c,... of y = a + bx + cx^2 + ...");
  cmd->add_option("--at", o.at, "Parameters u1,u2,... (times for linear, x for polynomial)")->required();
  cmd->add_flag("--arc-length", o.arc_length, "Parameters are fractions of the total length (constant speed)");
  cmd->add_flag("--derivatives", o.derivatives, "Also print dc/du at each parameter");
  return cmd;
}

int run_curve_command(const CurveOptions& o) {
  auto at = parse_number_list(o.at);
  if (!at) return error("--at: " + at.error().message);

  if (o.type == "linear") {
    if (o.points.empty()) return error("--points: linear interpolation needs keys \"t:x,y t:x,y ...\"");
    auto keys = parse_timed_points(o.points);
    if (!keys) return error("--points: " + keys.error().message);
    if (keys->points.empty()) return error("--points: linear interpolation needs at least 2 keys, got 0");
    auto make = [&]<int D>() -> int {
      std::vector<curve::TimedPoint<D>> k;
      for (std::size_t i = 0; i < keys->times.size(); ++i) k.push_back({keys->times[i], to_vec<D>(keys->points[i])});
      auto c = wrap_result<D>(curve::LinearPath<D>::create(std::move(k)));
      if (!c) return error(c.error().message);
      return evaluate_and_print<D>(o, *c, *at, Bounds::kDomain);
    };
    return keys->points.front().size() == 3 ? make.template operator()<3>() : make.template operator()<2>();
  }

  if (o.type == "polynomial") {
    if (!o.coefficients.empty()) {
      auto coeffs = parse_number_list(o.coefficients);
      if (!coeffs) return error("--coefficients: " + coeffs.error().message);
      const curve::Polynomial p(*coeffs);
      AnyCurve<2> c{{-1e300, 1e300}, [p](double x) { return Vec2(x, p(x)); },
                    [d = p.derivative()](double x) { return Vec2(1.0, d(x)); }};
      return evaluate_and_print<2>(o, c, *at, Bounds::kUnbounded);
    }
    auto raw = parse_points(o.points);
    if (!raw) return error("--points: " + raw.error().message);
    if (raw->empty()) return error("--points: a polynomial needs --coefficients or at least one point");
    if (raw->front().size() != 2) return error("--points: a polynomial y(x) takes 2D points x,y");
    const auto pts = to_vecs<2>(*raw);
    auto p = o.degree_given ? curve::Polynomial::fit(pts, o.degree) : curve::Polynomial::interpolate(pts);
    if (!p) return error((o.degree_given ? "--degree: " : "--points: ") + p.error().message);
    double lo = pts[0].x, hi = pts[0].x;
    for (const auto& q : pts) lo = std::min(lo, q.x), hi = std::max(hi, q.x);
    AnyCurve<2> c{{lo, hi}, [p = *p](double x) { return Vec2(x, p(x)); },
                  [d = p->derivative()](double x) { return Vec2(1.0, d(x)); }};
    return evaluate_and_print<2>(o, c, *at, Bounds::kAnyParameter);
  }

  if (o.points.empty()) return error("--points: a " + o.type + " curve needs points \"x,y x,y ...\"");
  auto raw = parse_points(o.points);
  if (!raw) return error("--points: " + raw.error().message);
  if (raw->empty()) return error("--points: no points given");
  if (raw->front().size() == 3) {
    auto c = build<3>(o, *raw);
    if (!c) return error(c.error().message);
    return evaluate_and_print<3>(o, *c, *at, Bounds::kDomain);
  }
  auto c = build<2>(o, *raw);
  if (!c) return error(c.error().message);
  return evaluate_and_print<2>(o, *c, *at, Bounds::kDomain);
}

}  // namespace kinema::cli

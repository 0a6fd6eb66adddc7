// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// embind bindings of the curve module for the studio. A Curve2 object holds one 2D curve of any
// type; every query that returns many numbers writes them into a buffer owned by the object and
// returns a Float64Array view over wasm memory (zero copy, one boundary crossing per call). Views
// go stale when memory grows: use them at once, and ask again next frame.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "curve_sample_hash.h"
#include "kinema/curve/arc_length.h"
#include "kinema/curve/bezier.h"
#include "kinema/curve/bspline.h"
#include "kinema/curve/catmull_rom.h"
#include "kinema/curve/spline.h"

namespace kinema::web {
namespace {

using curve::Continuity;
using curve::Domain;

std::vector<Vec2> to_points(const std::vector<double>& xy) {
  std::vector<Vec2> p;
  for (std::size_t i = 0; i + 1 < xy.size(); i += 2) p.push_back({xy[i], xy[i + 1]});
  return p;
}

emscripten::val view(const std::vector<double>& v) {
  return emscripten::val(emscripten::typed_memory_view(v.size(), v.data()));
}

// A built curve behind one face: what the studio draws and queries.
struct Built {
  Domain domain;
  std::function<Vec2(double)> evaluate;
  std::function<Vec2(double)> derivative;
  std::function<void(double, std::span<double>)> basis;  // weights of the control points
  std::vector<Vec2> polygon;                              // control points as the curve uses them
  std::optional<curve::BezierSpline<2>> spline;           // for continuity, when piecewise
  Continuity claimed = Continuity::kC2;
  std::vector<double> joints;                             // joint parameters in the curve's own u
};

struct AnyCurve2 {
  const Built* b;
  Domain domain() const { return b->domain; }
  Vec2 evaluate(double u) const { return b->evaluate(u); }
  Vec2 derivative(double u) const { return b->derivative(u); }
};

template <class C>
void wire(Built& b, std::shared_ptr<C> c) {
  b.domain = c->domain();
  b.evaluate = [c](double u) { return c->evaluate(u); };
  b.derivative = [c](double u) { return c->derivative(u); };
}

}  // namespace

/// One editable 2D curve: set its type and inputs, build(), then query.
class Curve2 {
 public:
  void set_type(const std::string& type) { type_ = type; }
  /// Points as a flat array or Float64Array x0, y0, x1, y1, ...
  void set_points(const emscripten::val& xy) { points_ = to_points(emscripten::vecFromJSArray<double>(xy)); }
  void set_tangents(const emscripten::val& xy) { tangents_ = to_points(emscripten::vecFromJSArray<double>(xy)); }
  void set_alpha(double a) { alpha_ = a; }
  void set_degree(int d) { degree_ = d; }
  void set_continuity(int c) { continuity_ = c; }
  void set_closed(bool c) { closed_ = c; }
  void set_clamped(bool c) { clamped_ = c; }

  /// Builds the curve from the inputs; returns "" or the error message (and keeps the old curve).
  std::string build() {
    Built b;
    std::string error;
    auto fail_with = [&](const std::string& m) { error = m; };
    if (type_ == "bezier") {
      auto c = curve::BezierCurve<2>::create(points_);
      if (!c) fail_with(c.error().message);
      else {
        auto sp = std::make_shared<curve::BezierCurve<2>>(std::move(*c));
        wire(b, sp);
        const int n = sp->degree();
        b.basis = [n](double u, std::span<double> w) { curve::bernstein_all(n, u, w); };
        b.polygon = sp->control_points();
      }
    } else if (type_ == "bezier-spline" || type_ == "hermite") {
      Result<curve::BezierSpline<2>> s = fail("unbuilt");
      if (type_ == "bezier-spline") s = curve::cubic_bezier_spline<2>(points_, static_cast<Continuity>(continuity_));
      else s = curve::hermite_spline<2>(points_, tangents_);
      if (!s) fail_with(s.error().message);
      else {
        auto sp = std::make_shared<curve::BezierSpline<2>>(std::move(*s));
        wire(b, sp);
        // Weights of the polygon b_0..b_3k: the Bernstein functions of the segment holding u.
        const std::size_t count = 3 * sp->segment_count() + 1;
        b.basis = [sp, count](double u, std::span<double> w) {
          std::fill(w.begin(), w.end(), 0.0);
          const std::size_t i = sp->segment_at(u);
          const double s = (u - sp->breaks()[i]) / (sp->breaks()[i + 1] - sp->breaks()[i]);
          double bern[4];
          curve::bernstein_all(3, s, bern);
          for (std::size_t k = 0; k < 4 && 3 * i + k < count; ++k) w[3 * i + k] = bern[k];
        };
        for (std::size_t i = 0; i < sp->segment_count(); ++i) {
          const auto& p = sp->segment(i).control_points();
          for (std::size_t k = i == 0 ? 0 : 1; k < p.size(); ++k) b.polygon.push_back(p[k]);
        }
        b.spline = *sp;
      }
    } else if (type_ == "catmull-rom") {
      auto c = curve::CatmullRomSpline<2>::create(points_, alpha_, closed_);
      if (!c) fail_with(c.error().message);
      else {
        auto sp = std::make_shared<curve::CatmullRomSpline<2>>(std::move(*c));
        wire(b, sp);
        b.basis = [sp](double u, std::span<double> w) { sp->basis(u, w); };
        b.polygon = sp->points();
        b.spline = sp->to_bezier_spline();
      }
    } else if (type_ == "bspline") {
      auto c = clamped_ ? curve::BSpline<2>::clamped(degree_, points_) : curve::BSpline<2>::uniform(degree_, points_);
      if (!c) fail_with(c.error().message);
      else {
        auto sp = std::make_shared<curve::BSpline<2>>(std::move(*c));
        wire(b, sp);
        b.basis = [sp](double u, std::span<double> w) { sp->basis(u, w); };
        b.polygon = sp->control_points();
        b.spline = sp->to_bezier_spline();
      }
    } else {
      fail_with("unknown curve type \"" + type_ + "\"");
    }
    if (!error.empty()) return error;
    if (b.spline) b.claimed = b.spline->claimed_continuity();
    built_ = std::move(b);
    table_.reset();
    return "";
  }

  double domain_begin() const { return built_.domain.begin; }
  double domain_end() const { return built_.domain.end; }
  int basis_count() const { return static_cast<int>(built_.polygon.size()); }
  int claimed_continuity() const { return static_cast<int>(built_.claimed); }

  /// n points evenly spaced in the parameter, as x0, y0, x1, y1, ...
  emscripten::val sample(int n) {
    out_.resize(2 * static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) put(i, built_.evaluate(built_.domain.at_fraction(n > 1 ? double(i) / (n - 1) : 0.0)));
    return view(out_);
  }

  /// n points evenly spaced in arc length.
  emscripten::val sample_arc_length(int n) {
    ensure_table();
    out_.resize(2 * static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) put(i, built_.evaluate(table_->parameter_at_fraction(n > 1 ? double(i) / (n - 1) : 0.0)));
    return view(out_);
  }

  /// [x, y, dx/du, dy/du] at u.
  emscripten::val point_and_tangent(double u) {
    const Vec2 p = built_.evaluate(u), d = built_.derivative(u);
    small_ = {p.x, p.y, d.x, d.y};
    return view(small_);
  }

  double length() {
    ensure_table();
    return table_->length();
  }
  /// The parameter a fraction f of the way along the length.
  double parameter_at_fraction(double f) {
    ensure_table();
    return table_->parameter_at_fraction(f);
  }

  /// The weight of every control point at u (basisCount() numbers).
  emscripten::val basis(double u) {
    weights_.assign(built_.polygon.size(), 0.0);
    built_.basis(u, weights_);
    return view(weights_);
  }

  /// Every basis function sampled at n parameters over the domain: n rows of basisCount() numbers.
  emscripten::val basis_table(int n) {
    const std::size_t m = built_.polygon.size();
    grid_.assign(static_cast<std::size_t>(n) * m, 0.0);
    for (int i = 0; i < n; ++i)
      built_.basis(built_.domain.at_fraction(n > 1 ? double(i) / (n - 1) : 0.0),
                   std::span<double>(grid_.data() + static_cast<std::size_t>(i) * m, m));
    return view(grid_);
  }

  /// The control polygon as the curve uses it (x0, y0, ...): a C1 or C2 Bezier spline moves handles.
  emscripten::val polygon() {
    poly_.clear();
    for (const Vec2& p : built_.polygon) {
      poly_.push_back(p.x);
      poly_.push_back(p.y);
    }
    return view(poly_);
  }

  /// Seven numbers per interior joint: u, position gap, tangent gap, second-derivative gap,
  /// curvature gap, achieved continuity (-1 none, 0, 1, 2), G1 (0 or 1).
  emscripten::val joints() {
    joints_.clear();
    if (!built_.spline) return view(joints_);
    // A Catmull-Rom spline is measured over its knots, where it is C1; its joints are reported at
    // the editor's own parameter, joint i at u = i.
    const bool by_index = type_ == "catmull-rom";
    double index = 0.0;
    for (const auto& j : curve::measure_continuity(*built_.spline))
        joints_.insert(joints_.end(), {by_index ? ++index : j.u, j.position_gap, j.tangent_gap, j.second_derivative_gap, j.curvature_gap,
                                       static_cast<double>(static_cast<int>(j.achieved)), j.g1 ? 1.0 : 0.0});
    return view(joints_);
  }

 private:
  void put(int i, const Vec2& p) {
    out_[2 * static_cast<std::size_t>(i)] = p.x;
    out_[2 * static_cast<std::size_t>(i) + 1] = p.y;
  }
  void ensure_table() {
    if (!table_) table_ = std::make_unique<curve::ArcLengthTable<AnyCurve2>>(AnyCurve2{&built_}, 128);
  }

  std::string type_ = "bezier";
  std::vector<Vec2> points_, tangents_;
  double alpha_ = 0.5;
  int degree_ = 3;
  int continuity_ = 1;
  bool closed_ = false, clamped_ = false;
  Built built_;
  std::unique_ptr<curve::ArcLengthTable<AnyCurve2>> table_;
  std::vector<double> out_, small_, weights_, grid_, poly_, joints_;
};

/// The four Hermite basis functions {h00, h10, h01, h11} at s in [0, 1].
emscripten::val hermite_basis_at(double s) {
  const auto h = curve::hermite_basis(s);
  emscripten::val out = emscripten::val::array();
  for (double x : h) out.call<void>("push", x);
  return out;
}

/// The sample hash of tests/tools, as hex: equal to the native build's.
std::string sample_hash() {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(testing::curve_sample_hash()));
  return buf;
}

/// The lecture's Bezier example, through the bindings: c(u) for the four points given as 8 numbers.
emscripten::val bezier_point(const emscripten::val& xy, double u) {
  auto c = curve::BezierCurve<2>::create(to_points(emscripten::vecFromJSArray<double>(xy)));
  if (!c) return emscripten::val::null();
  const Vec2 p = c->evaluate(u);
  emscripten::val out = emscripten::val::array();
  out.call<void>("push", p.x);
  out.call<void>("push", p.y);
  return out;
}

EMSCRIPTEN_BINDINGS(kinema_curve) {
  emscripten::class_<Curve2>("Curve2")
      .constructor<>()
      .function("setType", &Curve2::set_type)
      .function("setPoints", &Curve2::set_points)
      .function("setTangents", &Curve2::set_tangents)
      .function("setAlpha", &Curve2::set_alpha)
      .function("setDegree", &Curve2::set_degree)
      .function("setContinuity", &Curve2::set_continuity)
      .function("setClosed", &Curve2::set_closed)
      .function("setClamped", &Curve2::set_clamped)
      .function("build", &Curve2::build)
      .function("domainBegin", &Curve2::domain_begin)
      .function("domainEnd", &Curve2::domain_end)
      .function("basisCount", &Curve2::basis_count)
      .function("claimedContinuity", &Curve2::claimed_continuity)
      .function("sample", &Curve2::sample)
      .function("sampleArcLength", &Curve2::sample_arc_length)
      .function("pointAndTangent", &Curve2::point_and_tangent)
      .function("length", &Curve2::length)
      .function("parameterAtFraction", &Curve2::parameter_at_fraction)
      .function("basis", &Curve2::basis)
      .function("basisTable", &Curve2::basis_table)
      .function("polygon", &Curve2::polygon)
      .function("joints", &Curve2::joints);
  emscripten::function("sampleHash", &sample_hash);
  emscripten::function("hermiteBasis", &hermite_basis_at);
  emscripten::function("bezierPoint", &bezier_point);
}

}  // namespace kinema::web

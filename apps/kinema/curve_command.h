// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// `kinema curve`: evaluates any curve of the curve module at given parameters and prints JSON.
#include <string>

#include <CLI/CLI.hpp>

namespace kinema::cli {

struct CurveOptions {
  std::string type;          ///< linear, polynomial, bezier, hermite, catmull-rom, bspline
  std::string points;        ///< "x,y x,y ..." (linear: "t:x,y ...")
  std::string tangents;      ///< hermite: one tangent per point
  std::string knots;         ///< bspline: the knot vector
  std::string coefficients;  ///< polynomial: a,b,c,... of y = a + bx + cx^2 + ...
  std::string continuity;    ///< bezier: treat points as a piecewise cubic polygon with C0, C1 or C2
  std::string at;            ///< parameters (times for linear, x for polynomial)
  double alpha = 0.5;
  int degree = 3;
  bool degree_given = false;
  bool closed = false;
  bool clamped = false;
  bool arc_length = false;
  bool derivatives = false;
};

/// Adds the `curve` subcommand to app; returns it.
CLI::App* add_curve_command(CLI::App& app, CurveOptions& options);

/// Runs the command: prints the JSON result on stdout and returns 0, or prints an error naming the
/// argument on stderr and returns 2.
int run_curve_command(const CurveOptions& options);

}  // namespace kinema::cli

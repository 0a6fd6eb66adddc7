// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Types of the embind module (emcc 3.1.6 has no --emit-tsd; kept by hand beside
// web/bindings/curve_bindings.cpp). Views returned as Float64Array live in wasm memory: read them
// at once, they go stale when memory grows.

/** An embind object: call delete() when done. */
export interface EmbindObject {
  delete(): void;
}

/** Curve types of the studio's editor. */
export type CurveType = 'bezier' | 'bezier-spline' | 'hermite' | 'catmull-rom' | 'bspline';

export interface Curve2 extends EmbindObject {
  setType(type: CurveType): void;
  /** Points x0, y0, x1, y1, ... */
  setPoints(xy: ArrayLike<number>): void;
  /** hermite: one tangent dc/du per point, x0, y0, ... */
  setTangents(xy: ArrayLike<number>): void;
  /** catmull-rom: 0 uniform, 0.5 centripetal, 1 chordal. */
  setAlpha(alpha: number): void;
  /** bspline degree, 1 or more. */
  setDegree(degree: number): void;
  /** bezier-spline: 0, 1 or 2 for C0, C1, C2. */
  setContinuity(level: number): void;
  setClosed(closed: boolean): void;
  setClamped(clamped: boolean): void;
  /** Builds from the inputs: '' or an error message (the previous curve stays). */
  build(): string;
  domainBegin(): number;
  domainEnd(): number;
  basisCount(): number;
  claimedContinuity(): number;
  /** n points evenly spaced in the parameter, x0, y0, ... */
  sample(n: number): Float64Array;
  /** n points evenly spaced in arc length. */
  sampleArcLength(n: number): Float64Array;
  /** [x, y, dx/du, dy/du] at u. */
  pointAndTangent(u: number): Float64Array;
  length(): number;
  parameterAtFraction(f: number): number;
  /** Weight of each control point at u. */
  basis(u: number): Float64Array;
  /** n rows of basisCount() weights, over the domain. */
  basisTable(n: number): Float64Array;
  /** The control polygon as the curve uses it, x0, y0, ... */
  polygon(): Float64Array;
  /** Seven numbers per joint: u, position gap, tangent gap, second-derivative gap, curvature gap,
   *  achieved continuity (-1, 0, 1, 2), G1 (0 or 1). */
  joints(): Float64Array;
}

export interface KinemaModule {
  Curve2: new () => Curve2;
  sampleHash(): string;
  /** The Hermite basis functions [h00, h10, h01, h11] at s in [0, 1]. */
  hermiteBasis(s: number): [number, number, number, number];
  bezierPoint(xy: ArrayLike<number>, u: number): [number, number] | null;
}

declare const createKinema: (options?: Record<string, unknown>) => Promise<KinemaModule>;
export default createKinema;

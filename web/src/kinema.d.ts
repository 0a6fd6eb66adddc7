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

/** One editable key-frame clip (Kinema's JSON clip format) and its compiled runtime form. Edits
 *  return '' or an error message (and then change nothing). */
export interface AnimClip extends EmbindObject {
  load(json: string): string;
  toJson(): string;
  name(): string;
  duration(): number;
  trackCount(): number;
  trackNode(i: number): string;
  trackNodeIndex(i: number): number;
  trackProperty(i: number): string;
  trackType(i: number): string;
  trackComponents(i: number): number;
  /** Where track i's values start in sample()'s array. */
  trackOffset(i: number): number;
  valueCount(): number;
  keyCount(i: number): number;
  /** Every target at time t (forward playback uses cursors). */
  sample(t: number): Float32Array;
  /** n values of component c of track i over [t0, t1]. */
  curve(i: number, c: number, t0: number, t1: number, n: number): Float32Array;
  /** Per key: time, then the components. */
  keys(i: number): Float64Array;
  /** Per key of component c: left handle (time, value), right handle (time, value). */
  handles(i: number, c: number): Float64Array;
  keyInterpolation(i: number, k: number): string;
  keyEasing(i: number, k: number): string;
  keyHandleType(i: number, k: number, side: number): string;
  setKey(i: number, k: number, time: number, c: number, value: number): string;
  setInterpolation(i: number, k: number, name: string): string;
  setEasing(i: number, k: number, name: string): string;
  setHandleType(i: number, k: number, side: number, name: string): string;
  setHandle(i: number, k: number, c: number, side: number, time: number, value: number): string;
  addKey(i: number, t: number): string;
  removeKey(i: number, k: number): string;
  setExtrapolation(i: number, before: string, after: string): string;
  markerCount(): number;
  markerTime(m: number): number;
  markerName(m: number): string;
  /** The clip as a binary glTF (.glb). */
  gltf(): Uint8Array;
}

/** A glTF file's animations, each available as a clip in Kinema's JSON format. */
export interface AnimGltf extends EmbindObject {
  addFile(uri: string, bytes: Uint8Array): void;
  load(name: string, bytes: Uint8Array): string;
  clipCount(): number;
  clipName(i: number): string;
  clipJson(i: number): string;
  nodeCount(): number;
  warnings(): string;
}

/** A running particle scene (Kinema's particle scene JSON, docs/particles.md). */
export interface ParticleWorld extends EmbindObject {
  /** Reads a scene and starts it: '' or an error naming the JSON path. */
  load(json: string): string;
  /** Advances by dt seconds (the scene's dt when dt <= 0): '' or a blow-up message. */
  step(dt: number): string;
  size(): number;
  capacity(): number;
  time(): number;
  dt(): number;
  name(): string;
  /** A column ('position_x', 'velocity_y', 'color_r', 'color_a', 'size', ...) as a view of capacity()
   *  floats over wasm memory, live particles first; null for an unknown name. */
  column(name: string): Float32Array | null;
  /** The scene's drawing hints as JSON: {"blending": "normal" | "additive", "sprite": ..., "springs": boolean}. */
  render(): string;
  /** The springs as pairs of particle indices (an index buffer for line segments), until the next load. */
  springs(): Uint32Array;
  /** Live particle indices from far to near along the view direction (for alpha blending), until the next call. */
  depthOrder(ex: number, ey: number, ez: number, fx: number, fy: number, fz: number): Uint32Array;
  /** Moves particle i to (x, y, z) at rest (drag a pinned corner); false for no such particle. */
  place(i: number, x: number, y: number, z: number): boolean;
  /** The indices of pinned particles (ropes' and cloths' fixed points). */
  pinned(): Uint32Array;
}

export interface FluidStats {
  time: number;
  steps: number;
  dt: number;
  pressureIterations: number;
  divergenceIterations: number;
  densityError: number;
  maxSpeed: number;
  neighbours: number;
}

export interface FluidWorld extends EmbindObject {
  /** Reads a fluid scene ("format": "kinema-fluid") and starts it: '' or an error naming the JSON path. */
  load(json: string): string;
  /** One frame of the scene (1 / fps seconds, inlets fed): '' or a blow-up message. */
  frame(): string;
  /** One CFL time step: '' or a blow-up message. */
  step(): string;
  /** Particles within radius of (x, y, z) accelerate away at strength m/s^2 (negative: towards) and are
   *  dragged towards the velocity (vx, vy, vz) m/s at rate per second; strength and rate 0 let go. */
  push(x: number, y: number, z: number, radius: number, strength: number, vx: number, vy: number, vz: number, rate: number): void;
  size(): number;
  /** The threads the fluid's loops run on (1 in the single-threaded module, whatever the scene asks). */
  threads(): number;
  capacity(): number;
  leftOut(): number;
  radius(): number;
  fps(): number;
  restDensity(): number;
  name(): string;
  /** The last step's length and the simulated time, s. */
  dt(): number;
  time(): number;
  /** The last step's numbers as JSON (FluidStats). */
  stats(): string;
  /** 'position_x' .. 'velocity_z', 'density', 'pressure' as a view of capacity() floats; null for an unknown name.
   *  Valid until the next step (the fluid's sort swaps its columns' buffers): ask again after each. */
  column(name: string): Float32Array | null;
  /** The boundary particles as x, y, z triples, until the next load. */
  boundary(): Float32Array;
  /** Meshes the fluid's surface now (voxel and kernel radius in metres, 0: r and 4r; field
   *  'zhu-bridson', 'colour' or 'anisotropic'; Taubin smoothing iterations 0 .. 100): its triangle count, or -1 with the message in surfaceError(). */
  surface(voxel: number, kernelRadius: number, field: string, smoothing: number): number;
  surfaceError(): string;
  /** The last surface: x, y, z and unit normals per vertex, 3 vertex indices per triangle (counter-
   *  clockwise from outside). Views of wasm memory, valid until the next surface() or step. */
  surfacePositions(): Float32Array;
  surfaceNormals(): Float32Array;
  surfaceIndices(): Uint32Array;
}

/** IK solvers of the skeleton module (docs/skeleton.md). */
export type IkSolver = 'ccd' | 'fabrik' | 'jacobian-transpose' | 'dls' | 'sdls' | 'two-bone';

/** A chain or tree from an IK chain file (docs/schema/ik-chain.schema.json), its pose and one target
 *  per end effector. Solves start from the current pose. */
export interface IkRig extends EmbindObject {
  /** '' or the error (the previous rig stays). */
  load(json: string): string;
  jointCount(): number;
  jointName(j: number): string;
  parent(j: number): number;
  effectorCount(): number;
  effectorJoint(k: number): number;
  /** Metres from the root to effector k along the bones. */
  reach(k: number): number;
  setTarget(k: number, x: number, y: number, z: number): void;
  setOrientation(k: number, x: number, y: number, z: number, w: number): void;
  clearOrientation(k: number): void;
  /** Back to the rest pose. */
  reset(): void;
  /** Forward kinematics: joint j's local rotation [x, y, z, w] (clamped to its limit). */
  setRotation(j: number, x: number, y: number, z: number, w: number): void;
  rotation(j: number): Float32Array;
  /** '' or what is wrong with the request (an unknown solver, two-bone on other than 3 joints, a tree with a position solver). */
  solve(solver: IkSolver, tolerance: number, maxIterations: number): string;
  reached(): boolean;
  iterations(): number;
  error(): number;
  angularError(): number;
  /** Microseconds per solve from the current pose (left as it was); -1 for a bad request. */
  timeSolve(solver: IkSolver, tolerance: number, maxIterations: number, repeats: number): number;
  /** x, y, z per joint. */
  positions(): Float32Array;
  /** 16 floats per joint, column major. */
  matrices(): Float32Array;
  /** kind (0 free, 1 hinge, 2 ball), axis xyz, up xyz, min, max, swing x y, twist min max, stiffness. */
  limit(j: number): Float32Array;
  /** [x, y, z, w]: the model rotation of joint j's rest frame, where its limit's axes are. */
  limitFrame(j: number): Float32Array;
}

/** A skinned glTF character posed by Kinema: clip, planted feet, head look-at, wrist twist; skinning
 *  matrices per glTF skin in the skin's joint order (three.js's Skeleton.boneMatrices). */
export interface Figure extends EmbindObject {
  addFile(uri: string, bytes: Uint8Array): void;
  load(name: string, bytes: Uint8Array): string;
  clipCount(): number;
  clipName(i: number): string;
  duration(i: number): number;
  skinCount(): number;
  skinJointCount(s: number): number;
  /** What the recipes found by joint name: 'legs', 'head', 'arm', comma-separated. */
  rig(): string;
  /** [x, 0, z]: where the figure faces (where its toes point; its knees bend that way). */
  facing(): Float32Array;
  /** The ground: amplitude sin(2 pi x / wavelength) cos(2 pi z / wavelength) + tilt x. */
  setGround(amplitude: number, wavelength: number, tilt: number): void;
  groundHeight(x: number, z: number): number;
  setLookTarget(x: number, y: number, z: number): void;
  setWristTwist(radians: number): void;
  /** The pose of clip `clip` (-1: rest) at t, then the recipes asked for. */
  update(clip: number, t: number, plantFeet: boolean, lookAt: boolean): void;
  feetReached(): boolean;
  feetError(): number;
  headAngularError(): number;
  /** Each leg's ankle height above the ground under it. */
  ankleHeights(): Float32Array;
  skinMatrices(s: number): Float32Array | null;
  meshCount(): number;
  meshVertexCount(m: number): number;
  meshNode(m: number): number;
  /** Mesh m's vertices skinned by Kinema, x, y, z per vertex. */
  skinnedPositions(m: number, method: 'linear' | 'dual-quaternion'): Float32Array;
  jointPositions(): Float32Array;
}

/** The mocap page's session (web/bindings/mocap_bindings.cpp): a BVH capture, a glTF character, the
 *  two bone maps and the capture retargeted onto the character and cleaned. */
export interface MocapStudio extends EmbindObject {
  /** A BVH file's bytes: '' or the error ('walk.bvh:12:5: ...'). */
  loadCapture(name: string, bytes: Uint8Array): string;
  hasCapture(): boolean;
  captureJointCount(): number;
  captureJointName(j: number): string;
  captureParent(j: number): number;
  captureFrameCount(): number;
  captureFrameTime(): number;
  captureDuration(): number;
  /** The capture's joints at t, x, y, z per joint (its own units). */
  capturePositions(t: number): Float32Array;
  /** A .gltf's .bin, before loadCharacter. */
  addCharacterFile(uri: string, bytes: Uint8Array): void;
  /** A skinned .gltf or .glb: '' or the error. */
  loadCharacter(name: string, bytes: Uint8Array): string;
  hasCharacter(): boolean;
  characterJointCount(): number;
  characterJointName(j: number): string;
  characterParent(j: number): number;
  characterJointOfNode(node: number): number;
  /** The 22 human bones (hips, spine, ..., rightToes). */
  boneCount(): number;
  boneName(b: number): string;
  /** Side 0: the capture's map, 1: the character's; the joint of bone b or -1. */
  mappedJoint(side: 0 | 1, b: number): number;
  setMappedJoint(side: 0 | 1, b: number, joint: number): boolean;
  guessMaps(): void;
  /** A kinema-bone-map JSON file. */
  mapJson(side: 0 | 1): string;
  loadMap(side: 0 | 1, text: string): string;
  setOptions(rootMotion: boolean, alignRest: boolean, limbIk: boolean, filterHz: number, fixFeet: boolean, fps: number): void;
  /** '' or the error (the last motion stays). */
  retarget(): string;
  hasMotion(): boolean;
  frameCount(): number;
  frameTime(): number;
  duration(): number;
  /** The character's hip height over the capture's. */
  scale(): number;
  bonesRetargeted(): number;
  /** The most a planted ankle slides during one contact, before and after foot-skate removal. */
  skateBefore(): number;
  skateAfter(): number;
  ground(): number;
  /** Foot k's contacts, a byte per frame (1: planted); null without feet. */
  contacts(k: 0 | 1): Uint8Array | null;
  /** Foot k's ankle every frame, x, y, z per frame. */
  ankles(k: 0 | 1): Float32Array;
  /** [left, right]: how far each planted ankle has slid since its contact began, at frame f. */
  skateAt(f: number): Float32Array;
  update(t: number): void;
  characterPositions(): Float32Array;
  skinMatrices(s: number): Float32Array | null;
  /** The character with the motion as .glb bytes; null on error (error()). */
  exportGlb(): Uint8Array | null;
  /** The motion on the character's skeleton as BVH; '' on error (error()). */
  exportBvh(): string;
  error(): string;
}

export interface KinemaModule {
  MocapStudio: new () => MocapStudio;
  IkRig: new () => IkRig;
  Figure: new () => Figure;
  ParticleWorld: new () => ParticleWorld;
  FluidWorld: new () => FluidWorld;
  /** A PLY file's bytes as the fluid scene's inline mesh JSON ({"vertices", "triangles"}), or {"error": ...}. */
  plyMeshJson(bytes: Uint8Array, name: string): string;
  AnimClip: new () => AnimClip;
  AnimGltf: new () => AnimGltf;
  /** three.js's Quaternion.setFromEuler: [x, y, z, w]. */
  quatFromEuler(x: number, y: number, z: number, order: string): number[];
  /** An easing preset by name ('quadInOut', 'cssEase', ...) at x in [0, 1]; -1 for an unknown name. */
  ease(name: string, x: number): number;
  /** CSS steps(n, position) with position 0 jump-start, 1 jump-end, 2 jump-none, 3 jump-both. */
  cssSteps(x: number, n: number, position: number): number;
  Curve2: new () => Curve2;
  sampleHash(): string;
  /** The Hermite basis functions [h00, h10, h01, h11] at s in [0, 1]. */
  hermiteBasis(s: number): [number, number, number, number];
  bezierPoint(xy: ArrayLike<number>, u: number): [number, number] | null;
}

declare const createKinema: (options?: Record<string, unknown>) => Promise<KinemaModule>;
export default createKinema;

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The fluid page: the SPH scenes of scenes/ (dam break, double dam break, drop into a pool, water
// poured over a sphere) simulated by the engine, one time step per drawn frame, and drawn as
// instanced spheres straight from the fluid's columns (Float32Array views over wasm memory, one
// upload of the live range per frame), coloured by speed, density or pressure. Press on the water
// and drag to push it (a ball of radius `push radius` moving with the pointer); drag elsewhere to
// orbit. The panel switches solver, linear solver, kernel and neighbour structure and edits the
// fluid's numbers; any change restarts the scene from its edited JSON.
//
// Drawn as spheres, as the liquid's surface (a mesh of the particles made by the engine every few
// drawn frames: Zhu and Bridson's field, the colour field or anisotropic kernels, marching cubes;
// docs/surface.md), or as a liquid in screen space
// (src/ssfr.ts: sphere impostors, smoothed depth, refraction and Fresnel reflection).
//
// URL flags: ?scene=NAME, ?autoplay=0 (the simulation advances only when a test asks it to),
// ?radius=R (the particle radius in metres, instead of the studio's default for the scene),
// ?draw=surface (the mesh instead of the spheres), ?draw=liquid (the screen-space liquid).
import GUI from 'lil-gui';
import * as THREE from 'three';

import damBreak from '../../scenes/fluid-dam-break.json?raw';
import doubleDamBreak from '../../scenes/fluid-double-dam-break.json?raw';
import dropIntoPool from '../../scenes/fluid-drop-into-pool.json?raw';
import pourOverObstacle from '../../scenes/fluid-pour-over-obstacle.json?raw';
import droplet from '../../scenes/fluid-droplet.json?raw';
import icosphereUrl from '../../scenes/meshes/icosphere.ply?url';
import './style.css';
import { loadFluidEngine, repeatSteps } from './engine';
import { FrameHud } from './hud';
import { ScreenSpaceLiquid, type DepthFilter, type Reflection } from './ssfr';
import { createView3d } from './view3d';

const engine = await loadFluidEngine();
const kinema = engine.module;
const hud = new FrameHud();
const params = new URLSearchParams(location.search);

type Json = Record<string, unknown>;
const scenes: Record<string, string> = {
  'dam-break': damBreak,
  'double-dam-break': doubleDamBreak,
  'drop-into-pool': dropIntoPool,
  'pour-over-obstacle': pourOverObstacle,
  droplet,
};
// The scenes' mesh files, read here (the engine in the page has no file system) and put inline.
const meshFiles: Record<string, string> = { 'meshes/icosphere.ply': icosphereUrl };
const meshJson = new Map<string, Json>();
for (const [name, url] of Object.entries(meshFiles)) {
  const bytes = new Uint8Array(await (await fetch(url)).arrayBuffer());
  const mesh = JSON.parse(kinema.plyMeshJson(bytes, name)) as Json;
  if (!('error' in mesh)) meshJson.set(name, mesh);
}

const initial = params.get('scene') ?? 'dam-break';
const radiusFlag = Number(params.get('radius'));
const state = {
  scene: initial in scenes ? initial : 'dam-break',
  playing: params.get('autoplay') !== '0',
  colour: 'speed' as 'speed' | 'density' | 'pressure',
  draw: (['surface', 'liquid'].includes(params.get('draw') ?? '') ? params.get('draw') : 'spheres') as 'spheres' | 'surface' | 'liquid',
  surfaceField: 'zhu-bridson' as 'zhu-bridson' | 'colour' | 'anisotropic',
  surfaceSmoothing: 0,
  /** Remesh the surface every this many drawn frames while the fluid moves; 0: auto (as often as
   *  keeps the mesh's cost near 10 ms a frame). */
  surfaceEvery: 0,
  size: 1,
  walls: false,
  pushRadius: 0.03,
  pushStrength: 20,
  drag: 100,
};
// The studio's defaults over a scene's own (which are sized for kinema run): a particle radius for
// about 10 k particles, and the threads the engine has (loadFluidEngine).
const studioDefaults: Record<string, Json> = {
  'dam-break': { particleRadius: 0.00225 },
  'double-dam-break': { particleRadius: 0.0037 },
  'drop-into-pool': { particleRadius: 0.0045 },
  'pour-over-obstacle': { particleRadius: 0.004, capacity: 20000 },
  droplet: {},
};
let edit: Json = sceneForStudio(state.scene);

function sceneForStudio(name: string): Json {
  const j = JSON.parse(scenes[name]) as Json;
  const fluid = (j.fluid ?? {}) as Json;
  Object.assign(fluid, studioDefaults[name], { threads: engine.threads });
  if (radiusFlag > 0) fluid.particleRadius = radiusFlag;
  fluid.capacity ??= 65536;
  fluid.solver ??= 'dfsph';
  fluid.linearSolver ??= 'cg';
  fluid.kernel ??= 'cubic';
  fluid.neighbourSearch ??= 'grid';
  fluid.viscosity ??= 1e-6;
  fluid.xsph ??= 0;
  fluid.surfaceTension ??= 0;
  fluid.maxDensityError ??= 0.001;
  fluid.cfl ??= 0.4;
  fluid.maxDt ??= 0.005;
  j.fluid = fluid;
  return j;
}

// The scene as the engine gets it: mesh files replaced by their contents.
function engineJson(j: Json): string {
  const copy = JSON.parse(JSON.stringify(j)) as Json;
  for (const b of (copy.boundaries ?? []) as Json[]) {
    const mesh = b.mesh as Json | undefined;
    const file = mesh && (mesh.ply ?? mesh.obj);
    if (typeof file === 'string' && meshJson.has(file)) {
      delete mesh!.ply;
      delete mesh!.obj;
      Object.assign(mesh!, meshJson.get(file));
    }
  }
  return JSON.stringify(copy);
}

const world = new kinema.FluidWorld();
const errorEl = document.getElementById('error')!;
const infoEl = document.getElementById('info')!;

// --- the view ------------------------------------------------------------------------------------
const { renderer, scene, camera, controls, resize, ray: pointerRay, screenOf: pageOf } = createView3d(40, 0.005, 50);

// One low-poly sphere per particle; its instance attributes are the fluid's columns.
const columns = ['position_x', 'position_y', 'position_z', 'velocity_x', 'velocity_y', 'velocity_z', 'density', 'pressure'];
const sphereGeometry = new THREE.InstancedBufferGeometry();
{
  const ico = new THREE.IcosahedronGeometry(1, 1);
  sphereGeometry.setAttribute('position', ico.getAttribute('position'));
  sphereGeometry.setAttribute('normal', ico.getAttribute('normal'));
  sphereGeometry.instanceCount = 0;
}
const sphereMaterial = new THREE.ShaderMaterial({
  uniforms: { radius: { value: 0.005 }, mode: { value: 0 }, lo: { value: 0 }, hi: { value: 1 } },
  vertexShader: `
    attribute float position_x, position_y, position_z, velocity_x, velocity_y, velocity_z, density, pressure;
    uniform float radius, lo, hi;
    uniform int mode;
    varying float vValue;
    varying vec3 vNormal;
    void main() {
      vec3 centre = vec3(position_x, position_y, position_z);
      gl_Position = projectionMatrix * modelViewMatrix * vec4(centre + position * radius, 1.0);
      vNormal = normalize(normalMatrix * normal);
      float v = mode == 0 ? length(vec3(velocity_x, velocity_y, velocity_z)) : mode == 1 ? density : pressure;
      vValue = clamp((v - lo) / max(hi - lo, 1e-9), 0.0, 1.0);
    }`,
  fragmentShader: `
    varying float vValue;
    varying vec3 vNormal;
    // A blue-to-yellow ramp (close to viridis): low values dark blue, high values yellow.
    vec3 ramp(float t) {
      vec3 c0 = vec3(0.267, 0.005, 0.329), c1 = vec3(0.229, 0.322, 0.546), c2 = vec3(0.128, 0.567, 0.551);
      vec3 c3 = vec3(0.369, 0.789, 0.383), c4 = vec3(0.993, 0.906, 0.144);
      float s = t * 4.0;
      return s < 1.0 ? mix(c0, c1, s) : s < 2.0 ? mix(c1, c2, s - 1.0) : s < 3.0 ? mix(c2, c3, s - 2.0) : mix(c3, c4, s - 3.0);
    }
    void main() {
      float light = 0.35 + 0.65 * max(dot(normalize(vNormal), normalize(vec3(0.4, 0.8, 0.6))), 0.0);
      gl_FragColor = vec4(ramp(vValue) * light, 1.0);
      #include <colorspace_fragment>
    }`,
});
const spheres = new THREE.Mesh(sphereGeometry, sphereMaterial);
spheres.frustumCulled = false;
scene.add(spheres);

// The liquid's surface: the engine's mesh copied into buffers kept from frame to frame (grown by
// half when too small), drawn up to its index count.
const surfaceGeometry = new THREE.BufferGeometry();
const surfaceMesh = new THREE.Mesh(
  surfaceGeometry,
  new THREE.MeshStandardMaterial({ color: 0x2f7fd0, roughness: 0.18, metalness: 0.05, side: THREE.DoubleSide }),
);
surfaceMesh.frustumCulled = false;
surfaceMesh.visible = false;
scene.add(surfaceMesh);
let surfaceTriangles = 0;
let surfaceMs = 0;
// Whether the particles moved (or the surface's settings changed) since the mesh was made, and the
// frames since then: the mesh costs tens of ms in wasm, so it is remade only every few frames.
let surfaceStale = true;
let surfaceAge = Infinity;
let surfaceEvery = 1;
const surfaceChanged = () => {
  surfaceStale = true;
  surfaceAge = Infinity;
};
function uploadSurface(): void {
  const t0 = performance.now();
  const triangles = world.surface(0, 0, state.surfaceField, state.surfaceSmoothing);
  surfaceMs = performance.now() - t0;
  if (triangles < 0) {
    errorEl.textContent = world.surfaceError();
    surfaceTriangles = 0;
    return;
  }
  const positions = world.surfacePositions(), normals = world.surfaceNormals(), indices = world.surfaceIndices();
  let p = surfaceGeometry.getAttribute('position') as THREE.BufferAttribute | undefined;
  if (!p || p.array.length < positions.length) {
    const size = Math.ceil(positions.length * 1.5);
    p = new THREE.BufferAttribute(new Float32Array(size), 3).setUsage(THREE.DynamicDrawUsage);
    surfaceGeometry.dispose();  // the old buffers, before new ones are made
    surfaceGeometry.setAttribute('position', p);
    surfaceGeometry.setAttribute('normal', new THREE.BufferAttribute(new Float32Array(size), 3).setUsage(THREE.DynamicDrawUsage));
  }
  let ix = surfaceGeometry.getIndex();
  if (!ix || ix.array.length < indices.length) {
    ix = new THREE.BufferAttribute(new Uint32Array(Math.ceil(indices.length * 1.5)), 1).setUsage(THREE.DynamicDrawUsage);
    surfaceGeometry.setIndex(ix);
  }
  const n = surfaceGeometry.getAttribute('normal') as THREE.BufferAttribute;
  (p.array as Float32Array).set(positions);
  (n.array as Float32Array).set(normals);
  (ix.array as Uint32Array).set(indices);
  for (const a of [p, n, ix]) {
    a.clearUpdateRanges();
    a.addUpdateRange(0, a === ix ? indices.length : positions.length);
    a.needsUpdate = true;
  }
  surfaceGeometry.setDrawRange(0, indices.length);
  surfaceTriangles = triangles;
}

// The screen-space liquid, drawn from the spheres' own position attributes.
const liquid = new ScreenSpaceLiquid(renderer);

// The walls: their boundary particles as points, and each box's edges.
const wallGeometry = new THREE.BufferGeometry();
const wallPoints = new THREE.Points(wallGeometry, new THREE.PointsMaterial({ color: 0x56606e, size: 2, sizeAttenuation: false }));
scene.add(wallPoints);
const outlines = new THREE.Group();
scene.add(outlines);

let columnViews: Float32Array[] = [];
let container = new THREE.Box3();  // the first container box of the scene
const colourRange = { lo: 0, hi: 1 };

// The column views, asked for again whenever they are read: the fluid's Z-order sort permutes its
// columns by swapping buffers (every column moves), and wasm memory growth detaches old views.
function refreshViews(): Float32Array[] {
  columnViews = columns.map((name) => world.column(name)!);
  return columnViews;
}

// After a load: one instance attribute per column, sized to the fluid's capacity.
// With the threaded engine the columns live in shared memory, whose views WebGL's spec allows
// (since 2017) but browsers have not always taken: the page draws copies of them instead (8 columns
// of 10 k floats a frame).
let copies: Float32Array[] = [];
function bindColumns(): void {
  const views = refreshViews();
  copies = engine.shared ? views.map((view) => new Float32Array(view.length)) : [];
  views.forEach((view, i) => {
    const a = new THREE.InstancedBufferAttribute(engine.shared ? copies[i] : view, 1);
    a.setUsage(THREE.DynamicDrawUsage);
    sphereGeometry.setAttribute(columns[i], a);
  });
  liquid.bind(sphereGeometry);
}

function upload(): void {
  const n = world.size();
  // Each attribute reads its column's current view (the same length, so three.js updates the
  // buffer it has rather than making a new one), the live range only.
  refreshViews().forEach((view, i) => {
    const a = sphereGeometry.getAttribute(columns[i]) as THREE.InstancedBufferAttribute;
    if (engine.shared) copies[i].set(view.subarray(0, n));
    else a.array = view;
    a.clearUpdateRanges();
    a.addUpdateRange(0, n);
    a.needsUpdate = true;
  });
  sphereGeometry.instanceCount = n;
  sphereMaterial.uniforms.radius.value = world.radius() * state.size;
  sphereMaterial.uniforms.mode.value = state.colour === 'speed' ? 0 : state.colour === 'density' ? 1 : 2;
  updateRange(n);
  sphereMaterial.uniforms.lo.value = colourRange.lo;
  sphereMaterial.uniforms.hi.value = colourRange.hi;
  wallPoints.visible = state.walls;
  spheres.visible = state.draw === 'spheres';  // (the liquid draws its own impostors)
  surfaceMesh.visible = state.draw === 'surface';
  if (state.draw === 'surface') {
    surfaceAge++;
    surfaceEvery = state.surfaceEvery > 0 ? state.surfaceEvery : Math.max(1, Math.round(surfaceMs / 10));
    if (surfaceStale && surfaceAge >= surfaceEvery) {
      uploadSurface();
      surfaceStale = false;
      surfaceAge = 0;
    }
  }
}

// The colour scale: speed from 0 and pressure from 0 to their largest value now, density around
// rest by its largest deviation (at least 0.1%).
function updateRange(n: number): void {
  if (n === 0) return;
  const rho0 = world.restDensity();
  let hi = 0;
  if (state.colour === 'speed') {
    const [vx, vy, vz] = [columnViews[3], columnViews[4], columnViews[5]];
    for (let i = 0; i < n; i++) hi = Math.max(hi, vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
    Object.assign(colourRange, { lo: 0, hi: Math.max(Math.sqrt(hi), 1e-3) });
  } else if (state.colour === 'density') {
    const rho = columnViews[6];
    for (let i = 0; i < n; i++) hi = Math.max(hi, Math.abs(rho[i] - rho0));
    hi = Math.max(hi, 1e-3 * rho0);
    Object.assign(colourRange, { lo: rho0 - hi, hi: rho0 + hi });
  } else {
    const p = columnViews[7];
    for (let i = 0; i < n; i++) hi = Math.max(hi, p[i]);
    Object.assign(colourRange, { lo: 0, hi: Math.max(hi, 1e-3) });
  }
}

function drawWalls(): void {
  const b = world.boundary();
  wallGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(b), 3));
  outlines.clear();
  container = new THREE.Box3();
  for (const boundary of (edit.boundaries ?? []) as Json[]) {
    const box = boundary.box as { min: number[]; max: number[] } | undefined;
    if (!box) continue;
    const b3 = new THREE.Box3(new THREE.Vector3(...box.min), new THREE.Vector3(...box.max));
    if (boundary.container && container.isEmpty()) container = b3.clone();
    const helper = new THREE.Box3Helper(b3, new THREE.Color(0x8a94a6));
    (helper.material as THREE.LineBasicMaterial).depthWrite = false;  // an edge hides no water (the liquid's depth test)
    outlines.add(helper);
  }
  for (const boundary of (edit.boundaries ?? []) as Json[]) {
    if (!boundary.mesh) continue;
    // An obstacle mesh: a grey solid from its boundary particles' bounding sphere is too crude, so
    // the mesh is drawn from its inline triangles.
    const m = JSON.parse(engineJson({ boundaries: [boundary] })).boundaries[0].mesh as { vertices: number[][]; triangles: number[][]; scale?: number; position?: number[] };
    if (!m.vertices) continue;
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(m.vertices.flat()), 3));
    g.setIndex(m.triangles.flat());
    g.computeVertexNormals();
    const mesh = new THREE.Mesh(g, new THREE.MeshLambertMaterial({ color: 0x9aa3b0 }));
    mesh.scale.setScalar(m.scale ?? 1);
    if (m.position) mesh.position.set(m.position[0], m.position[1], m.position[2]);
    outlines.add(mesh);
  }
  // The camera looks at the container from the front (+z) and a little above.
  const box = container.isEmpty() ? new THREE.Box3().setFromBufferAttribute(wallGeometry.getAttribute('position') as THREE.BufferAttribute) : container;
  const centre = box.getCenter(new THREE.Vector3());
  const size = box.getSize(new THREE.Vector3());
  const reach = Math.max(size.x, size.y) * 1.25;
  camera.position.set(centre.x, centre.y + 0.35 * reach, centre.z + reach / Math.tan((camera.fov * Math.PI) / 360) * 0.55 + size.z);
  controls.target.copy(centre);
  controls.update();
}

const light = new THREE.DirectionalLight(0xffffff, 1.2);
light.position.set(1, 2, 1.5);
scene.add(light, new THREE.AmbientLight(0xffffff, 0.5));

function rebuild(): void {
  const error = world.load(engineJson(edit));
  errorEl.textContent = error;
  if (error) return;
  bindColumns();
  drawWalls();
  stepTimes.length = 0;
  surfaceChanged();
}

function showScene(name: string): void {
  state.scene = name;
  edit = sceneForStudio(name);
  rebuild();
  buildPanel();
}

// --- the panel ------------------------------------------------------------------------------------
let gui: GUI | undefined;
function buildPanel(): void {
  gui?.destroy();
  gui = new GUI({ container: document.getElementById('gui')!, title: 'SPH fluid' });
  gui.add(state, 'scene', Object.keys(scenes)).name('scene').onChange(showScene);
  gui.add(state, 'playing').name('play').listen();
  gui.add({ restart: rebuild }, 'restart').name('restart');
  const look = gui.addFolder('Drawing');
  look.add(state, 'draw', { spheres: 'spheres', 'surface (marching cubes)': 'surface', 'liquid (screen space)': 'liquid' }).name('draw as');
  look.add(state, 'surfaceField', { 'Zhu and Bridson 2005': 'zhu-bridson', 'SPH colour field': 'colour', 'anisotropic (Yu and Turk 2013)': 'anisotropic' }).name('surface field').onChange(surfaceChanged);
  look.add(state, 'surfaceSmoothing', 0, 20, 1).name('surface smoothing (Taubin)').onChange(surfaceChanged);
  look.add(state, 'surfaceEvery', 0, 10, 1).name('remade every n frames (0: auto)');
  look.add(state, 'colour', ['speed', 'density', 'pressure']).name('colour by (spheres)');
  look.add(state, 'size', 0.3, 1.5, 0.05).name('sphere size');
  look.add(state, 'walls').name('boundary particles');
  const wet = gui.addFolder('Liquid (screen space)');
  wet.add(liquid.look, 'filter', { 'narrow range (Truong and Yuksel 2018)': 'narrow-range', bilateral: 'bilateral', none: 'none' } satisfies Record<string, DepthFilter>).name('depth filter');
  wet.add(liquid.look, 'iterations', 0, 6, 1).name('filter passes');
  wet.add(liquid.look, 'filterRadius', 1, 8, 0.5).name('filter radius (r)');
  wet.add(liquid.look, 'refraction', 0, 3, 0.05).name('refraction');
  wet.add(liquid.look, 'reflection', { 'room (environment map)': 'room', 'sky gradient': 'sky' } satisfies Record<string, Reflection>).name('reflection');
  wet.close();
  const mouse = gui.addFolder('Mouse');
  mouse.add(state, 'pushRadius', 0.005, 0.2, 0.005).name('push radius (m)');
  mouse.add(state, 'pushStrength', -200, 400, 5).name('push apart (m/s²)');
  mouse.add(state, 'drag', 0, 200, 5).name('drag along (1/s)');
  const fluid = edit.fluid as Json;
  const f = gui.addFolder('Solver');
  f.add(fluid, 'solver', { 'DFSPH (Bender and Koschier 2015)': 'dfsph', 'WCSPH (Becker and Teschner 2007)': 'becker2007', 'WCSPH (Mueller 2003)': 'mueller2003' }).name('solver').onChange(rebuild);
  f.add(fluid, 'linearSolver', { 'conjugate gradients': 'cg', 'Jacobi (the paper)': 'jacobi' }).name('DFSPH linear solver').onChange(rebuild);
  f.add(fluid, 'kernel', { 'cubic spline': 'cubic', 'Wendland C2': 'wendland', 'Mueller 2003 (poly6, spiky)': 'mueller2003' }).name('kernel').onChange(rebuild);
  f.add(fluid, 'neighbourSearch', { 'hashed grid': 'grid', 'KD-tree (nanoflann)': 'kdtree', octree: 'octree' }).name('neighbours').onChange(rebuild);
  f.add(fluid, 'particleRadius', 0.0005, 0.01, 0.00025).name('particle radius (m)').onFinishChange(rebuild);
  f.add(fluid, 'maxDensityError', 0.0001, 0.01, 0.0001).name('density error').onFinishChange(rebuild);
  f.add(fluid, 'viscosity', 0, 0.01, 1e-6).name('viscosity ν (m²/s)').onFinishChange(rebuild);
  f.add(fluid, 'xsph', 0, 0.5, 0.01).name('XSPH').onFinishChange(rebuild);
  f.add(fluid, 'surfaceTension', 0, 5, 0.05).name('surface tension γ (Akinci)').onFinishChange(rebuild);
  // Gravity along y (0: weightless, where surface tension pulls a drop round).
  const g = (fluid.gravity ??= [0, -9.81, 0]) as number[];
  f.add({ get y() { return g[1]; }, set y(v: number) { g[1] = v; } }, 'y', -20, 0, 0.01).name('gravity y (m/s²)').onFinishChange(rebuild);
  const walls = (edit.boundaries ?? []) as Json[];
  if (walls.length > 0) {
    walls[0].viscosity ??= 0;
    f.add(walls[0], 'viscosity', 0, 0.01, 1e-6).name('tank wall ν (no-slip)').onFinishChange(rebuild);
    walls[0].adhesion ??= 0;
    f.add(walls[0], 'adhesion', 0, 50, 0.5).name('tank adhesion β (wetting)').onFinishChange(rebuild);
  }
  f.add(fluid, 'cfl', 0.05, 0.8, 0.05).name('CFL number').onFinishChange(rebuild);
  f.add(fluid, 'maxDt', 0.0005, 0.01, 0.0005).name('max time step (s)').onFinishChange(rebuild);
}

// --- pushing with the mouse -----------------------------------------------------------------------
// Pressed on the water, the pointer is a ball of the push radius on a plane facing the camera: it
// pushes the water apart (a curl-free field, which the pressure cancels inside the fluid, so it
// parts the surface) and drags it along at the pointer's speed in simulated time (how far the
// pointer moved since the last step over that step's length, at most 2 m/s), so the water follows
// the pointer however slowly the simulation runs.
let pushing = false;
const pushPlane = new THREE.Plane();
const target = new THREE.Vector3();   // where the pointer is on the plane
const applied = new THREE.Vector3();  // where it was at the last step
const pointerVelocity = new THREE.Vector3();
// The particle nearest the camera among those within a push radius of the ray.
function pick(ray: THREE.Ray): THREE.Vector3 | null {
  const [px, py, pz] = refreshViews();
  const p = new THREE.Vector3();
  let best: THREE.Vector3 | null = null;
  let bestDepth = Infinity;
  const r2 = state.pushRadius * state.pushRadius;
  for (let i = 0, n = world.size(); i < n; i++) {
    p.set(px[i], py[i], pz[i]);
    if (ray.distanceSqToPoint(p) > r2) continue;
    const depth = p.clone().sub(ray.origin).dot(ray.direction);
    if (depth < bestDepth) {
      bestDepth = depth;
      best = p.clone();
    }
  }
  return best;
}
// Before each step: the push at the pointer, with its velocity since the last step.
function applyPush(): void {
  if (!pushing) return;
  const dt = world.dt() || 0.005;
  pointerVelocity.copy(target).sub(applied).divideScalar(Math.max(dt, 1e-4)).clampLength(0, 2);
  applied.copy(target);
  const v = pointerVelocity;
  world.push(target.x, target.y, target.z, state.pushRadius, state.pushStrength, v.x, v.y, v.z, state.drag);
}
renderer.domElement.addEventListener('pointerdown', (e) => {
  if (e.button !== 0) return;
  const hit = pick(pointerRay(e));
  if (!hit) return;
  pushing = true;
  controls.enabled = false;
  const forward = new THREE.Vector3();
  camera.getWorldDirection(forward);
  pushPlane.setFromNormalAndCoplanarPoint(forward, hit);
  // The pointer's own point on that plane (the picked particle is only near the ray).
  if (!pointerRay(e).intersectPlane(pushPlane, target)) target.copy(hit);
  applied.copy(target);
  renderer.domElement.setPointerCapture(e.pointerId);
});
renderer.domElement.addEventListener('pointermove', (e) => {
  if (pushing) pointerRay(e).intersectPlane(pushPlane, target);
});
renderer.domElement.addEventListener('pointerup', () => {
  if (!pushing) return;
  pushing = false;
  controls.enabled = true;
  world.push(0, 0, 0, 0, 0, 0, 0, 0, 0);
});

// --- the loop -------------------------------------------------------------------------------------
// The engine's time per step, in ms, over the last 60 steps (steps per second = 1000 / median).
const stepTimes: number[] = [];
function advance(step: () => string): string {
  applyPush();
  const t0 = performance.now();
  const error = hud.engineCall(step);
  surfaceStale = true;
  stepTimes.push(performance.now() - t0);
  if (stepTimes.length > 60) stepTimes.shift();
  if (error) {
    errorEl.textContent = error;
    state.playing = false;
  }
  return error;
}
const median = (a: number[]) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)] ?? 0;

// The view, as spheres or a surface mesh (the scene as it is) or as the screen-space liquid.
function draw(measure = false): void {
  if (state.draw === 'liquid') liquid.render(scene, camera, world.size(), world.radius() * state.size, measure);
  else renderer.render(scene, camera);
}

let frames = 0;
function frame(now: number): void {
  hud.frame(now);
  if (state.playing) advance(() => world.step());
  upload();
  draw(state.draw === 'liquid' && frames % 15 === 14);
  if (++frames % 15 === 0) {
    const s = JSON.parse(world.stats()) as { time: number; dt: number; pressureIterations: number; densityError: number };
    const ms = median(stepTimes);
    infoEl.textContent =
      `${world.name()}: ${world.size()} particles on ${world.threads()} thread${world.threads() > 1 ? 's' : ''}` + (world.leftOut() > 0 ? ` (${world.leftOut()} inside solids left out)` : '') +
      `, t = ${s.time.toFixed(3)} s, dt = ${(s.dt * 1000).toFixed(2)} ms, ${s.pressureIterations} iterations, ` +
      `density error ${(s.densityError * 100).toFixed(3)}%; step ${ms.toFixed(1)} ms (${ms > 0 ? (1000 / ms).toFixed(0) : '-'} steps/s, ` +
      `${ms > 0 ? ((s.dt * 1000) / ms).toFixed(2) : '-'}x real time); ` +
      (state.draw === 'surface'
        ? `surface ${surfaceTriangles} triangles in ${surfaceMs.toFixed(1)} ms, remade every ${surfaceEvery} frame${surfaceEvery > 1 ? 's' : ''}`
        : state.draw === 'liquid'
          ? `liquid passes (ms): ${Object.entries(liquid.passMs).map(([k, v]) => `${k} ${v.toFixed(1)}`).join(', ')}`
          : `colour ${colourRange.lo.toPrecision(4)} .. ${colourRange.hi.toPrecision(4)}`);
  }
  requestAnimationFrame(frame);
}

showScene(state.scene);
resize();
requestAnimationFrame(frame);

// For the browser tests.
interface Hooks {
  ready: boolean;
  world: typeof world;
  /** The threads each world steps on (the threaded module when more than 1). */
  threads: number;
  /** n time steps (the page's own loop); '' or the first error. */
  step(n: number): string;
  /** n scene frames (1 / fps seconds each); '' or the first error. */
  frames(n: number): string;
  show(name: string): void;
  /** The scene JSON the panel edits; restart() runs it. */
  edit(): Json;
  restart(): void;
  state: typeof state;
  render(): void;
  drawCount(): number;
  /** The mouse: whether it is pushing the water, the pointer's velocity and its point, m/s and m. */
  pointer(): { pushing: boolean; velocity: number[]; at: number[] };
  /** The median engine time per step over the last steps, ms. */
  stepMs(): number;
  /** The first container box, [min, max]. */
  container(): [number[], number[]];
  /** Particle i's position on the page, in CSS pixels. */
  screenOf(i: number): [number, number];
  /** Whether the spheres' instance data (as last uploaded) are the fluid's columns now. */
  drawnMatchesWorld(): boolean;
  /** The surface as last drawn: its triangles, the indices and positions in the drawn buffers, and
   *  the engine's time for it, ms. */
  surface(): { triangles: number; visible: boolean; indices: number[]; positions: number[]; ms: number };
  /** Draws the screen-space liquid, timing its passes, and says how many particles it covers: a
   *  particle is covered when the smoothed depth has liquid at its centre's pixel and half its
   *  projected radius left, right, above and below. */
  liquid(): { particles: number; covered: number; uncovered: number[][]; passMs: Record<string, number>; width: number; height: number };
  /** The canvas as last drawn, averaged over cols x rows cells: r, g, b (0 .. 255) per cell, top row first. */
  canvasImage(cols: number, rows: number): number[];
  /** The screen-space liquid's settings (its filter, refraction, reflection), live. */
  liquidLook: typeof liquid.look;
}
(window as unknown as { __studio: Hooks }).__studio = {
  ready: true,
  world,
  threads: engine.threads,
  step: (n) => repeatSteps(n, () => advance(() => world.step())),
  frames: (n) => repeatSteps(n, () => advance(() => world.frame())),
  show: showScene,
  edit: () => edit,
  restart: rebuild,
  state,
  render() {
    surfaceAge = Infinity;  // the surface of the particles as they are now
    upload();
    draw();
  },
  drawCount: () => sphereGeometry.instanceCount,
  pointer: () => ({ pushing, velocity: pointerVelocity.toArray(), at: target.toArray() }),
  stepMs: () => median(stepTimes),
  container: () => [container.min.toArray(), container.max.toArray()],
  screenOf(i) {
    const [x, y, z] = refreshViews();
    return pageOf(new THREE.Vector3(x[i], y[i], z[i]));
  },
  surface() {
    const p = surfaceGeometry.getAttribute('position') as THREE.BufferAttribute | undefined;
    const ix = surfaceGeometry.getIndex();
    return {
      triangles: surfaceTriangles,
      visible: surfaceMesh.visible,
      indices: ix ? Array.from((ix.array as Uint32Array).subarray(0, surfaceTriangles * 3)) : [],
      positions: p ? Array.from(p.array as Float32Array) : [],
      ms: surfaceMs,
    };
  },
  liquid() {
    upload();
    liquid.render(scene, camera, world.size(), world.radius() * state.size, true);
    const { width, height, depth } = liquid.readDepth();
    const [x, y, z] = refreshViews();
    const n = world.size();
    const focal = height / (2 * Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2));
    let covered = 0;
    const uncovered: number[][] = [];
    const p = new THREE.Vector3();
    for (let i = 0; i < n; i++) {
      p.set(x[i], y[i], z[i]);
      const distance = p.clone().applyMatrix4(camera.matrixWorldInverse).z;
      const q = p.project(camera);
      const px = ((q.x + 1) / 2) * width, py = ((q.y + 1) / 2) * height, half = (0.5 * world.radius() * focal) / Math.max(-distance, 1e-6);
      const at = (u: number, v: number) => {
        const ix = Math.min(width - 1, Math.max(0, Math.floor(u))), iy = Math.min(height - 1, Math.max(0, Math.floor(v)));
        return depth[iy * width + ix] > 0;
      };
      if (at(px, py) && at(px - half, py) && at(px + half, py) && at(px, py - half) && at(px, py + half)) covered++;
      else if (uncovered.length < 10) uncovered.push([x[i], y[i], z[i], px, py, half]);
    }
    return { particles: n, covered, uncovered, passMs: { ...liquid.passMs }, width, height };
  },
  liquidLook: liquid.look,
  canvasImage(cols, rows) {
    const gl = renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight, pixels = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    const sums = new Float64Array(cols * rows * 3), counts = new Float64Array(cols * rows);
    for (let y = 0; y < h; y++) {
      const row = Math.min(rows - 1, Math.floor(((h - 1 - y) * rows) / h));  // readPixels starts at the bottom
      for (let x = 0; x < w; x++) {
        const cell = row * cols + Math.min(cols - 1, Math.floor((x * cols) / w));
        for (let c = 0; c < 3; c++) sums[3 * cell + c] += pixels[4 * (y * w + x) + c];
        counts[cell]++;
      }
    }
    return Array.from(sums, (v, i) => Math.round(v / Math.max(1, counts[Math.floor(i / 3)])));
  },
  drawnMatchesWorld() {
    const n = world.size();
    return refreshViews().every((view, c) => {
      const drawn = (sphereGeometry.getAttribute(columns[c]) as THREE.InstancedBufferAttribute).array as Float32Array;
      for (let i = 0; i < n; i++) if (!Object.is(drawn[i], view[i])) return false;
      return true;
    });
  },
};

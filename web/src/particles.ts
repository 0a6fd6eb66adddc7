// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The particle page: every particle scene of scenes/ (fountain, fire, fireworks with sub-emitters,
// snow in wind, a rope and a cloth on springs) simulated by the engine and drawn straight from the
// store's columns: Float32Array views over wasm memory, one upload of the live range per frame, no
// copy on the JavaScript side except the depth order of alpha-blended scenes (one index copy).
// Particles are textured camera-facing sprites (additive or alpha-blended, rotated by their
// rotation column); springs are line segments over the same position buffers; colliders are drawn
// from the scene. The panel is built from the scene's JSON, so every number of the scene has a
// control; any change restarts the scene from its edited JSON. Drag a pinned point of the rope or
// the cloth to move it.
//
// URL flags: ?scene=NAME, ?autoplay=0 (the simulation advances only when a test asks it to).
import GUI from 'lil-gui';
import * as THREE from 'three';

import cloth from '../../scenes/cloth.json?raw';
import fire from '../../scenes/fire.json?raw';
import fireworks from '../../scenes/fireworks.json?raw';
import fountain from '../../scenes/fountain.json?raw';
import rope from '../../scenes/rope.json?raw';
import smoke from '../../scenes/smoke.json?raw';
import snow from '../../scenes/snow.json?raw';
import './style.css';
import { loadEngine, repeatSteps } from './engine';
import { FrameHud } from './hud';
import { createView3d } from './view3d';
import { spriteSheetTexture, spriteTexture, type SpriteKind } from './sprites';

const kinema = await loadEngine();
const hud = new FrameHud();
const params = new URLSearchParams(location.search);

type Json = Record<string, unknown>;
const scenes: Record<string, string> = { fountain, fire, smoke, fireworks, snow, rope, cloth };
// Where each scene is best seen from: camera position and target.
const views: Record<string, [number[], number[]]> = {
  fountain: [[0, 2.2, 8], [0, 1.6, 0]],
  fire: [[0, 1.4, 4.5], [0, 1.0, 0]],
  smoke: [[0, 2.5, 8], [0.8, 2.2, 0]],
  fireworks: [[0, 6, 22], [0, 8.5, 0]],
  snow: [[0, 3, 9], [0, 1.5, 0]],
  rope: [[0, 1.8, 6], [0, 1.4, 0]],
  cloth: [[4, 2.8, 5.5], [0, 1.6, 0.8]],
};
const initial = params.get('scene') ?? 'fountain';
const state = {
  scene: initial in scenes ? initial : 'fountain',
  playing: params.get('autoplay') !== '0',
  spriteScale: 1,
  sort: true,
  colliders: true,
  shape: 'sprites' as 'sprites' | 'spheres',
};
let edit: Json = JSON.parse(scenes[state.scene]);

const world = new kinema.ParticleWorld();
const errorEl = document.getElementById('error')!;
const infoEl = document.getElementById('info')!;

// --- the view ------------------------------------------------------------------------------------
const { renderer, scene, camera, controls, resize, ray: pointerRay, screenOf: pageOf } = createView3d(45, 0.05, 300);
scene.add(new THREE.HemisphereLight(0xdfe8ff, 0x202020, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.4);
sun.position.set(3, 6, 4);
scene.add(sun);
scene.add(new THREE.GridHelper(12, 24, 0x2a2e36, 0x1c1f25));

// One attribute per column: x, y and z are separate columns of the store (structure of arrays), so
// the shaders assemble the position.
const baseColumns = ['position_x', 'position_y', 'position_z', 'color_r', 'color_g', 'color_b', 'color_a', 'size', 'rotation'];
let columns = baseColumns;  // plus 'frame' for a scene with a sprite sheet
const geometry = new THREE.BufferGeometry();
const material = new THREE.ShaderMaterial({
  transparent: true,
  depthWrite: false,
  uniforms: { scale: { value: 1 }, sprite: { value: null as THREE.Texture | null }, tiles: { value: new THREE.Vector2(1, 1) } },
  vertexShader: `
    attribute float position_x, position_y, position_z, color_r, color_g, color_b, color_a, size, rotation;
    #ifdef SHEET
    attribute float frame;
    varying float vFrame;
    #endif
    uniform float scale;
    varying vec4 vColor;
    varying float vRotation;
    void main() {
      vec4 mv = modelViewMatrix * vec4(position_x, position_y, position_z, 1.0);
      gl_Position = projectionMatrix * mv;
      gl_PointSize = max(1.0, scale * size * projectionMatrix[1][1] * 400.0 / -mv.z);
      vColor = vec4(color_r, color_g, color_b, color_a);
      vRotation = rotation;
      #ifdef SHEET
      vFrame = frame;
      #endif
    }`,
  fragmentShader: `
    uniform sampler2D sprite;
    uniform vec2 tiles;
    varying vec4 vColor;
    varying float vRotation;
    #ifdef SHEET
    varying float vFrame;
    #endif
    void main() {
      float c = cos(vRotation), s = sin(vRotation);
      vec2 uv = clamp(mat2(c, s, -s, c) * (gl_PointCoord - 0.5) + 0.5, 0.0, 1.0);
      #ifdef SHEET
      // The frame's tile: left to right, top to bottom (texture v runs upward).
      float column = mod(vFrame, tiles.x), row = floor(vFrame / tiles.x);
      uv = (vec2(column, tiles.y - 1.0 - row) + vec2(uv.x, 1.0 - uv.y)) / tiles;
      #endif
      vec4 t = texture2D(sprite, uv);
      gl_FragColor = vec4(vColor.rgb * t.rgb, vColor.a * t.a);
      if (gl_FragColor.a < 0.004) discard;
      #include <colorspace_fragment>
    }`,
});
const points = new THREE.Points(geometry, material);
points.frustumCulled = false;
scene.add(points);

// Instanced shapes instead of sprites: one low-poly sphere per particle, its instance attributes the
// same column views (uploaded for the spheres only while they are shown).
const sphereGeometry = new THREE.InstancedBufferGeometry();
{
  const ico = new THREE.IcosahedronGeometry(0.5, 1);
  sphereGeometry.setAttribute('position', ico.getAttribute('position'));
  sphereGeometry.setAttribute('normal', ico.getAttribute('normal'));
  sphereGeometry.instanceCount = 0;
}
const spheres = new THREE.Mesh(
  sphereGeometry,
  new THREE.ShaderMaterial({
    transparent: true,
    vertexShader: `
      attribute float position_x, position_y, position_z, color_r, color_g, color_b, color_a, size;
      uniform float scale;
      varying vec4 vColor;
      varying vec3 vNormal;
      void main() {
        vec3 centre = vec3(position_x, position_y, position_z);
        gl_Position = projectionMatrix * modelViewMatrix * vec4(centre + position * size * scale, 1.0);
        vNormal = normalize(normalMatrix * normal);
        vColor = vec4(color_r, color_g, color_b, color_a);
      }`,
    fragmentShader: `
      varying vec4 vColor;
      varying vec3 vNormal;
      void main() {
        float light = 0.35 + 0.65 * max(dot(normalize(vNormal), normalize(vec3(0.4, 0.8, 0.6))), 0.0);
        gl_FragColor = vec4(vColor.rgb * light, vColor.a);
        #include <colorspace_fragment>
      }`,
    uniforms: { scale: { value: 1 } },
  }),
);
spheres.frustumCulled = false;
spheres.visible = false;
scene.add(spheres);

const lineGeometry = new THREE.BufferGeometry();
const lines = new THREE.LineSegments(
  lineGeometry,
  new THREE.ShaderMaterial({
    transparent: true,
    vertexShader: `
      attribute float position_x, position_y, position_z, color_r, color_g, color_b;
      varying vec3 vColor;
      void main() {
        gl_Position = projectionMatrix * modelViewMatrix * vec4(position_x, position_y, position_z, 1.0);
        vColor = vec3(color_r, color_g, color_b);
      }`,
    fragmentShader: `
      varying vec3 vColor;
      void main() {
        gl_FragColor = vec4(vColor * 0.8, 0.9);
        #include <colorspace_fragment>
      }`,
  }),
);
lines.frustumCulled = false;
scene.add(lines);
const colliderGroup = new THREE.Group();
scene.add(colliderGroup);

let columnViews: Float32Array[] = [];
let order = new Uint32Array(0);  // the depth order, copied from the engine each frame
let sorted = false;
let render = { blending: 'normal', sprite: 'soft', springs: false };
const textures = new Map<string, THREE.Texture>();

function bindColumns(): void {
  columns = world.column('frame') ? [...baseColumns, 'frame'] : baseColumns;
  columnViews = columns.map((name) => world.column(name)!);
  const capacity = world.capacity();
  // A dummy position attribute sized to the capacity, for three.js's draw-range bookkeeping.
  const dummy = new THREE.BufferAttribute(new Float32Array(3 * capacity), 3);
  geometry.setAttribute('position', dummy);
  lineGeometry.setAttribute('position', dummy);
  columns.forEach((name, i) => {
    const a = new THREE.BufferAttribute(columnViews[i], 1);
    a.setUsage(THREE.DynamicDrawUsage);
    geometry.setAttribute(name, a);
    lineGeometry.setAttribute(name, a);  // the same buffers: uploaded once, drawn twice
  });
  columns.forEach((name, i) => {
    const a = new THREE.InstancedBufferAttribute(columnViews[i], 1);
    a.setUsage(THREE.DynamicDrawUsage);
    sphereGeometry.setAttribute(name, a);
  });
  order = new Uint32Array(capacity);
  const index = new THREE.BufferAttribute(order, 1);
  index.setUsage(THREE.DynamicDrawUsage);
  geometry.setIndex(sorted ? index : null);
  (geometry.userData as { order: THREE.BufferAttribute }).order = index;
  const springs = world.springs();
  lineGeometry.setIndex(new THREE.BufferAttribute(new Uint32Array(springs), 1));  // fixed per load: one copy
  lines.visible = render.springs && springs.length > 0;
}

function upload(): void {
  const n = world.size();
  // The views go stale if wasm memory grew; ask again when that happens.
  if (columnViews.length === 0 || columnViews[0].length === 0) bindColumns();
  columns.forEach((name) => {
    const a = geometry.getAttribute(name) as THREE.BufferAttribute;
    a.clearUpdateRanges();
    a.addUpdateRange(0, n);
    a.needsUpdate = true;
  });
  const wantSort = render.blending === 'normal' && state.sort;
  const index = (geometry.userData as { order: THREE.BufferAttribute }).order;
  if (wantSort !== sorted) {
    sorted = wantSort;
    geometry.setIndex(sorted ? index : null);
  }
  if (sorted) {
    const forward = new THREE.Vector3();
    camera.getWorldDirection(forward);
    const p = camera.position;
    order.set(world.depthOrder(p.x, p.y, p.z, forward.x, forward.y, forward.z));
    index.clearUpdateRanges();
    index.addUpdateRange(0, n);
    index.needsUpdate = true;
  }
  geometry.setDrawRange(0, n);
  points.visible = state.shape === 'sprites';
  spheres.visible = state.shape === 'spheres';
  if (spheres.visible) {
    columns.forEach((name) => {
      const a = sphereGeometry.getAttribute(name) as THREE.InstancedBufferAttribute;
      a.clearUpdateRanges();
      a.addUpdateRange(0, n);
      a.needsUpdate = true;
    });
    sphereGeometry.instanceCount = n;
  }
}

function drawColliders(): void {
  colliderGroup.clear();
  const matter = new THREE.MeshStandardMaterial({ color: 0x6b7687, roughness: 0.8, transparent: true, opacity: 0.85 });
  for (const c of (edit.colliders as Json[] | undefined) ?? []) {
    const shape = (c.shape as string | undefined) ?? 'plane';
    const center = (c.center as number[] | undefined) ?? [0, 0, 0];
    let mesh: THREE.Mesh | null = null;
    if (shape === 'sphere') {
      mesh = new THREE.Mesh(new THREE.SphereGeometry((c.radius as number | undefined) ?? 1, 48, 24), matter);
      if (c.inside) (mesh.material as THREE.Material).side = THREE.BackSide;
    } else if (shape === 'box') {
      const h = (c.halfExtent as number[] | undefined) ?? [1, 1, 1];
      mesh = new THREE.Mesh(new THREE.BoxGeometry(2 * h[0], 2 * h[1], 2 * h[2]), matter);
    } else if (shape === 'mesh') {
      const m = c.mesh as { vertices?: number[][]; triangles?: number[][]; position?: number[]; scale?: number };
      if (m.vertices && m.triangles) {
        const g = new THREE.BufferGeometry();
        const s = m.scale ?? 1;
        const o = m.position ?? [0, 0, 0];
        g.setAttribute('position', new THREE.Float32BufferAttribute(m.vertices.flatMap((v) => v.map((x, i) => x * s + o[i])), 3));
        g.setIndex(m.triangles.flat());
        g.computeVertexNormals();
        mesh = new THREE.Mesh(g, matter.clone());
        (mesh.material as THREE.Material).side = THREE.DoubleSide;
      }
      colliderGroup.add(mesh ?? new THREE.Group());
      continue;
    }
    if (mesh) {
      mesh.position.set(center[0], center[1], center[2]);
      colliderGroup.add(mesh);
    }
  }
  colliderGroup.visible = state.colliders;
}

function rebuild(): void {
  const error = world.load(JSON.stringify(edit));
  errorEl.textContent = error;
  if (error) return;
  render = JSON.parse(world.render());
  material.blending = render.blending === 'additive' ? THREE.AdditiveBlending : THREE.NormalBlending;
  const sheet = edit.spriteSheet as { columns?: number; rows?: number; frames?: number } | undefined;
  const key = sheet ? `${render.sprite}:${sheet.columns}x${sheet.rows}` : render.sprite;
  if (!textures.has(key)) {
    const cols = sheet?.columns ?? 1, rows = sheet?.rows ?? 1;
    textures.set(key, sheet ? spriteSheetTexture(render.sprite as SpriteKind, cols, rows, sheet.frames ?? cols * rows) : spriteTexture(render.sprite as SpriteKind));
  }
  material.uniforms.sprite.value = textures.get(key)!;
  material.uniforms.tiles.value.set(sheet?.columns ?? 1, sheet?.rows ?? 1);
  const defines = material.defines as Record<string, unknown>;
  if (Boolean(sheet) !== 'SHEET' in defines) {
    if (sheet) defines.SHEET = 1;
    else delete defines.SHEET;
    material.needsUpdate = true;
  }
  bindColumns();
  drawColliders();
}

function showScene(name: string): void {
  state.scene = name;
  edit = JSON.parse(scenes[name]);
  const [eye, target] = views[name];
  camera.position.set(eye[0], eye[1], eye[2]);
  controls.target.set(target[0], target[1], target[2]);
  controls.update();
  rebuild();
  buildPanel();
}

// --- the panel, from the scene's JSON --------------------------------------------------------------
const choices: Record<string, string[]> = {
  integrator: ['explicitEuler', 'semiImplicitEuler', 'velocityVerlet', 'rk4'],
  response: ['bounce', 'stick', 'kill'],
  pin: ['none', 'corners', 'edge'],
};
const emitterShapes = ['point', 'line', 'box', 'sphere', 'sphereSurface', 'disc', 'cone'];
// Fields the panel leaves to the JSON file: identity, curves, meshes, event lists.
const skipped = new Set(['format', 'version', 'name', 'seed', 'frames', 'capacity', 'overLife', 'subEmitters', 'mesh', 'bursts', 'render',
  'spriteSheet', 'maxSpeed']);
// Slider ranges for fields whose sensible range does not follow from the value.
const ranges: Record<string, [number, number]> = {
  dt: [0.001, 0.05], substeps: [1, 64], rate: [0, 20000], spread: [0, 3.14159], restitution: [0, 1], friction: [0, 1],
  segments: [1, 200], columns: [2, 60], rows: [2, 60], rotation: [-3.14159, 3.14159], amplitude: [0, 20],
};
const integers = new Set(['substeps', 'segments', 'columns', 'rows']);
let gui: GUI | null = null;

function addNumber(folder: GUI, obj: Record<string | number, unknown>, key: string | number, field: string, label: string): void {
  const v = obj[key] as number;
  const [lo, hi] = ranges[field] ?? [Math.min(0, 4 * v), Math.max(1e-3, 4 * Math.abs(v), v === 0 ? 1 : 0)];
  const c = folder.add(obj, key as string, lo, hi).name(label).onFinishChange(rebuild);
  if (integers.has(field)) c.step(1);
}

function addFields(folder: GUI, obj: Json, within: string): void {
  for (const key of Object.keys(obj)) {
    const v = obj[key];
    if (skipped.has(key)) continue;
    if (typeof v === 'number') {
      addNumber(folder, obj, key, key, key);
    } else if (typeof v === 'boolean') {
      folder.add(obj, key).onChange(rebuild);
    } else if (typeof v === 'string') {
      const options = key === 'shape' ? (within === 'emitters' ? emitterShapes : null) : choices[key];
      if (options) folder.add(obj, key, options).onChange(rebuild);
    } else if (Array.isArray(v) && v.every((x) => typeof x === 'number')) {
      const arr = v as unknown as Record<number, unknown>;
      if (v.length === 3) ['x', 'y', 'z'].forEach((axis, i) => addNumber(folder, arr, i, key, `${key} ${axis}`));
      if (v.length === 2) {
        addNumber(folder, arr, 0, key, `${key} (mean)`);
        addNumber(folder, arr, 1, `${key}Variance`, `${key} (±)`);
      }
    } else if (Array.isArray(v)) {
      v.forEach((item, i) => {
        if (item && typeof item === 'object') addFields(folder.addFolder(`${key}[${i}]`).close(), item as Json, key);
      });
    } else if (v && typeof v === 'object') {
      addFields(folder.addFolder(key), v as Json, key);
    }
  }
}

function buildPanel(): void {
  gui?.destroy();
  gui = new GUI({ container: document.getElementById('gui')!, title: 'Particle system' });
  gui.add(state, 'scene', Object.keys(scenes)).name('scene').onChange(showScene);
  gui.add(state, 'playing').name('play').listen();
  gui.add({ restart: rebuild }, 'restart').name('restart');
  const look = gui.addFolder('Drawing');
  look.add(state, 'shape', ['sprites', 'spheres']).name('draw as');
  look.add(state, 'spriteScale', 0.2, 4, 0.1).name('size');
  look.add(state, 'sort').name('sort back to front');
  look.add(state, 'colliders').name('show colliders').onChange(() => (colliderGroup.visible = state.colliders));
  addFields(gui, edit, '');
}

// --- dragging a pinned point ---------------------------------------------------------------------------
let dragging = -1;
const dragPlane = new THREE.Plane();
renderer.domElement.addEventListener('pointerdown', (e) => {
  const pins = world.pinned();
  if (pins.length === 0) return;
  const rect = renderer.domElement.getBoundingClientRect();
  const [px, py, pz] = [columnViews[0], columnViews[1], columnViews[2]];
  let best = 18;  // pixels
  for (const i of pins) {
    const p = new THREE.Vector3(px[i], py[i], pz[i]).project(camera);
    const d = Math.hypot(((p.x + 1) / 2) * rect.width - (e.clientX - rect.left), ((1 - p.y) / 2) * rect.height - (e.clientY - rect.top));
    if (d < best) {
      best = d;
      dragging = i;
    }
  }
  if (dragging < 0) return;
  controls.enabled = false;
  const forward = new THREE.Vector3();
  camera.getWorldDirection(forward);
  dragPlane.setFromNormalAndCoplanarPoint(forward, new THREE.Vector3(px[dragging], py[dragging], pz[dragging]));
  renderer.domElement.setPointerCapture(e.pointerId);
});
renderer.domElement.addEventListener('pointermove', (e) => {
  if (dragging < 0) return;
  const hit = new THREE.Vector3();
  if (pointerRay(e).intersectPlane(dragPlane, hit)) world.place(dragging, hit.x, hit.y, hit.z);
});
renderer.domElement.addEventListener('pointerup', () => {
  dragging = -1;
  controls.enabled = true;
});

// --- the loop -----------------------------------------------------------------------------------
function advance(): string {
  const error = hud.engineCall(() => world.step(0));
  if (error) {
    errorEl.textContent = error;
    state.playing = false;
  }
  return error;
}

let frames = 0;
function frame(now: number): void {
  hud.frame(now);
  if (state.playing) advance();
  upload();
  material.uniforms.scale.value = state.spriteScale;
  (spheres.material as THREE.ShaderMaterial).uniforms.scale.value = state.spriteScale;
  renderer.render(scene, camera);
  if (++frames % 15 === 0) {
    infoEl.textContent = `${world.name()}: ${world.size()} particles (capacity ${world.capacity()}), t = ${world.time().toFixed(2)} s`;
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
  step(n: number): string;
  show(name: string): void;
  particleCount(): number;
  drawCount(): number;
  sorted(): boolean;
  state: typeof state;
  springLines(): number;
  render(): void;
  /** Particle i's position on the page, in CSS pixels. */
  screenOf(i: number): [number, number];
}
(window as unknown as { __studio: Hooks }).__studio = {
  ready: true,
  world,
  step: (n) => repeatSteps(n, advance),
  show: showScene,
  particleCount: () => world.size(),
  drawCount: () => (state.shape === 'spheres' ? sphereGeometry.instanceCount : geometry.drawRange.count),
  state,
  sorted: () => sorted,
  springLines: () => (lines.visible ? (lineGeometry.index?.count ?? 0) / 2 : 0),
  render() {
    upload();
    renderer.render(scene, camera);
  },
  screenOf: (i) => pageOf(new THREE.Vector3(columnViews[0][i], columnViews[1][i], columnViews[2][i])),
};

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The particle page: the fountain scene (scenes/fountain.json) simulated by the engine and drawn
// as round point sprites straight from the store's columns (Float32Array views over wasm memory: no
// copy on the JavaScript side, one upload of the live range per frame). The side panel changes the
// integrator, the time step, the emitter and the forces; each change rebuilds the scene from its JSON.
//
// URL flags: ?autoplay=0 (the simulation advances only when a test asks it to).
import GUI from 'lil-gui';
import * as THREE from 'three';

import fire from '../../scenes/fire.json?raw';
import fountain from '../../scenes/fountain.json?raw';
import './style.css';
import { loadEngine } from './engine';
import { FrameHud } from './hud';

const kinema = await loadEngine();
const hud = new FrameHud();
const params = new URLSearchParams(location.search);
const autoplay = params.get('autoplay') !== '0';

const scenes: Record<string, string> = { fountain, fire };
let base = JSON.parse(scenes[params.get('scene') === 'fire' ? 'fire' : 'fountain']);
const state = {
  scene: params.get('scene') === 'fire' ? 'fire' : 'fountain',
  playing: autoplay,
  integrator: base.integrator as string,
  dt: base.dt as number,
  substeps: 1,
  rate: base.emitters[0].rate as number,
  speed: base.emitters[0].speed[0] as number,
  spread: base.emitters[0].spread as number,
  gravity: -9.81,
  drag: base.forces.linearDrag as number,
  wind: 0,
  restitution: (base.colliders?.[0]?.restitution ?? 0.3) as number,
  pointScale: 1,
};

/** The panel's values from a scene's JSON. */
function fromScene(): void {
  state.integrator = base.integrator;
  state.dt = base.dt;
  state.substeps = base.substeps ?? 1;
  state.rate = base.emitters[0].rate;
  state.speed = base.emitters[0].speed[0];
  state.spread = base.emitters[0].spread;
  state.gravity = base.forces.gravity[1];
  state.drag = base.forces.linearDrag ?? 0;
  state.wind = base.forces.wind?.[0] ?? 0;
  state.restitution = base.colliders?.[0]?.restitution ?? 0.3;
}
fromScene();

const world = new kinema.ParticleWorld();
const errorEl = document.getElementById('error')!;
const infoEl = document.getElementById('info')!;

function sceneJson(): string {
  const s = structuredClone(base);
  s.integrator = state.integrator;
  s.dt = state.dt;
  s.substeps = state.substeps;
  s.emitters[0].rate = state.rate;
  s.emitters[0].speed = [state.speed, base.emitters[0].speed[1]];
  s.emitters[0].spread = state.spread;
  s.forces.gravity = [0, state.gravity, 0];
  s.forces.linearDrag = state.drag;
  s.forces.wind = [state.wind, 0, 0];
  if (s.colliders?.[0]) s.colliders[0].restitution = state.restitution;
  return JSON.stringify(s);
}

// --- drawing -----------------------------------------------------------------------------------
const view = document.getElementById('view')!;
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x101216);
const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 200);
camera.position.set(0, 2.2, 8);
camera.lookAt(0, 1.6, 0);
const grid = new THREE.GridHelper(12, 24, 0x2a2e36, 0x1c1f25);
scene.add(grid);

// One attribute per column: x, y and z are separate columns of the store (structure of arrays), so
// the vertex shader assembles the position.
const columns = ['position_x', 'position_y', 'position_z', 'color_r', 'color_g', 'color_b', 'color_a', 'size'];
const geometry = new THREE.BufferGeometry();
const material = new THREE.ShaderMaterial({
  transparent: true,
  depthWrite: false,
  uniforms: { scale: { value: 1 } },
  vertexShader: `
    attribute float position_x, position_y, position_z, color_r, color_g, color_b, color_a, size;
    uniform float scale;
    varying vec4 vColor;
    void main() {
      vec4 mv = modelViewMatrix * vec4(position_x, position_y, position_z, 1.0);
      gl_Position = projectionMatrix * mv;
      gl_PointSize = max(1.0, scale * size * projectionMatrix[1][1] * 400.0 / -mv.z);
      vColor = vec4(color_r, color_g, color_b, color_a);
    }`,
  fragmentShader: `
    varying vec4 vColor;
    void main() {
      vec2 d = gl_PointCoord - 0.5;
      float r = dot(d, d);
      if (r > 0.25) discard;
      gl_FragColor = vec4(vColor.rgb, vColor.a * (1.0 - 2.0 * r));
      #include <colorspace_fragment>
    }`,
});
const points = new THREE.Points(geometry, material);
points.frustumCulled = false;
scene.add(points);
let views: Float32Array[] = [];

function bindColumns(): void {
  views = columns.map((name) => world.column(name)!);
  // A dummy position attribute sized to the capacity, for three.js's draw-range bookkeeping.
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * world.capacity()), 3));
  columns.forEach((name, i) => {
    const a = new THREE.BufferAttribute(views[i], 1);
    a.setUsage(THREE.DynamicDrawUsage);
    geometry.setAttribute(name, a);
  });
}

function upload(): void {
  const n = world.size();
  // The views go stale if wasm memory grew; ask again when that happens.
  if (views.length === 0 || views[0].length === 0) bindColumns();
  columns.forEach((name) => {
    const a = geometry.getAttribute(name) as THREE.BufferAttribute;
    a.clearUpdateRanges();
    a.addUpdateRange(0, n);
    a.needsUpdate = true;
  });
  geometry.setDrawRange(0, n);
}

function rebuild(): void {
  const error = world.load(sceneJson());
  errorEl.textContent = error;
  if (!error) bindColumns();
}

// --- the panel -----------------------------------------------------------------------------------
const gui = new GUI({ container: document.getElementById('gui')!, title: 'Particle system' });
gui.add(state, 'scene', Object.keys(scenes)).name('scene').onChange((name: string) => {
  base = JSON.parse(scenes[name]);
  fromScene();
  gui.controllersRecursive().forEach((c) => c.updateDisplay());
  rebuild();
});
gui.add(state, 'playing').name('play').listen();
gui.add(state, 'integrator', ['explicitEuler', 'semiImplicitEuler', 'velocityVerlet', 'rk4']).name('integrator').onChange(rebuild);
gui.add(state, 'dt', 0.002, 0.05, 0.001).name('dt (s)').onFinishChange(rebuild);
gui.add(state, 'substeps', 1, 8, 1).name('substeps').onFinishChange(rebuild);
const emitter = gui.addFolder('Emitter');
emitter.add(state, 'rate', 0, 20000, 100).name('rate (1/s)').onFinishChange(rebuild);
emitter.add(state, 'speed', 0, 15, 0.1).name('speed (m/s)').onFinishChange(rebuild);
emitter.add(state, 'spread', 0, 1.5, 0.01).name('spread (rad)').onFinishChange(rebuild);
const forces = gui.addFolder('Forces');
forces.add(state, 'gravity', -20, 5, 0.1).name('gravity y (m/s²)').onFinishChange(rebuild);
forces.add(state, 'drag', 0, 0.02, 0.0005).name('linear drag (N·s/m)').onFinishChange(rebuild);
forces.add(state, 'wind', -5, 5, 0.1).name('wind x (m/s)').onFinishChange(rebuild);
forces.add(state, 'restitution', 0, 1, 0.05).name('floor restitution').onFinishChange(rebuild);
gui.add(state, 'pointScale', 0.2, 4, 0.1).name('sprite size');
gui.add({ reset: rebuild }, 'reset').name('restart');

// --- the loop -----------------------------------------------------------------------------------
function resize(): void {
  const w = view.clientWidth;
  const h = view.clientHeight;
  renderer.setPixelRatio(devicePixelRatio);
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
}
addEventListener('resize', resize);

let frames = 0;
function advance(): string {
  const error = hud.engineCall(() => world.step(0));
  if (error) {
    errorEl.textContent = error;
    state.playing = false;
  }
  return error;
}

function frame(now: number): void {
  hud.frame(now);
  if (state.playing) advance();
  upload();
  material.uniforms.scale.value = state.pointScale;
  renderer.render(scene, camera);
  if (++frames % 15 === 0) {
    infoEl.textContent = `${world.name()}: ${world.size()} particles (capacity ${world.capacity()}), t = ${world.time().toFixed(2)} s`;
  }
  requestAnimationFrame(frame);
}

rebuild();
resize();
requestAnimationFrame(frame);

// For the browser tests.
interface Hooks {
  ready: boolean;
  world: typeof world;
  step(n: number): string;
  particleCount(): number;
  drawCount(): number;
}
(window as unknown as { __studio: Hooks }).__studio = {
  ready: true,
  world,
  step(n) {
    for (let i = 0; i < n; i++) {
      const e = advance();
      if (e) return e;
    }
    return '';
  },
  particleCount: () => world.size(),
  drawCount: () => geometry.drawRange.count,
};

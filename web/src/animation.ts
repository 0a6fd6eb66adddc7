// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The key-frame animation page: a dope sheet and graph editor over one clip, and a 3D view of the
// objects it animates (position, rotation, scale, colour and alpha at once). Keys and Bezier handles
// are dragged in the graph; each segment's interpolation and easing are picked in the side panel.
// The clip lives in the engine (wasm): every value drawn here, curve or object, is sampled by it.
// glTF files open by file picker or drag and drop (three.js loads the meshes, Kinema the animation).
//
// URL flags: ?clip=lecture (start with another example), ?autoplay=0 (paused at t = 0.6, for tests
// and screenshots).
import GUI, { type Controller } from 'lil-gui';
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

import bouncingBall from '../../scenes/clips/bouncing-ball.json?raw';
import easingRow from '../../scenes/clips/easing-row.json?raw';
import lectureBall from '../../scenes/clips/lecture-ball.json?raw';
import './style.css';
import { loadEngine } from './engine';
import { download, onFilesDropped } from './files';
import { FrameHud } from './hud';
import type { AnimClip } from './kinema';
import { addStudioLights, createView3d } from './view3d';

const kinema = await loadEngine();
const hud = new FrameHud();
const params = new URLSearchParams(location.search);
const autoplay = params.get('autoplay') !== '0';

const examples: Record<string, string> = {
  'bouncing ball': bouncingBall,
  'lecture ball': lectureBall,
  'easing row': easingRow,
};
const interpolations = ['step', 'linear', 'bezier', 'hermite', 'catmullRom', 'cubicSpline'];
const easings = ['linear'];
for (const family of ['sine', 'quad', 'cubic', 'quart', 'quint', 'expo', 'circ', 'back', 'elastic', 'bounce']) {
  easings.push(`${family}In`, `${family}Out`, `${family}InOut`);
}
easings.push('cssEase', 'cssEaseIn', 'cssEaseOut', 'cssEaseInOut');
const handleTypes = ['free', 'aligned', 'vector', 'auto', 'autoClamped'];
const extrapolations = ['clamp', 'linear', 'cycle', 'cycleWithOffset', 'pingPong'];
const componentColors = ['#ff6b6b', '#6bdc8a', '#6bb5ff', '#ffd23f', '#d08bff', '#7fe0e0'];

const state = {
  example: params.get('clip') === 'lecture' ? 'lecture ball' : params.get('clip') === 'easing' ? 'easing row' : 'bouncing ball',
  time: autoplay ? 0 : 0.6,
  playing: autoplay,
  speed: 1,
  loop: 'repeat' as 'once' | 'repeat' | 'pingPong',
  track: 0,
  component: 'all',
  key: 0,
  keyTime: 0,
  interpolation: 'linear',
  easing: 'linear',
  leftHandle: 'autoClamped',
  rightHandle: 'autoClamped',
  before: 'clamp',
  after: 'clamp',
  gltfClip: '',
};
let direction = 1;

const clip: AnimClip = new kinema.AnimClip();
const errorEl = document.getElementById('error')!;
const infoEl = document.getElementById('info')!;
const markersEl = document.getElementById('markers')!;

// --- the 3D view ----------------------------------------------------------------------------------
// Drag on the view to orbit around what is animated.
const { view, renderer, scene, camera, controls, resize: fitView } = createView3d(45, 0.05, 500);
camera.position.set(0, 2, 11);
controls.target.set(0, 1, 0);
camera.lookAt(controls.target);
addStudioLights(scene);
const grid = new THREE.GridHelper(20, 20, 0x2a2e36, 0x1c1f25);
grid.position.y = -0.5;
scene.add(grid);

/** What a track writes to: an object, and the material its colour and alpha go to. */
interface Bound {
  object: THREE.Object3D;
  materials: THREE.MeshStandardMaterial[];
  meshes: THREE.Mesh[];
}
const ownObjects = new THREE.Group();
scene.add(ownObjects);
const byName = new Map<string, Bound>();
let gltfRoot: THREE.Object3D | null = null;
let gltfNodes = new Map<number, THREE.Object3D>();

function ownObject(name: string): Bound {
  let b = byName.get(name);
  if (b) return b;
  const material = new THREE.MeshStandardMaterial({ color: 0xffb347, flatShading: true, roughness: 0.45 });
  const geometry = name === 'ball' ? new THREE.IcosahedronGeometry(0.5, 1) : new THREE.BoxGeometry(0.5, 0.5, 0.5);
  const mesh = new THREE.Mesh(geometry, material);
  mesh.name = name;
  ownObjects.add(mesh);
  b = { object: mesh, materials: [material], meshes: [mesh] };
  byName.set(name, b);
  return b;
}

function boundOf(i: number): Bound | null {
  const index = clip.trackNodeIndex(i);
  if (gltfRoot && index >= 0) {
    const object = gltfNodes.get(index);
    if (!object) return null;
    const meshes: THREE.Mesh[] = [];
    object.traverse((o) => {
      if ((o as THREE.Mesh).isMesh) meshes.push(o as THREE.Mesh);
    });
    return { object, materials: [], meshes };
  }
  return ownObject(clip.trackNode(i));
}

let bindings: (Bound | null)[] = [];
function bindTracks(): void {
  for (const mesh of byName.values()) ownObjects.remove(mesh.object);
  byName.clear();
  bindings = [];
  for (let i = 0; i < clip.trackCount(); i++) bindings.push(boundOf(i));
}

/** Writes one sample of every track to its object. */
function apply(values: Float32Array): void {
  for (let i = 0; i < bindings.length; i++) {
    const b = bindings[i];
    if (!b) continue;
    const o = clip.trackOffset(i);
    const n = clip.trackComponents(i);
    switch (clip.trackProperty(i)) {
      case 'translation':
        b.object.position.set(values[o], values[o + 1], values[o + 2]);
        break;
      case 'rotation':
        b.object.quaternion.set(values[o], values[o + 1], values[o + 2], values[o + 3]);
        break;
      case 'scale':
        b.object.scale.set(values[o], values[o + 1], values[o + 2]);
        break;
      case 'color':
        // Kinema's colours are linear RGB, three.js's working colour space.
        for (const m of b.materials) m.color.setRGB(values[o], values[o + 1], values[o + 2]);
        break;
      case 'alpha':
        for (const m of b.materials) {
          m.opacity = values[o];
          m.transparent = values[o] < 1;
        }
        break;
      case 'weights':
        for (const mesh of b.meshes) {
          if (!mesh.morphTargetInfluences) continue;
          for (let k = 0; k < Math.min(n, mesh.morphTargetInfluences.length); k++) mesh.morphTargetInfluences[k] = values[o + k];
        }
        break;
      default:
        break; // a custom property: drawn in the graph only
    }
  }
}

// --- the side panel --------------------------------------------------------------------------------
const gui = new GUI({ container: document.getElementById('gui')!, title: 'Key-frame animation' });
gui.add(state, 'example', Object.keys(examples)).name('example clip').onChange((name: string) => {
  useOwnScene();
  openJson(examples[name], name);
});
gui.add(state, 'playing').name('play').listen();
const timeCtl = gui.add(state, 'time', 0, 1, 0.001).name('time (s)').listen().onChange(() => {
  state.playing = false;
});
gui.add(state, 'speed', -2, 2, 0.05).name('speed');
gui.add(state, 'loop', ['once', 'repeat', 'pingPong']).name('loop');
let trackCtl: Controller | null = null;
let componentCtl: Controller | null = null;
const keyFolder = gui.addFolder('Selected key');
const keyCtl = keyFolder.add(state, 'key', 0, 1, 1).name('key').listen().onChange(() => selectKey(state.key));
keyFolder.add(state, 'keyTime').name('time (s)').listen().onFinishChange((t: number) => edit(clip.setKey(state.track, state.key, t, -1, 0)));
keyFolder.add(state, 'interpolation', interpolations).name('to next key').listen().onChange((v: string) => edit(clip.setInterpolation(state.track, state.key, v)));
keyFolder.add(state, 'easing', easings).name('easing').listen().onChange((v: string) => edit(clip.setEasing(state.track, state.key, v)));
keyFolder.add(state, 'leftHandle', handleTypes).name('left handle').listen().onChange((v: string) => edit(clip.setHandleType(state.track, state.key, 0, v)));
keyFolder.add(state, 'rightHandle', handleTypes).name('right handle').listen().onChange((v: string) => edit(clip.setHandleType(state.track, state.key, 1, v)));
keyFolder.add({ add: () => edit(clip.addKey(state.track, state.time)) }, 'add').name('add key at playhead');
keyFolder.add({ remove: () => removeKey() }, 'remove').name('delete key');
const trackFolder = gui.addFolder('Track');
trackFolder.add(state, 'before', extrapolations).name('before the keys').listen().onChange(() => edit(clip.setExtrapolation(state.track, state.before, state.after)));
trackFolder.add(state, 'after', extrapolations).name('after the keys').listen().onChange(() => edit(clip.setExtrapolation(state.track, state.before, state.after)));
const fileFolder = gui.addFolder('Files');
fileFolder.add({ open: () => document.getElementById('open-gltf')!.click() }, 'open').name('open glTF (.gltf + .bin, or .glb)');
fileFolder.add({ load: () => document.getElementById('open-json')!.click() }, 'load').name('load clip (.json)');
fileFolder.add({ save: () => download(new Blob([clip.toJson()], { type: 'application/json' }), `${clip.name() || 'clip'}.json`) }, 'save').name('save clip (.json)');
fileFolder.add({ exp: () => download(new Blob([clip.gltf().slice()], { type: 'model/gltf-binary' }), `${clip.name() || 'clip'}.glb`) }, 'exp').name('export glTF (.glb)');

function trackLabel(i: number): string {
  return `${i}: ${clip.trackNode(i) || `node ${clip.trackNodeIndex(i)}`}.${clip.trackProperty(i)}`;
}

function rebuildTrackControls(): void {
  trackCtl?.destroy();
  componentCtl?.destroy();
  const labels: Record<string, number> = {};
  for (let i = 0; i < clip.trackCount(); i++) labels[trackLabel(i)] = i;
  state.track = Math.min(state.track, Math.max(0, clip.trackCount() - 1));
  trackCtl = gui.add(state, 'track', labels).name('track').listen().onChange(() => {
    state.key = 0;
    syncKeyControls();
  });
  componentCtl = gui.add(state, 'component', ['all', '0', '1', '2', '3']).name('component').listen();
  // Above the key and track folders.
  keyFolder.domElement.before(trackCtl.domElement, componentCtl.domElement);
}

function showError(message: string): void {
  errorEl.textContent = message;
}

/** Applies an edit's result: '' redraws, anything else is shown (the clip did not change). */
function edit(result: string): void {
  showError(result);
  syncKeyControls();
}

function syncKeyControls(): void {
  if (clip.trackCount() === 0) return;
  const n = clip.keyCount(state.track);
  state.key = Math.min(state.key, n - 1);
  keyCtl.max(Math.max(0, n - 1));
  const keys = clip.keys(state.track);
  const stride = 1 + clip.trackComponents(state.track);
  state.keyTime = keys[state.key * stride];
  state.interpolation = clip.keyInterpolation(state.track, state.key);
  state.easing = clip.keyEasing(state.track, state.key);
  state.leftHandle = clip.keyHandleType(state.track, state.key, 0);
  state.rightHandle = clip.keyHandleType(state.track, state.key, 1);
  timeCtl.max(Math.max(0.1, clip.duration()));
  drawTimeline();
}

function selectKey(k: number): void {
  state.key = k;
  syncKeyControls();
}

function removeKey(): void {
  if (clip.keyCount(state.track) <= 1) {
    showError('a track needs at least one key');
    return;
  }
  edit(clip.removeKey(state.track, state.key));
}

function describe(): void {
  const lines = [`<b>${clip.name() || '(unnamed)'}</b>: ${clip.duration().toFixed(3)} s, ${clip.trackCount()} tracks`];
  infoEl.innerHTML = lines.join('<br>');
}

function openJson(text: string, what: string): boolean {
  const error = clip.load(text);
  if (error) {
    showError(`${what}: ${error}`);
    return false;
  }
  showError('');
  bindTracks();
  state.track = 0;
  state.key = 0;
  rebuildTrackControls();
  syncKeyControls();
  describe();
  return true;
}

// --- opening glTF files ------------------------------------------------------------------------------
const blankPixel =
  'data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8/5+hHgAHggJ/PchI7wAAAABJRU5ErkJggg==';
async function openFiles(files: File[]): Promise<void> {
  const json = files.find((f) => /\.json$/i.test(f.name));
  if (json) {
    openJson(await json.text(), json.name);
    return;
  }
  const main = files.find((f) => /\.(gltf|glb)$/i.test(f.name));
  if (!main) {
    showError('choose a .gltf (with its .bin files), a .glb or a clip .json');
    return;
  }
  const file = new kinema.AnimGltf();
  const blobs = new Map<string, string>();
  for (const f of files) {
    if (f === main) continue;
    file.addFile(f.name, new Uint8Array(await f.arrayBuffer()));
    blobs.set(f.name, URL.createObjectURL(f));
  }
  const bytes = new Uint8Array(await main.arrayBuffer());
  const error = file.load(main.name, bytes);
  if (error || file.clipCount() === 0) {
    showError(error || `${main.name}: the file has no animations`);
    file.delete();
    return;
  }
  // three.js loads the meshes (the other files by their names; missing textures are skipped).
  const manager = new THREE.LoadingManager();
  // Files not given (textures left behind) become a blank pixel: the animation does not need them.
  let missing = 0;
  let note = '';
  manager.setURLModifier((url) => {
    const given = blobs.get(decodeURIComponent(url.split('/').pop() ?? url));
    if (given) return given;
    if (url.startsWith('data:') || url.startsWith('blob:')) return url;
    missing++;
    return blankPixel;
  });
  const loader = new GLTFLoader(manager);
  try {
    const gltf = await loader.parseAsync(/\.glb$/i.test(main.name) ? bytes.buffer : new TextDecoder().decode(bytes), '');
    if (gltfRoot) scene.remove(gltfRoot);
    gltfRoot = gltf.scene;
    gltfNodes = new Map();
    for (const [object, assoc] of gltf.parser.associations) {
      if (assoc && typeof assoc.nodes === 'number' && (object as THREE.Object3D).isObject3D) gltfNodes.set(assoc.nodes, object as THREE.Object3D);
    }
    // Fit the camera to the model.
    const box = new THREE.Box3().setFromObject(gltfRoot);
    const size = box.getSize(new THREE.Vector3()).length() || 1;
    const centre = box.getCenter(new THREE.Vector3());
    camera.position.copy(centre).add(new THREE.Vector3(0.4, 0.3, 1).multiplyScalar(size * 1.4));
    camera.near = size / 100;
    camera.far = size * 100;
    camera.updateProjectionMatrix();
    controls.target.copy(centre);
    camera.lookAt(centre);
    scene.add(gltfRoot);
    if (missing > 0) note = `${main.name}: ${missing} file(s) it names were not given (textures?); drawn without them`;
  } catch (e) {
    note = `${main.name}: three.js could not load the meshes (${String(e)}); animating placeholders`;
    gltfRoot = null;
  }
  const names: Record<string, number> = {};
  for (let i = 0; i < file.clipCount(); i++) names[file.clipName(i)] = i;
  gltfClips = { file, names };
  gltfClipCtl?.destroy();
  state.gltfClip = file.clipName(0);
  gltfClipCtl = fileFolder.add(state, 'gltfClip', Object.keys(names)).name('glTF animation').onChange((n: string) => playGltfClip(n));
  playGltfClip(state.gltfClip);
  showError([note, file.warnings()].filter(Boolean).join('\n'));
  for (const url of blobs.values()) setTimeout(() => URL.revokeObjectURL(url), 5000);
}

let gltfClips: { file: InstanceType<typeof kinema.AnimGltf>; names: Record<string, number> } | null = null;
let gltfClipCtl: Controller | null = null;

/** Back from a glTF model to the studio's own objects. */
function useOwnScene(): void {
  if (gltfRoot) scene.remove(gltfRoot);
  gltfRoot = null;
  gltfNodes = new Map();
  ownObjects.visible = true;
  camera.position.set(0, 2, 11);
  camera.near = 0.05;
  camera.far = 500;
  camera.updateProjectionMatrix();
  controls.target.set(0, 1, 0);
  camera.lookAt(controls.target);
}

function playGltfClip(name: string): void {
  if (!gltfClips) return;
  const i = gltfClips.names[name];
  ownObjects.visible = gltfRoot === null;
  if (openJson(gltfClips.file.clipJson(i), name)) {
    state.time = 0;
    state.playing = true;
  }
}

document.getElementById('open-gltf')!.addEventListener('change', (ev) => {
  const input = ev.target as HTMLInputElement;
  void openFiles([...(input.files ?? [])]);
  input.value = '';
});
document.getElementById('open-json')!.addEventListener('change', (ev) => {
  const input = ev.target as HTMLInputElement;
  void openFiles([...(input.files ?? [])]);
  input.value = '';
});
onFilesDropped(view, (files) => void openFiles(files));

// --- the timeline: dope sheet and graph editor ------------------------------------------------------
const timeline = document.getElementById('timeline') as HTMLCanvasElement;
const ctx = timeline.getContext('2d')!;
const gutter = 150;
const ruler = 18;
const rowHeight = 15;

interface Layout {
  w: number;
  h: number;
  t0: number;
  t1: number;
  dopeTop: number;
  dopeBottom: number;
  graphTop: number;
  graphBottom: number;
  v0: number;
  v1: number;
}
let layout: Layout | null = null;
let lockedRange: [number, number] | null = null;

function visibleComponents(): number[] {
  const n = clip.trackComponents(state.track);
  if (state.component === 'all') return [...Array(n).keys()];
  const c = Number(state.component);
  return c < n ? [c] : [0];
}

function computeLayout(): Layout {
  const w = timeline.clientWidth;
  const h = timeline.clientHeight;
  const d = Math.max(clip.duration(), 0.1);
  const t0 = -0.04 * d;
  const t1 = d * 1.04;
  const rows = Math.min(clip.trackCount(), Math.floor((h * 0.4) / rowHeight));
  const dopeTop = ruler;
  const dopeBottom = dopeTop + rows * rowHeight + 4;
  const graphTop = dopeBottom + 8;
  const graphBottom = h - 8;
  let v0 = Infinity;
  let v1 = -Infinity;
  if (lockedRange) {
    [v0, v1] = lockedRange;
  } else if (clip.trackCount() > 0) {
    for (const c of visibleComponents()) {
      for (const v of clip.curve(state.track, c, t0, t1, 200)) {
        v0 = Math.min(v0, v);
        v1 = Math.max(v1, v);
      }
    }
    const stride = 1 + clip.trackComponents(state.track);
    const keys = clip.keys(state.track);
    for (let k = 0; k * stride < keys.length; k++) {
      for (const c of visibleComponents()) {
        v0 = Math.min(v0, keys[k * stride + 1 + c]);
        v1 = Math.max(v1, keys[k * stride + 1 + c]);
      }
    }
    if (!(v1 > v0)) {
      v0 -= 1;
      v1 += 1;
    }
    const pad = 0.12 * (v1 - v0);
    v0 -= pad;
    v1 += pad;
  }
  return { w, h, t0, t1, dopeTop, dopeBottom, graphTop, graphBottom, v0, v1 };
}

const xOf = (L: Layout, t: number) => gutter + ((t - L.t0) / (L.t1 - L.t0)) * (L.w - gutter - 8);
const tOf = (L: Layout, x: number) => L.t0 + ((x - gutter) / (L.w - gutter - 8)) * (L.t1 - L.t0);
const yOf = (L: Layout, v: number) => L.graphBottom - ((v - L.v0) / (L.v1 - L.v0)) * (L.graphBottom - L.graphTop);
const vOf = (L: Layout, y: number) => L.v0 + ((L.graphBottom - y) / (L.graphBottom - L.graphTop)) * (L.v1 - L.v0);

function segmentIsBezier(k: number): boolean {
  return k >= 0 && k < clip.keyCount(state.track) && clip.keyInterpolation(state.track, k) === 'bezier';
}

function drawTimeline(): void {
  const dpr = devicePixelRatio || 1;
  if (timeline.width !== Math.round(timeline.clientWidth * dpr) || timeline.height !== Math.round(timeline.clientHeight * dpr)) {
    timeline.width = Math.round(timeline.clientWidth * dpr);
    timeline.height = Math.round(timeline.clientHeight * dpr);
  }
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  const L = (layout = computeLayout());
  ctx.clearRect(0, 0, L.w, L.h);
  ctx.font = '11px monospace';
  if (clip.trackCount() === 0) return;
  // Ruler with seconds, and the markers.
  ctx.fillStyle = '#1c1f25';
  ctx.fillRect(0, 0, L.w, ruler);
  ctx.fillStyle = '#9aa0aa';
  const step = (L.t1 - L.t0) > 6 ? 1 : (L.t1 - L.t0) > 2 ? 0.5 : 0.1;
  for (let t = 0; t <= L.t1; t += step) {
    const x = xOf(L, t);
    ctx.fillRect(x, ruler - 5, 1, 5);
    ctx.fillText(t.toFixed(step < 1 ? 1 : 0), x + 2, 11);
  }
  ctx.fillStyle = '#ffd23f';
  for (let m = 0; m < clip.markerCount(); m++) {
    const x = xOf(L, clip.markerTime(m));
    ctx.beginPath();
    ctx.moveTo(x, ruler);
    ctx.lineTo(x - 4, ruler - 7);
    ctx.lineTo(x + 4, ruler - 7);
    ctx.fill();
  }
  // Dope sheet: a row per track, a diamond per key.
  const rows = Math.floor((L.dopeBottom - L.dopeTop - 4) / rowHeight);
  for (let i = 0; i < Math.min(rows, clip.trackCount()); i++) {
    const y = L.dopeTop + i * rowHeight + rowHeight / 2;
    if (i === state.track) {
      ctx.fillStyle = '#262b35';
      ctx.fillRect(0, y - rowHeight / 2, L.w, rowHeight);
    }
    ctx.fillStyle = '#c8ccd4';
    ctx.fillText(trackLabel(i).slice(0, 22), 4, y + 4);
    const stride = 1 + clip.trackComponents(i);
    const keys = clip.keys(i);
    for (let k = 0; k * stride < keys.length; k++) {
      const x = xOf(L, keys[k * stride]);
      ctx.fillStyle = i === state.track && k === state.key ? '#ffffff' : '#e0a040';
      ctx.beginPath();
      ctx.moveTo(x, y - 5);
      ctx.lineTo(x + 5, y);
      ctx.lineTo(x, y + 5);
      ctx.lineTo(x - 5, y);
      ctx.fill();
    }
  }
  // Graph: the grid, then each visible component's curve, keys and handles.
  ctx.strokeStyle = '#22262e';
  ctx.fillStyle = '#6a707a';
  for (let j = 0; j <= 4; j++) {
    const v = L.v0 + ((L.v1 - L.v0) * j) / 4;
    const y = yOf(L, v);
    ctx.beginPath();
    ctx.moveTo(gutter, y);
    ctx.lineTo(L.w, y);
    ctx.stroke();
    ctx.fillText(v.toPrecision(3), gutter - 46, y + 4);
  }
  ctx.fillStyle = '#c8ccd4';
  ctx.fillText(trackLabel(state.track).slice(0, 22), 4, L.graphTop + 10);
  ctx.fillText(clip.trackType(state.track), 4, L.graphTop + 24);
  const samples = Math.max(2, Math.floor(L.w - gutter));
  const stride = 1 + clip.trackComponents(state.track);
  const keys = clip.keys(state.track).slice();
  for (const c of visibleComponents()) {
    const values = clip.curve(state.track, c, L.t0, L.t1, samples);
    ctx.strokeStyle = componentColors[c % componentColors.length];
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    for (let s = 0; s < values.length; s++) {
      const x = gutter + (s / (values.length - 1)) * (L.w - gutter - 8);
      const y = yOf(L, values[s]);
      if (s === 0) ctx.moveTo(x, y);
      else ctx.lineTo(x, y);
    }
    ctx.stroke();
    ctx.lineWidth = 1;
    const handles = clip.handles(state.track, c).slice();
    for (let k = 0; k * stride < keys.length; k++) {
      const x = xOf(L, keys[k * stride]);
      const y = yOf(L, keys[k * stride + 1 + c]);
      if (k === state.key) {
        ctx.strokeStyle = '#a0a4ac';
        for (const side of [0, 1]) {
          if (!(side === 0 ? segmentIsBezier(k - 1) : segmentIsBezier(k))) continue;
          const hx = xOf(L, handles[4 * k + 2 * side]);
          const hy = yOf(L, handles[4 * k + 2 * side + 1]);
          ctx.beginPath();
          ctx.moveTo(x, y);
          ctx.lineTo(hx, hy);
          ctx.stroke();
          ctx.fillStyle = '#a0a4ac';
          ctx.fillRect(hx - 3, hy - 3, 6, 6);
        }
      }
      ctx.fillStyle = k === state.key ? '#ffffff' : componentColors[c % componentColors.length];
      ctx.beginPath();
      ctx.arc(x, y, k === state.key ? 5 : 4, 0, 2 * Math.PI);
      ctx.fill();
    }
  }
  // The playhead.
  ctx.fillStyle = '#ff5a36';
  ctx.fillRect(xOf(L, state.time), 0, 1.5, L.h);
}

// Dragging keys, handles and the playhead.
type Drag = { kind: 'key'; c: number } | { kind: 'handle'; c: number; side: number } | { kind: 'dope' } | { kind: 'scrub' };
let drag: Drag | null = null;

function pick(x: number, y: number): Drag | null {
  const L = layout;
  if (!L || clip.trackCount() === 0) return null;
  if (y < ruler) return { kind: 'scrub' };
  const stride = 1 + clip.trackComponents(state.track);
  const keys = clip.keys(state.track).slice();
  if (y >= L.graphTop) {
    for (const c of visibleComponents()) {
      const handles = clip.handles(state.track, c).slice();
      for (const side of [0, 1]) {
        if (!(side === 0 ? segmentIsBezier(state.key - 1) : segmentIsBezier(state.key))) continue;
        const hx = xOf(L, handles[4 * state.key + 2 * side]);
        const hy = yOf(L, handles[4 * state.key + 2 * side + 1]);
        if (Math.hypot(hx - x, hy - y) <= 7) return { kind: 'handle', c, side };
      }
    }
    for (const c of visibleComponents()) {
      for (let k = 0; k * stride < keys.length; k++) {
        if (Math.hypot(xOf(L, keys[k * stride]) - x, yOf(L, keys[k * stride + 1 + c]) - y) <= 7) {
          selectKey(k);
          return { kind: 'key', c };
        }
      }
    }
    return null;
  }
  const row = Math.floor((y - L.dopeTop) / rowHeight);
  if (row >= 0 && row < clip.trackCount()) {
    const s = 1 + clip.trackComponents(row);
    const k2 = clip.keys(row).slice();
    for (let k = 0; k * s < k2.length; k++) {
      if (Math.abs(xOf(L, k2[k * s]) - x) <= 6) {
        state.track = row;
        selectKey(k);
        return { kind: 'dope' };
      }
    }
    state.track = row;
    state.key = 0;
    syncKeyControls();
  }
  return null;
}

/** The key index nearest to time t (after an edit re-sorts the keys). */
function keyNear(t: number): number {
  const stride = 1 + clip.trackComponents(state.track);
  const keys = clip.keys(state.track);
  let best = 0;
  for (let k = 0; k * stride < keys.length; k++) {
    if (Math.abs(keys[k * stride] - t) < Math.abs(keys[best * stride] - t)) best = k;
  }
  return best;
}

function dragTo(x: number, y: number): void {
  const L = layout;
  if (!L || !drag) return;
  const t = Math.round(tOf(L, x) * 1000) / 1000;
  if (drag.kind === 'scrub') {
    state.playing = false;
    state.time = Math.min(Math.max(0, t), clip.duration());
  } else if (drag.kind === 'key' || drag.kind === 'dope') {
    const c = drag.kind === 'key' ? drag.c : -1;
    const v = drag.kind === 'key' ? vOf(L, y) : 0;
    const error = hud.engineCall(() => clip.setKey(state.track, state.key, t, c, v));
    if (!error) state.key = keyNear(t);
    edit(error);
  } else if (drag.kind === 'handle') {
    const { c, side } = drag;
    edit(hud.engineCall(() => clip.setHandle(state.track, state.key, c, side, tOf(L, x), vOf(L, y))));
  }
  drawTimeline();
}

timeline.addEventListener('pointerdown', (ev) => {
  const r = timeline.getBoundingClientRect();
  drag = pick(ev.clientX - r.left, ev.clientY - r.top);
  if (!drag) {
    drawTimeline();
    return;
  }
  if (layout) lockedRange = [layout.v0, layout.v1];
  timeline.setPointerCapture(ev.pointerId);
  if (drag.kind === 'scrub') dragTo(ev.clientX - r.left, ev.clientY - r.top);
});
timeline.addEventListener('pointermove', (ev) => {
  if (!drag) return;
  const r = timeline.getBoundingClientRect();
  dragTo(ev.clientX - r.left, ev.clientY - r.top);
});
const endDrag = () => {
  drag = null;
  lockedRange = null;
  drawTimeline();
};
timeline.addEventListener('pointerup', endDrag);
timeline.addEventListener('pointercancel', endDrag);

// --- the frame loop ------------------------------------------------------------------------------------
addEventListener('resize', drawTimeline);  // the view fits itself

let lastNow = 0;
let lastTime = state.time;
let frames = 0;

/** Moves the playhead by dt seconds with the loop rule; names the markers crossed. */
function advance(dt: number): void {
  const d = clip.duration();
  if (!state.playing || !(d > 0)) return;
  let t = state.time + dt * state.speed * direction;
  if (t > d || t < 0) {
    if (state.loop === 'once') {
      t = Math.min(Math.max(t, 0), d);
      state.playing = false;
    } else if (state.loop === 'repeat') {
      t = ((t % d) + d) % d;
    } else {
      direction = -direction;
      t = t > d ? 2 * d - t : -t;
    }
  }
  const crossed: string[] = [];
  for (let m = 0; m < clip.markerCount(); m++) {
    const mt = clip.markerTime(m);
    if ((mt > Math.min(lastTime, t) && mt <= Math.max(lastTime, t)) && Math.abs(t - lastTime) < d / 2) crossed.push(clip.markerName(m));
  }
  if (crossed.length) markersEl.textContent = `marker: ${crossed.join(', ')} at ${t.toFixed(2)} s`;
  state.time = t;
}

function frame(now: number): void {
  hud.frame(now);
  const dt = lastNow > 0 ? Math.min(0.1, (now - lastNow) / 1000) : 0;
  lastNow = now;
  advance(dt);
  lastTime = state.time;
  if (clip.trackCount() > 0) apply(hud.engineCall(() => clip.sample(state.time)));
  renderer.render(scene, camera);
  if (++frames % 2 === 0 || !state.playing) drawTimeline();
  requestAnimationFrame(frame);
}

openJson(examples[state.example], state.example);
fitView();
drawTimeline();
requestAnimationFrame(frame);

// For the browser tests: the page's state, read-only views, and the engine.
interface StudioHooks {
  ready: boolean;
  engine: typeof kinema;
  clip: AnimClip;
  state: typeof state;
  objectState(name: string): { position: number[]; quaternion: number[]; scale: number[]; color: number[]; opacity: number } | null;
  keyPixel(track: number, key: number, c: number): [number, number];
  curve(track: number, c: number): number[];
  gltfNodeCount(): number;
}
const hooks: StudioHooks = {
  ready: true,
  engine: kinema,
  clip,
  state,
  objectState(name) {
    const b = byName.get(name);
    const o = b?.object ?? gltfRoot?.getObjectByName(name);
    if (!o) return null;
    const m = b?.materials[0];
    return {
      position: o.position.toArray(),
      quaternion: o.quaternion.toArray(),
      scale: o.scale.toArray(),
      color: m ? [m.color.r, m.color.g, m.color.b] : [],
      opacity: m ? m.opacity : 1,
    };
  },
  keyPixel(track, key, c) {
    const L = layout ?? computeLayout();
    const stride = 1 + clip.trackComponents(track);
    const keys = clip.keys(track);
    const r = timeline.getBoundingClientRect();
    return [r.left + xOf(L, keys[key * stride]), r.top + yOf(L, keys[key * stride + 1 + c])];
  },
  curve(track, c) {
    return Array.from(clip.curve(track, c, 0, clip.duration(), 64));
  },
  gltfNodeCount() {
    return gltfNodes.size;
  },
};
(window as unknown as { __studio: StudioHooks }).__studio = hooks;

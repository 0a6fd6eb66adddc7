// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The motion capture page. A BVH capture plays on a stick figure (left) and, beside it, retargeted by
// Kinema onto a glTF character (RiggedFigure or CesiumMan from the shared samples, or a .glb of your
// own), skinned on the GPU by three.js from Kinema's matrices. The page opens on Kinema's own
// procedural walk (scenes/mocap/walk.bvh, written by `kinema walk`); open any BVH by the picker or
// by dropping it on the view. The feet's contacts are drawn on the floor, each as the path its ankle
// slides while planted (a dot when it holds still), and the measured foot skate is shown live, with
// foot-skate removal and a low-pass filter toggled in the panel; the bone maps are an editable
// table; scrub, speed and loop; export the character with its new animation as glTF, or the motion
// as BVH.
//
// URL flags: ?model=RiggedFigure|CesiumMan, ?autoplay=0 (paused, for tests).
import GUI, { type Controller } from 'lil-gui';
import * as THREE from 'three';
import { GLTFLoader, type GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';

import walkBvh from '../../scenes/mocap/walk.bvh?raw';
import './style.css';
import { loadEngine } from './engine';
import { download, onFilesDropped } from './files';
import { FrameHud } from './hud';
import type { MocapStudio } from './kinema';
import { fetchModel, servedModels, skinFromEngine } from './models';
import { addStudioLights, createView3d } from './view3d';

const kinema = await loadEngine();
const hud = new FrameHud();
const params = new URLSearchParams(location.search);
const studio: MocapStudio = new kinema.MocapStudio();

const state = {
  model: params.get('model') ?? 'RiggedFigure',
  playing: params.get('autoplay') !== '0',
  speed: 1,
  loop: true,
  time: 0,
  follow: true,
  // retargeting and clean-up
  rootMotion: true,
  alignRest: true,
  limbIk: true,
  filter: 0,
  fixFeet: false,
  fps: 30,
  showContacts: true,
};

const errorEl = document.getElementById('error')!;
const infoEl = document.getElementById('info')!;
const mapEl = document.getElementById('bone-map')!;
const showError = (m: string) => {
  errorEl.textContent = m;
};

// --- the view --------------------------------------------------------------------------------------
const { view, renderer, scene, camera, controls, resize } = createView3d(45, 0.01, 200);
addStudioLights(scene);
const grid = new THREE.GridHelper(40, 80, 0x2a2e36, 0x1c1f25);
scene.add(grid);
camera.position.set(0.4, 1.5, 4.2);
controls.target.set(-0.5, 0.9, 0);
controls.update();
// The stick figure stands this far to the character's right (the viewer's left).
const stickOffset = new THREE.Vector3(-1.1, 0, 0);

// --- the stick figure (the capture) -------------------------------------------------------------------
let captureName = '';
const stick = new THREE.Group();
scene.add(stick);
let stickBones = new THREE.LineSegments();
let stickJoints = new THREE.InstancedMesh(new THREE.SphereGeometry(1, 10, 6), new THREE.MeshStandardMaterial({ color: 0xffd23f }), 1);

function buildStick(): void {
  stick.clear();
  const n = studio.captureJointCount();
  const segments = new THREE.BufferGeometry();
  segments.setAttribute('position', new THREE.BufferAttribute(new Float32Array(6 * n), 3));
  stickBones = new THREE.LineSegments(segments, new THREE.LineBasicMaterial({ color: 0xffd23f }));
  stickBones.frustumCulled = false;
  stickJoints = new THREE.InstancedMesh(new THREE.SphereGeometry(1, 10, 6), new THREE.MeshStandardMaterial({ color: 0xffe89a }), n);
  stickJoints.frustumCulled = false;
  stick.add(stickBones, stickJoints);
}

// The capture scaled to the character's size (the retargeter's hip-height ratio), or to 1.7 m tall.
let stickScale = 1;
function drawStick(t: number): void {
  if (!studio.hasCapture()) return;
  const p = studio.capturePositions(t);
  const n = studio.captureJointCount();
  const line = stickBones.geometry.getAttribute('position') as THREE.BufferAttribute;
  const a = line.array as Float32Array;
  const m = new THREE.Matrix4();
  const s = stickScale;
  // The capture's hips travel as they do in the file (scaled), beside the character's.
  for (let j = 0; j < n; j++) {
    const q = studio.captureParent(j);
    const from = q < 0 ? j : q;
    for (let c = 0; c < 3; c++) {
      a[6 * j + c] = p[3 * from + c] * s;
      a[6 * j + 3 + c] = p[3 * j + c] * s;
    }
    m.makeScale(0.018, 0.018, 0.018).setPosition(p[3 * j] * s, p[3 * j + 1] * s, p[3 * j + 2] * s);
    stickJoints.setMatrixAt(j, m);
  }
  line.needsUpdate = true;
  stickJoints.instanceMatrix.needsUpdate = true;
  stick.position.copy(stickAnchor).add(stickOffset);
}

// Where the stick figure is drawn from: its hips at time 0 beside the character's (the retargeted
// hips start at the character's rest spot, the capture's wherever it was recorded).
const stickAnchor = new THREE.Vector3();
const hipsBone = 0;  // the human bones' first, in both maps
function placeStick(): void {
  const c = studio.capturePositions(0);
  const h = Math.max(0, studio.mappedJoint(0, hipsBone));
  stickAnchor.set(-c[3 * h] * stickScale, 0, -c[3 * h + 2] * stickScale);
  if (studio.hasMotion()) {
    studio.update(0);
    const p = studio.characterPositions();
    const t = Math.max(0, studio.mappedJoint(1, hipsBone));
    stickAnchor.x += p[3 * t];
    stickAnchor.z += p[3 * t + 2];
  }
}

async function openCapture(name: string, bytes: Uint8Array): Promise<void> {
  const message = hud.engineCall(() => studio.loadCapture(name, bytes));
  if (message) {
    showError(message);
    return;
  }
  showError('');
  captureName = name;
  state.time = 0;
  buildStick();
  const p = studio.capturePositions(0);
  let top = -Infinity;
  let bottom = Infinity;
  for (let j = 0; j < studio.captureJointCount(); j++) {
    top = Math.max(top, p[3 * j + 1]);
    bottom = Math.min(bottom, p[3 * j + 1]);
  }
  stickScale = 1.7 / Math.max(1e-6, top - bottom);
  placeStick();
  retarget();
}

// --- the character -------------------------------------------------------------------------------------
const character = new THREE.Group();
scene.add(character);
let skinned: THREE.SkinnedMesh[] = [];
let availableModels: string[] = [];
let characterLabel = '';
let characterChanged = false;  // the camera and the stick figure's place follow a new character's size

async function openCharacter(label: string, load: () => string, gltf: () => Promise<GLTF>): Promise<void> {
  const message = hud.engineCall(load);
  if (message) {
    showError(message);
    return;
  }
  characterLabel = label;
  characterChanged = true;
  for (const o of skinned) o.removeFromParent();
  character.clear();
  skinned = [];
  const loaded = await gltf();
  character.add(loaded.scene);
  skinned = skinFromEngine(loaded, (skin) => studio.skinMatrices(skin));
  retarget();
}

// A sample served under models/ (the glTF samples beside the checkout): Kinema reads the .gltf and its
// .bin, three.js draws the meshes.
async function openModel(name: string): Promise<void> {
  if (!availableModels.includes(name)) {
    showError(`${name} is not served here: the studio serves ../shared/data/gltf when it is beside the checkout (or open a .glb)`);
    return;
  }
  const served = await fetchModel(name);
  for (const [uri, bytes] of served.buffers) studio.addCharacterFile(uri, bytes);
  await openCharacter(name, () => studio.loadCharacter(served.file, served.bytes), async () => served.gltf);
}

// --- retargeting ------------------------------------------------------------------------------------
// The floor marks: per contact, the path the ankle slides while planted (its length is the skate).
const marks = new THREE.Group();
scene.add(marks);
const footColours = [0xff9f43, 0x48dbfb];
let contactRuns: { foot: number; first: number; last: number }[][] = [[], []];
const nowMarkers = [0, 1].map((k) => {
  const ring = new THREE.Mesh(new THREE.RingGeometry(0.035, 0.05, 24).rotateX(-Math.PI / 2), new THREE.MeshBasicMaterial({ color: footColours[k] }));
  ring.visible = false;
  scene.add(ring);
  return ring;
});

function retarget(): void {
  if (!studio.hasCapture() || !studio.hasCharacter()) return;
  studio.setOptions(state.rootMotion, state.alignRest, state.limbIk, state.filter, state.fixFeet, state.fps);
  const message = hud.engineCall(() => studio.retarget());
  showError(message);
  if (message) return;
  stickScale = studio.scale();
  if (characterChanged) {
    characterChanged = false;
    studio.update(0);
    const p = studio.characterPositions();
    let top = 0;
    for (let j = 0; j < studio.characterJointCount(); j++) top = Math.max(top, p[3 * j + 1]);
    figureHeight = Math.max(0.1, top * 1.1);
    stickOffset.set(-0.7 * figureHeight, 0, 0);
    frameFigures();
  }
  placeStick();
  state.time = Math.min(state.time, studio.duration());
  timeControl?.max(studio.duration());
  buildMarks();
  buildMapTable();
}

function buildMarks(): void {
  marks.clear();
  contactRuns = [[], []];
  const ground = studio.ground() + 0.003;
  for (const k of [0, 1] as const) {
    const on = studio.contacts(k);
    if (!on) continue;
    const ankles = Array.from(studio.ankles(k));
    const flags = Array.from(on);
    for (let f = 0; f < flags.length; f++) {
      if (!flags[f] || (f > 0 && flags[f - 1])) continue;
      let last = f;
      while (last + 1 < flags.length && flags[last + 1]) last++;
      contactRuns[k].push({ foot: k, first: f, last });
      const points: THREE.Vector3[] = [];
      for (let g = f; g <= last; g++) points.push(new THREE.Vector3(ankles[3 * g], ground, ankles[3 * g + 2]));
      const dot = new THREE.Mesh(new THREE.CircleGeometry(0.02, 16).rotateX(-Math.PI / 2), new THREE.MeshBasicMaterial({ color: footColours[k] }));
      dot.position.copy(points[0]);
      marks.add(dot, new THREE.Line(new THREE.BufferGeometry().setFromPoints(points), new THREE.LineBasicMaterial({ color: footColours[k] })));
    }
  }
}

// --- the bone maps: an editable table -------------------------------------------------------------------
function buildMapTable(): void {
  const options = (side: 0 | 1) => {
    const n = side === 0 ? studio.captureJointCount() : studio.characterJointCount();
    const name = (j: number) => (side === 0 ? studio.captureJointName(j) : studio.characterJointName(j));
    return ['<option value="-1">—</option>', ...Array.from({ length: n }, (_, j) => `<option value="${j}">${escape(name(j))}</option>`)].join('');
  };
  const captureOptions = options(0);
  const characterOptions = options(1);
  const rows = ['<tr><th>bone</th><th>capture</th><th>character</th></tr>'];
  for (let b = 0; b < studio.boneCount(); b++) {
    rows.push(`<tr><td>${studio.boneName(b)}</td><td><select data-side="0" data-bone="${b}">${captureOptions}</select></td>` +
      `<td><select data-side="1" data-bone="${b}">${characterOptions}</select></td></tr>`);
  }
  mapEl.innerHTML = rows.join('');
  for (const select of mapEl.querySelectorAll('select')) {
    const side = Number(select.dataset.side) as 0 | 1;
    select.value = String(studio.mappedJoint(side, Number(select.dataset.bone)));
  }
}
mapEl.addEventListener('change', (e) => {
  const select = e.target as HTMLSelectElement;
  studio.setMappedJoint(Number(select.dataset.side) as 0 | 1, Number(select.dataset.bone), Number(select.value));
  retarget();
});
const escape = (s: string) => s.replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]!);

// --- files -----------------------------------------------------------------------------------------
const picker = document.getElementById('open-file') as HTMLInputElement;
picker.addEventListener('change', () => {
  void openFiles([...(picker.files ?? [])]);
  picker.value = '';
});
onFilesDropped(view, (files) => void openFiles(files));

async function openFiles(files: File[]): Promise<void> {
  const bvh = files.find((f) => /\.bvh$/i.test(f.name));
  const glb = files.find((f) => /\.glb$/i.test(f.name));
  const map = files.find((f) => /\.json$/i.test(f.name));
  if (!bvh && !glb && !map) {
    showError('open a .bvh capture, a .glb character or a kinema-bone-map .json');
    return;
  }
  if (glb) {
    const bytes = await glb.arrayBuffer();
    await openCharacter(glb.name, () => studio.loadCharacter(glb.name, new Uint8Array(bytes)), () => new GLTFLoader().parseAsync(bytes, ''));
  }
  if (bvh) await openCapture(bvh.name, new Uint8Array(await bvh.arrayBuffer()));
  if (map) {
    const message = studio.loadMap(1, await map.text());
    showError(message);
    if (!message) retarget();
  }
}

function exportGlb(): void {
  const bytes = studio.exportGlb();
  if (!bytes) {
    showError(studio.error());
    return;
  }
  download(new Blob([bytes.slice()], { type: 'model/gltf-binary' }), `${characterLabel.replace(/\.[^.]*$/, '')}-retargeted.glb`);
}
function exportBvh(): void {
  const text = studio.exportBvh();
  if (!text) {
    showError(studio.error());
    return;
  }
  download(new Blob([text], { type: 'text/plain' }), `${characterLabel.replace(/\.[^.]*$/, '')}-retargeted.bvh`);
}

// --- the panel -------------------------------------------------------------------------------------------
const gui = new GUI({ container: document.getElementById('gui')!, title: 'Motion capture' });
const playback = gui.addFolder('Playback');
playback.add({ open: () => picker.click() }, 'open').name('open a .bvh, .glb or bone map…');
playback.add(state, 'playing').name('play');
let timeControl: Controller | null = playback.add(state, 'time', 0, 1, 0.001).name('time (s)').listen();
playback.add(state, 'speed', 0.1, 2, 0.05);
playback.add(state, 'loop');
playback.add(state, 'follow').name('camera follows');
const characterFolder = gui.addFolder('Character');
const modelControl = characterFolder.add(state, 'model', ['RiggedFigure', 'CesiumMan']).onChange(() => void openModel(state.model));
const retargetFolder = gui.addFolder('Retargeting');
retargetFolder.add(state, 'rootMotion').name('hips travel (root motion)').onChange(retarget);
retargetFolder.add(state, 'alignRest').name('align rest poses').onChange(retarget);
retargetFolder.add(state, 'limbIk').name('hands and feet by IK').onChange(retarget);
retargetFolder.add(state, 'fps', 10, 120, 1).name('frames a second').onFinishChange(retarget);
const cleanupFolder = gui.addFolder('Clean-up');
cleanupFolder.add(state, 'fixFeet').name('foot-skate removal').onChange(retarget);
cleanupFolder.add(state, 'filter', 0, 14, 0.5).name('low-pass (Hz, 0: off)').onFinishChange(retarget);
cleanupFolder.add(state, 'showContacts').name('contacts on the floor');
const exportFolder = gui.addFolder('Export');
exportFolder.add({ exportGlb }, 'exportGlb').name('character + motion (.glb)');
exportFolder.add({ exportBvh }, 'exportBvh').name('motion (.bvh)');
exportFolder.add({ saveMap: () => download(new Blob([studio.mapJson(1)], { type: 'application/json' }), 'character.bone-map.json') }, 'saveMap')
  .name('character bone map (.json)');
exportFolder.add({ reset: () => {
  studio.guessMaps();
  retarget();
} }, 'reset').name('bone maps: guess again');

// --- each frame -------------------------------------------------------------------------------------
const cm = (v: number) => `${(100 * v).toFixed(2)} cm`;
let shownSkate = [0, 0];
function showInfo(frame: number): void {
  if (!studio.hasMotion()) {
    infoEl.innerHTML = '';
    return;
  }
  const now = studio.skateAt(frame);
  shownSkate = [now[0], now[1]];
  const rows: [string, string, string?][] = [
    ['capture', `${escape(captureName)}: ${studio.captureFrameCount()} frames at ${(1 / studio.captureFrameTime()).toFixed(0)} fps`],
    ['character', `${escape(characterLabel)}: ${studio.bonesRetargeted()} bones retargeted, hips ×${studio.scale().toFixed(3)}`],
    ['frame', `${frame} of ${studio.frameCount()} (${state.fps} fps)`],
    ['foot skate (worst contact)', state.fixFeet ? `${cm(studio.skateAfter())} (was ${cm(studio.skateBefore())})` : cm(studio.skateBefore()), 'skate'],
    ['slid so far, left foot', now[0] > 0 || isPlanted(0, frame) ? cm(now[0]) : 'in the air', 'skate-left'],
    ['slid so far, right foot', now[1] > 0 || isPlanted(1, frame) ? cm(now[1]) : 'in the air', 'skate-right'],
  ];
  infoEl.innerHTML = rows.map(([k, v, id]) => `<tr><td>${k}</td><td${id ? ` id="${id}"` : ''}>${v}</td></tr>`).join('');
}
const isPlanted = (k: number, frame: number) => contactRuns[k].some((r) => r.first <= frame && frame <= r.last);

// Between the two figures at hip height (the character's hips as posed last).
let figureHeight = 1.7;
function middle(): THREE.Vector3 {
  const p = studio.characterPositions();
  const t = Math.max(0, studio.mappedJoint(1, hipsBone));
  return new THREE.Vector3(p[3 * t] + 0.5 * stickOffset.x, 0.55 * figureHeight, p[3 * t + 2]);
}
// The camera in front of both figures (which face +z), far enough for their height.
function frameFigures(): void {
  studio.update(state.time);
  controls.target.copy(middle());
  camera.position.copy(controls.target).add(new THREE.Vector3(0.0, 0.3, 2.8).multiplyScalar(figureHeight));
  controls.update();
}

let previous = performance.now();
let frames = 0;
const hips = new THREE.Vector3();
function frame(now: number): void {
  hud.frame(now);
  const dt = Math.min(0.05, (now - previous) / 1000);
  previous = now;
  const duration = studio.hasMotion() ? studio.duration() : studio.captureDuration();
  if (state.playing && duration > 0) {
    state.time += dt * state.speed;
    if (state.time > duration) state.time = state.loop ? state.time % duration : duration;
  }
  hud.engineCall(() => {
    drawStick(state.time);
    studio.update(state.time);
  });
  const f = studio.hasMotion() ? Math.min(studio.frameCount() - 1, Math.round(state.time / studio.frameTime())) : 0;
  marks.visible = state.showContacts;
  if (studio.hasMotion()) {
    for (const k of [0, 1]) {
      const a = studio.ankles(k as 0 | 1);
      nowMarkers[k].visible = state.showContacts && isPlanted(k, f);
      nowMarkers[k].position.set(a[3 * f], studio.ground() + 0.004, a[3 * f + 2]);
    }
  }
  // The camera keeps the figures in view as they walk.
  if (state.follow && studio.hasMotion()) {
    hips.copy(middle()).sub(controls.target);
    hips.y = 0;
    controls.target.add(hips);
    camera.position.add(hips);
    controls.update();
  }
  showInfo(f);
  renderer.render(scene, camera);
  frames++;
  requestAnimationFrame(frame);
}

availableModels = await servedModels();
modelControl.options(['RiggedFigure', 'CesiumMan'].filter((m) => availableModels.includes(m)));
resize();
await openCapture('walk.bvh', new TextEncoder().encode(walkBvh));
await openModel(state.model);
requestAnimationFrame(frame);

// For the browser tests.
(window as unknown as { __studio: unknown }).__studio = {
  ready: true,
  state,
  studio,
  get frames() {
    return frames;
  },
  loaded: () => ({ capture: captureName, character: characterLabel, motion: studio.hasMotion(), meshes: skinned.length }),
  shownSkate: () => [...shownSkate],
  /** Both figures' hips where they are drawn (world space): side by side, the stick figure on the left. */
  hips: () => {
    const c = studio.capturePositions(state.time);
    const h = Math.max(0, studio.mappedJoint(0, hipsBone));
    const stickHips = new THREE.Vector3(c[3 * h], c[3 * h + 1], c[3 * h + 2]).multiplyScalar(stickScale).add(stick.position);
    studio.update(state.time);
    const p = studio.characterPositions();
    const t = Math.max(0, studio.mappedJoint(1, hipsBone));
    return { stick: stickHips.toArray(), character: [p[3 * t], p[3 * t + 1], p[3 * t + 2]], camera: camera.position.toArray(), target: controls.target.toArray() };
  },
  retarget,
};

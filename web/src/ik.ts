// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The skeletons and IK page. (a) A chain lab: forward kinematics first (the lecture's "move each joint
// one after another": pick a joint and turn it, or let the page turn each in turn), then inverse: drag
// the target with the gizmo and the chain follows, by any of Kinema's solvers, within its joint limits
// (hinge arcs and swing cones drawn at the joints), with reached, iterations, error and microseconds
// per solve shown live; a Y-shaped tree with two targets solved together. (b) A character (CesiumMan or
// RiggedFigure from the shared glTF samples) skinned on the GPU by three.js from Kinema's skinning
// matrices (one typed-array view per frame), its walk playing, its feet planted on rippled ground, its
// head following the mouse, and beside it the same pose skinned by Kinema with dual quaternions, to
// compare with linear blending on a twisted wrist.
//
// URL flags: ?scene=chain|tree|character, ?autoplay=0 (the character's clip paused, for tests).
import GUI from 'lil-gui';
import * as THREE from 'three';
import { TransformControls } from 'three/examples/jsm/controls/TransformControls.js';

import armChain from '../../scenes/ik/arm.json?raw';
import treeChain from '../../scenes/ik/tree-y.json?raw';
import './style.css';
import { loadEngine } from './engine';
import { FrameHud } from './hud';
import type { Figure, IkRig, IkSolver } from './kinema';
import { fetchModel, servedModels, skinFromEngine } from './models';
import { addStudioLights, createView3d } from './view3d';

const kinema = await loadEngine();
const hud = new FrameHud();
const params = new URLSearchParams(location.search);
const autoplay = params.get('autoplay') !== '0';

const solvers: IkSolver[] = ['fabrik', 'ccd', 'dls', 'sdls', 'jacobian-transpose', 'two-bone'];
const state = {
  scene: (params.get('scene') ?? 'chain') as 'chain' | 'arm' | 'tree' | 'character',
  mode: 'inverse' as 'inverse' | 'forward',
  joints: 6,
  bone: 0.25,
  limits: 'none' as 'none' | 'hinges' | 'cones',
  limitDegrees: 70,
  stiffness: 0,
  solver: 'fabrik' as IkSolver,
  tolerance: 0.001,
  maxIterations: 100,
  orient: false,
  // forward kinematics
  joint: 0,
  bend: 0,
  twist: 0,
  sweep: false,
  // the character
  model: 'CesiumMan',
  playing: autoplay,
  time: 0,
  plantFeet: true,
  lookAtMouse: true,
  amplitude: 0.05,
  wavelength: 0.9,
  tilt: 0.05,
  wristTwist: 0,
  dualQuaternion: true,
};

const errorEl = document.getElementById('error')!;
const solveEl = document.getElementById('solve')!;
const helpEl = document.getElementById('help')!;
const showError = (m: string) => {
  errorEl.textContent = m;
};

// --- the view ---------------------------------------------------------------------------------
const { view, renderer, scene, camera, controls, resize, ray } = createView3d(45, 0.01, 100);
camera.position.set(1.6, 1.4, 2.6);
controls.target.set(0, 0.8, 0);
camera.lookAt(controls.target);
addStudioLights(scene);
const grid = new THREE.GridHelper(6, 24, 0x2a2e36, 0x1c1f25);
scene.add(grid);

// --- (a) the chain lab -----------------------------------------------------------------------------
const rig: IkRig = new kinema.IkRig();
const lab = new THREE.Group();
scene.add(lab);
const jointMaterial = new THREE.MeshStandardMaterial({ color: 0xffb347, roughness: 0.5 });
const effectorMaterial = new THREE.MeshStandardMaterial({ color: 0x7cc4ff, roughness: 0.4 });
const boneMaterial = new THREE.MeshStandardMaterial({ color: 0xd9dde6, roughness: 0.6 });
const targetMaterial = new THREE.MeshStandardMaterial({ color: 0xff5c7a, roughness: 0.3, emissive: 0x401020 });
let jointMeshes: THREE.Mesh[] = [];
let boneMeshes: THREE.Mesh[] = [];
let limitLines: THREE.Line[] = [];
let restOffsets: THREE.Vector3[] = [];  // each joint's rest translation from its parent (from the file)
const targets: THREE.Mesh[] = [];
let activeTarget = 0;
const gizmo = new TransformControls(camera, renderer.domElement);
gizmo.setSize(0.8);
scene.add(gizmo.getHelper());
gizmo.addEventListener('dragging-changed', (e) => {
  controls.enabled = !(e as unknown as { value: boolean }).value;
});
let last = { reached: false, iterations: 0, error: 0, angularError: 0, micros: 0 };
let solveCount = 0;

/** The lab's chain as an IK chain file: `joints` joints up +y, limits of the chosen kind. */
function chainJson(): string {
  const joints = [];
  const limit = (state.limitDegrees * Math.PI) / 180;
  for (let i = 0; i < state.joints; i++) {
    const joint: Record<string, unknown> = { name: i === 0 ? 'root' : `j${i}`, translation: [0, i === 0 ? 0 : state.bone, 0] };
    if (i < state.joints - 1) {
      if (state.limits === 'hinges') joint.limit = { hinge: { axis: i % 2 === 0 ? [0, 0, 1] : [1, 0, 0], min: -limit, max: limit } };
      if (state.limits === 'cones') joint.limit = { ball: { axis: [0, 1, 0], up: [1, 0, 0], swing: [limit, 0.6 * limit], twist: [-limit / 2, limit / 2] } };
      if (state.stiffness > 0) joint.stiffness = state.stiffness;
    }
    joints.push(joint);
  }
  return JSON.stringify({ format: 'kinema-ik-chain', version: 1, name: 'lab chain', joints });
}

function buildLab(): void {
  const text = state.scene === 'arm' ? armChain : state.scene === 'tree' ? treeChain : chainJson();
  const message = rig.load(text);
  showError(message);
  if (message) return;
  for (const o of [...jointMeshes, ...boneMeshes, ...limitLines, ...targets]) lab.remove(o);
  jointMeshes = [];
  boneMeshes = [];
  limitLines = [];
  targets.length = 0;
  const n = rig.jointCount();
  // Rest offsets by name from the file (the rig's order is depth first, which the files already are).
  const file = JSON.parse(text) as { joints: { name: string; translation?: number[] }[] };
  const byName = new Map(file.joints.map((j) => [j.name, new THREE.Vector3(...(j.translation ?? [0, 0, 0]))]));
  restOffsets = [...Array(n).keys()].map((j) => byName.get(rig.jointName(j)) ?? new THREE.Vector3());
  const radius = state.scene === 'chain' ? Math.min(0.035, state.bone / 5) : 0.025;
  for (let j = 0; j < n; j++) {
    const isEffector = [...Array(rig.effectorCount()).keys()].some((k) => rig.effectorJoint(k) === j);
    const m = new THREE.Mesh(new THREE.SphereGeometry(radius, 20, 12), isEffector ? effectorMaterial : jointMaterial);
    jointMeshes.push(m);
    lab.add(m);
    if (rig.parent(j) >= 0) {
      const b = new THREE.Mesh(new THREE.CylinderGeometry(radius * 0.45, radius * 0.45, 1, 10), boneMaterial);
      boneMeshes.push(b);
      lab.add(b);
    }
    drawLimit(j, radius);
  }
  // One target per end effector, where it is at rest but moved off a little so that a solve shows.
  const p = rig.positions();
  for (let k = 0; k < rig.effectorCount(); k++) {
    const e = rig.effectorJoint(k);
    const t = new THREE.Mesh(new THREE.SphereGeometry(radius * 1.2, 20, 12), targetMaterial);
    t.position.set(p[3 * e] + 0.25 * (k === 0 ? 1 : -1), p[3 * e + 1] - 0.2, p[3 * e + 2] + 0.15);
    targets.push(t);
    lab.add(t);
  }
  activeTarget = 0;
  gizmo.attach(targets[0]);
  controls.target.set(0, state.scene === 'arm' ? 1.5 : (state.joints * state.bone) / 2, 0);
}

/** Hinges as arcs from min to max about their axis; ball limits as their swing cone's rim and ribs. */
function drawLimit(j: number, radius: number): void {
  const l = rig.limit(j);
  const kind = l[0];
  if (kind === 0) return;
  // The bone's rest direction in the joint's frame: towards its first child.
  let child = -1;
  for (let c = j + 1; c < rig.jointCount(); c++) if (rig.parent(c) === j) { child = c; break; }
  if (child < 0) return;
  const along = restOffsets[child].clone().normalize();
  const axis = new THREE.Vector3(l[1], l[2], l[3]).normalize();
  const size = Math.max(restOffsets[child].length() * 0.45, radius * 3);
  const points: THREE.Vector3[] = [];
  if (kind === 1) {
    // In the plane perpendicular to the hinge axis, from the bone's direction turned by min to max.
    const ref = along.clone().sub(axis.clone().multiplyScalar(along.dot(axis)));
    if (ref.lengthSq() < 1e-8) ref.set(1, 0, 0).cross(axis);
    ref.normalize();
    points.push(new THREE.Vector3());
    for (let i = 0; i <= 32; i++) {
      const a = l[7] + ((l[8] - l[7]) * i) / 32;
      points.push(ref.clone().applyAxisAngle(axis, a).multiplyScalar(size));
    }
    points.push(new THREE.Vector3());
  } else {
    const up = new THREE.Vector3(l[4], l[5], l[6]);
    up.sub(axis.clone().multiplyScalar(up.dot(axis))).normalize();
    const side = axis.clone().cross(up);
    const rim: THREE.Vector3[] = [];
    for (let i = 0; i <= 48; i++) {
      const phi = (2 * Math.PI * i) / 48;
      const s = up.clone().multiplyScalar(Math.cos(phi) * l[9]).add(side.clone().multiplyScalar(Math.sin(phi) * l[10]));
      const angle = s.length();
      rim.push(angle > 0 ? axis.clone().applyAxisAngle(s.normalize(), angle).multiplyScalar(size) : axis.clone().multiplyScalar(size));
    }
    for (let i = 0; i < 48; i += 6) points.push(new THREE.Vector3(), rim[i]);
    points.push(...rim);
  }
  const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(points), new THREE.LineBasicMaterial({ color: kind === 1 ? 0x8fe3a0 : 0xc49bff }));
  line.userData.joint = j;
  limitLines.push(line);
  lab.add(line);
}

const up = new THREE.Vector3(0, 1, 0);
function drawLab(): void {
  const p = rig.positions();
  const at = (j: number) => new THREE.Vector3(p[3 * j], p[3 * j + 1], p[3 * j + 2]);
  let b = 0;
  for (let j = 0; j < jointMeshes.length; j++) {
    jointMeshes[j].position.copy(at(j));
    const parent = rig.parent(j);
    if (parent < 0) continue;
    const from = at(parent), to = at(j);
    const bone = boneMeshes[b++];
    bone.position.copy(from).add(to).multiplyScalar(0.5);
    bone.scale.set(1, Math.max(from.distanceTo(to), 1e-6), 1);
    bone.quaternion.setFromUnitVectors(up, to.clone().sub(from).normalize());
  }
  for (const line of limitLines) {
    const j = line.userData.joint as number;
    const q = rig.limitFrame(j);
    line.position.copy(at(j));
    line.quaternion.set(q[0], q[1], q[2], q[3]);
  }
}

function solveLab(): void {
  if (state.mode !== 'inverse') return;
  for (let k = 0; k < targets.length; k++) {
    const t = targets[k].position;
    rig.setTarget(k, t.x, t.y, t.z);
    if (k === 0 && state.orient) {
      const q = targets[k].quaternion;
      rig.setOrientation(0, q.x, q.y, q.z, q.w);
    } else {
      rig.clearOrientation(k);
    }
  }
  const message = hud.engineCall(() => rig.solve(state.solver, state.tolerance, state.maxIterations));
  showError(message);
  if (message) return;
  solveCount++;
  last = { ...last, reached: rig.reached(), iterations: rig.iterations(), error: rig.error(), angularError: rig.angularError() };
  // The time per solve, measured on a copy of the pose a few times a second.
  if (solveCount % 20 === 1) last.micros = rig.timeSolve(state.solver, state.tolerance, state.maxIterations, 3);
}

/** Forward kinematics: the chosen joint's local rotation from bend (about z, then x) and twist (about y). */
function applyForward(): void {
  const j = Math.min(state.joint, rig.jointCount() - 1);
  const q = new THREE.Quaternion().setFromEuler(new THREE.Euler((state.bend * Math.PI) / 360, (state.twist * Math.PI) / 180, (state.bend * Math.PI) / 180, 'YZX'));
  rig.setRotation(j, q.x, q.y, q.z, q.w);
}
let sweepPhase = 0;

function showSolve(): void {
  if (state.scene === 'character') {
    const rows: [string, string][] = figure
      ? [['feet planted', figure.feetReached() ? 'yes' : 'no'], ['ankle error', `${(figure.feetError() * 1000).toFixed(2)} mm`],
          ['head off target', `${((figure.headAngularError() * 180) / Math.PI).toFixed(2)}°`], ['rig', figure.rig()]]
      : [['model', 'not loaded']];
    solveEl.innerHTML = rows.map(([k, v]) => `<tr><td>${k}</td><td>${v}</td></tr>`).join('');
    return;
  }
  const rows: [string, string, string?][] = [
    ['reached', last.reached ? 'yes' : 'no', last.reached ? 'yes' : 'no'],
    ['iterations', String(last.iterations)],
    ['error', `${(last.error * 1000).toFixed(3)} mm`],
    ['angular error', `${((last.angularError * 180) / Math.PI).toFixed(3)}°`],
    ['time per solve', `${last.micros.toFixed(2)} µs`],
    ['reach', `${rig.reach(0).toFixed(3)} m`],
  ];
  solveEl.innerHTML = rows.map(([k, v, c]) => `<tr><td>${k}</td><td id="solve-${k.replace(/ /g, '-')}"${c ? ` class="${c}"` : ''}>${v}</td></tr>`).join('');
}

// --- (b) the character --------------------------------------------------------------------------------
let figure: Figure | null = null;
const character = new THREE.Group();
scene.add(character);
let skinnedMeshes: THREE.SkinnedMesh[] = [];
let dqMeshes: THREE.Mesh[] = [];
let ground: THREE.Mesh | null = null;
const lookTarget = new THREE.Vector3(0.6, 1.4, 1.5);
const facing = new THREE.Vector3(0, 0, 1);
const dqOffset = new THREE.Vector3(0.9, 0, 0);
const lookMarker = new THREE.Mesh(new THREE.SphereGeometry(0.03, 16, 10), targetMaterial);
character.add(lookMarker);
let availableModels: string[] = [];

async function loadCharacter(): Promise<void> {
  for (const o of [...skinnedMeshes, ...dqMeshes]) o.removeFromParent();
  skinnedMeshes = [];
  dqMeshes = [];
  figure?.delete();
  figure = null;
  if (!availableModels.includes(state.model)) {
    showError(`${state.model} is not served here: the studio serves ../shared/data/gltf when it is beside the checkout`);
    return;
  }
  const served = await fetchModel(state.model);
  const f = new kinema.Figure();
  for (const [uri, bytes] of served.buffers) f.addFile(uri, bytes);
  const message = f.load(served.file, served.bytes);
  if (message) {
    showError(message);
    f.delete();
    return;
  }
  figure = f;
  character.add(served.gltf.scene);
  skinnedMeshes = skinFromEngine(served.gltf, (skin) => figure?.skinMatrices(skin) ?? null);
  // The dual quaternion copy, skinned by Kinema on the CPU, beside it.
  for (let m = 0; m < Math.min(figure.meshCount(), skinnedMeshes.length); m++) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * figure.meshVertexCount(m)), 3));
    const index = skinnedMeshes[m].geometry.getIndex();
    if (index) geometry.setIndex(index);
    const mesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({ color: 0x9fc7ff, roughness: 0.55 }));
    mesh.frustumCulled = false;
    dqMeshes.push(mesh);
    character.add(mesh);
  }
  buildGround();
  // The camera in front of the figure, the head's target plane between them.
  const faces = figure.facing();
  facing.set(faces[0], 0, faces[2]);
  dqOffset.set(-facing.z, 0, facing.x).multiplyScalar(-0.9);
  for (const mesh of dqMeshes) mesh.position.copy(dqOffset);
  lookTarget.copy(facing).multiplyScalar(1.5).add(new THREE.Vector3(0, 1.3, 0));
  placeCamera();
}

function placeCamera(): void {
  const centre = dqOffset.clone().multiplyScalar(0.5).add(new THREE.Vector3(0, 0.8, 0));
  controls.target.copy(centre);
  camera.position.copy(centre).add(facing.clone().multiplyScalar(3.0)).add(new THREE.Vector3(0, 0.5, 0));
  controls.update();
}

function buildGround(): void {
  if (!figure) return;
  figure.setGround(state.amplitude, state.wavelength, state.tilt);
  ground?.removeFromParent();
  const g = new THREE.PlaneGeometry(4, 4, 120, 120).rotateX(-Math.PI / 2);
  const pos = g.getAttribute('position') as THREE.BufferAttribute;
  for (let i = 0; i < pos.count; i++) pos.setY(i, figure.groundHeight(pos.getX(i), pos.getZ(i)));
  g.computeVertexNormals();
  ground = new THREE.Mesh(g, new THREE.MeshStandardMaterial({ color: 0x3b5a3f, roughness: 0.9, flatShading: true }));
  character.add(ground);
}

function updateCharacter(dt: number): void {
  if (!figure) return;
  if (state.playing) state.time += dt;
  figure.setWristTwist((state.wristTwist * Math.PI) / 180);
  figure.setLookTarget(lookTarget.x, lookTarget.y, lookTarget.z);
  lookMarker.position.copy(lookTarget);
  lookMarker.visible = state.lookAtMouse;
  hud.engineCall(() => figure!.update(figure!.clipCount() > 0 ? 0 : -1, state.time, state.plantFeet, state.lookAtMouse));
  for (let m = 0; m < dqMeshes.length; m++) {
    dqMeshes[m].visible = state.dualQuaternion;
    if (!state.dualQuaternion) continue;
    const attr = dqMeshes[m].geometry.getAttribute('position') as THREE.BufferAttribute;
    (attr.array as Float32Array).set(hud.engineCall(() => figure!.skinnedPositions(m, 'dual-quaternion')));
    attr.needsUpdate = true;
    dqMeshes[m].geometry.computeVertexNormals();
  }
}

// The head follows the pointer: where the ray under it meets the plane 1.5 m in front of the figure.
view.addEventListener('pointermove', (e) => {
  if (state.scene !== 'character' || !state.lookAtMouse) return;
  const r = ray(e);
  const hit = new THREE.Vector3();
  if (r.intersectPlane(new THREE.Plane(facing.clone(), -1.5), hit)) lookTarget.copy(hit);
});

// --- the panel -------------------------------------------------------------------------------------
const gui = new GUI({ container: document.getElementById('gui')!, title: 'Skeletons and IK' });
gui.add(state, 'scene', { 'chain lab': 'chain', 'arm (limits from scenes/ik/arm.json)': 'arm', 'Y tree, two targets': 'tree', character: 'character' })
  .name('scene').onChange(switchScene);
const chainFolder = gui.addFolder('Chain');
chainFolder.add(state, 'mode', { 'inverse (drag the target)': 'inverse', 'forward (turn each joint)': 'forward' }).name('kinematics').onChange(switchScene);
chainFolder.add(state, 'joints', 2, 16, 1).onFinishChange(rebuild);
chainFolder.add(state, 'bone', 0.05, 0.5, 0.01).name('bone (m)').onFinishChange(rebuild);
chainFolder.add(state, 'limits', ['none', 'hinges', 'cones']).onChange(rebuild);
chainFolder.add(state, 'limitDegrees', 5, 180, 1).name('limit (°)').onFinishChange(rebuild);
chainFolder.add(state, 'stiffness', 0, 0.9, 0.05).onFinishChange(rebuild);
const solverFolder = gui.addFolder('Solver');
solverFolder.add(state, 'solver', solvers);
solverFolder.add(state, 'tolerance', 0.0001, 0.05, 0.0001).name('tolerance (m)');
solverFolder.add(state, 'maxIterations', 1, 500, 1).name('max iterations');
solverFolder.add(state, 'orient').name('orient the effector (gizmo: R rotates, T moves)');
const fkFolder = gui.addFolder('Forward kinematics');
const jointControl = fkFolder.add(state, 'joint', 0, 15, 1).onChange(() => { state.bend = 0; state.twist = 0; fkFolder.controllersRecursive().forEach((c) => c.updateDisplay()); });
fkFolder.add(state, 'bend', -120, 120, 1).name('bend (°)').onChange(applyForward);
fkFolder.add(state, 'twist', -180, 180, 1).name('twist (°)').onChange(applyForward);
fkFolder.add(state, 'sweep').name('turn each joint in turn');
fkFolder.add({ rest: () => rig.reset() }, 'rest').name('back to rest');
const characterFolder = gui.addFolder('Character');
characterFolder.add(state, 'model', ['CesiumMan', 'RiggedFigure']).onChange(() => void loadCharacter());
characterFolder.add(state, 'playing').name('play the walk');
characterFolder.add(state, 'plantFeet').name('plant the feet');
characterFolder.add(state, 'lookAtMouse').name('head follows the mouse');
characterFolder.add(state, 'amplitude', 0, 0.15, 0.005).name('ripple height (m)').onFinishChange(buildGround);
characterFolder.add(state, 'wavelength', 0.2, 3, 0.05).name('ripple length (m)').onFinishChange(buildGround);
characterFolder.add(state, 'tilt', -0.3, 0.3, 0.01).name('slope').onFinishChange(buildGround);
characterFolder.add(state, 'wristTwist', -180, 180, 1).name('wrist twist (°)');
characterFolder.add(state, 'dualQuaternion').name('dual quaternion copy (right)');

function rebuild(): void {
  buildLab();
  jointControl.max(rig.jointCount() - 1);
}

function switchScene(): void {
  const isCharacter = state.scene === 'character';
  lab.visible = !isCharacter;
  character.visible = isCharacter;
  grid.visible = !isCharacter;
  chainFolder.show(state.scene === 'chain');
  solverFolder.show(!isCharacter);
  fkFolder.show(!isCharacter && state.mode === 'forward');
  characterFolder.show(isCharacter);
  if (isCharacter) {
    gizmo.detach();
    placeCamera();
    if (!figure) void loadCharacter();
    helpEl.textContent = 'Left: three.js skins the mesh on the GPU (linear blend) with Kinema\'s joint matrices. Right: Kinema skins the same pose with dual quaternions (Kavan et al. 2007); twist the wrist to see linear blending collapse. The feet are planted on the ground (ray down, pelvis lowered, two-bone legs, ankles on the slope); the head turns towards the mouse with the turn spread over the spine.';
  } else {
    if (state.scene === 'tree' && !['fabrik', 'dls', 'sdls', 'jacobian-transpose'].includes(state.solver)) state.solver = 'fabrik';
    gui.controllersRecursive().forEach((c) => c.updateDisplay());
    rebuild();
    if (state.mode === 'forward') {
      gizmo.detach();
      rig.reset();
    }
    helpEl.textContent = state.mode === 'forward'
      ? 'Forward kinematics: each joint turns the bones after it; pick a joint and bend or twist it, or let the page turn each joint one after another.'
      : 'Drag the red target (the gizmo\'s centre moves it in the view plane, its arrows along an axis; click another target to move it). Green arcs: hinge limits; violet cones: swing limits. Every solver keeps to them.';
  }
  controls.update();
}

addEventListener('keydown', (e) => {
  if (e.key === 'r') gizmo.setMode('rotate');
  if (e.key === 't') gizmo.setMode('translate');
});
// Click a target to move it with the gizmo.
view.addEventListener('pointerdown', (e) => {
  if (state.scene === 'character' || gizmo.dragging) return;
  const caster = new THREE.Raycaster();
  caster.ray.copy(ray(e));
  const hit = caster.intersectObjects(targets)[0];
  if (hit) {
    activeTarget = targets.indexOf(hit.object as THREE.Mesh);
    gizmo.attach(targets[activeTarget]);
  }
});

// Which models the studio serves (the glTF samples beside the checkout, when they are there).
availableModels = await servedModels();

switchScene();
resize();

let previous = performance.now();
let frames = 0;
function frame(now: number): void {
  hud.frame(now);
  const dt = Math.min(0.05, (now - previous) / 1000);
  previous = now;
  if (state.scene === 'character') {
    updateCharacter(dt);
  } else {
    if (state.mode === 'forward' && state.sweep) {
      // The lecture's forward kinematics: each joint in turn swings out and back.
      sweepPhase += dt * 1.5;
      const n = rig.jointCount() - 1;
      const j = Math.floor(sweepPhase / Math.PI) % n;
      if (j !== state.joint) rig.reset();
      state.joint = j;
      state.bend = 45 * Math.sin(sweepPhase % Math.PI);
      state.twist = 0;
      applyForward();
    }
    solveLab();
    drawLab();
  }
  showSolve();
  renderer.render(scene, camera);
  frames++;
  requestAnimationFrame(frame);
}
requestAnimationFrame(frame);

// For the browser tests.
(window as unknown as { __studio: unknown }).__studio = {
  ready: true,
  state,
  get frames() {
    return frames;
  },
  rig,
  figure: () => figure,
  last: () => ({ ...last }),
  positions: () => Array.from(rig.positions()),
  target: (k: number) => targets[k].position.toArray(),
  effector: (k: number) => {
    const p = rig.positions();
    const e = rig.effectorJoint(k);
    return [p[3 * e], p[3 * e + 1], p[3 * e + 2]];
  },
  targetScreen: (k: number) => {
    const rect = renderer.domElement.getBoundingClientRect();
    const q = targets[k].position.clone().project(camera);
    return { x: rect.left + ((q.x + 1) / 2) * rect.width, y: rect.top + ((1 - q.y) / 2) * rect.height };
  },
  switchScene: (s: typeof state.scene) => {
    state.scene = s;
    switchScene();
  },
  characterLoaded: () => figure !== null && skinnedMeshes.length > 0,
  models: () => availableModels,
};

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The curve editor: drag the control points of a Bezier, Hermite, Catmull-Rom or B-spline curve and
// see the curve, its control polygon, its tangents, its basis functions, the continuity at each
// joint, and a ball that travels along it at parameter speed or at constant speed. Every number
// comes from the engine (wasm); this file only draws and handles input.
//
// URL flags: ?type=catmull-rom (the starting curve type), ?autoplay=0 (the ball stands still at 30%
// of its trip, for reproducible screenshots).
import GUI from 'lil-gui';
import * as THREE from 'three';

import './style.css';
import { loadEngine } from './engine';
import { FrameHud } from './hud';
import type { Curve2, CurveType } from './kinema';

const kinema = await loadEngine();
const hud = new FrameHud();
const params = new URLSearchParams(location.search);
const autoplay = params.get('autoplay') !== '0';

const types: CurveType[] = ['bezier', 'bezier-spline', 'hermite', 'catmull-rom', 'bspline'];

// The lecture's Bezier example, p0 = (100, 260) ... p3 = (404, 260) in its picture's pixels (y down),
// mapped to the editor's units: x' = (x - 252) / 50, y' = (215 - y) / 50.
const lecture = [100, 260, 160, 85, 255, 345, 404, 260].map((v, i) => (i % 2 === 0 ? (v - 252) / 50 : (215 - v) / 50));

const defaults: Record<CurveType, number[]> = {
  bezier: lecture,
  'bezier-spline': [-5, -1, -4, 2, -2, 2, -1, 0, 0, -2, 2, -2, 3, 0, 4, 2, 5, 1, 5.5, -1],
  hermite: [-4, -1, 0, 1.5, 4, -0.5],
  'catmull-rom': [-5, -1, -3.5, 1.5, -1, 1.8, -0.7, 1.6, 1.5, -1.5, 4, 0.5, 5, -1],
  bspline: [-5, -1, -4, 2, -1, 2.5, 0, -2, 2.5, -2, 4, 2, 5.5, 0],
};
const defaultTangents = [3, 4, 4, -3, 3, 3];

const state = {
  type: (types.includes(params.get('type') as CurveType) ? params.get('type') : 'bezier') as CurveType,
  continuity: 'C1' as 'C0' | 'C1' | 'C2',
  alpha: 0.5,
  degree: 3,
  clamped: false,
  closed: false,
  speed: 'constant' as 'parameter' | 'constant',
  duration: 4,
  playing: autoplay,
  showPolygon: true,
  showTangents: true,
  showTimingDots: true,
};

const points: Record<CurveType, number[]> = structuredClone(defaults);
let tangents = [...defaultTangents];
const curve: Curve2 = new kinema.Curve2();

// --- three.js scene ---------------------------------------------------------------------------
const view = document.getElementById('view')!;
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x101216);
const camera = new THREE.OrthographicCamera(-7, 7, 4, -4, -10, 10);

function makeLine(color: number, dashed = false): THREE.Line {
  const material = dashed
    ? new THREE.LineDashedMaterial({ color, dashSize: 0.15, gapSize: 0.1 })
    : new THREE.LineBasicMaterial({ color });
  const line = new THREE.Line(new THREE.BufferGeometry(), material);
  scene.add(line);
  return line;
}

const grid = new THREE.GridHelper(20, 20, 0x2a2e36, 0x1c1f25);
grid.rotation.x = Math.PI / 2;
grid.position.z = -1;
scene.add(grid);
const curveLine = makeLine(0x7cc4ff);
const polygonLine = makeLine(0x8a8f99, true);
const tangentLines = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0x9be37c }));
scene.add(tangentLines);
const ballTangent = makeLine(0xffb347);
const ball = new THREE.Mesh(new THREE.CircleGeometry(0.14, 32), new THREE.MeshBasicMaterial({ color: 0xffb347 }));
ball.position.z = 0.5;
scene.add(ball);
const dots = new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ color: 0xffe0a0, size: 5, sizeAttenuation: false }));
scene.add(dots);

// Draggable handles: control points (and Hermite tangent tips), one mesh each.
const handleGeometry = new THREE.CircleGeometry(0.12, 20);
const handles: THREE.Mesh[] = [];
function handleColor(i: number, n: number): THREE.Color {
  return new THREE.Color().setHSL(i / Math.max(1, n), 0.75, 0.6);
}
function syncHandleCount(n: number): void {
  while (handles.length < n) {
    const m = new THREE.Mesh(handleGeometry, new THREE.MeshBasicMaterial({ color: 0xffffff }));
    m.position.z = 0.4;
    scene.add(m);
    handles.push(m);
  }
  while (handles.length > n) scene.remove(handles.pop()!);
}

function setPositions(obj: THREE.Line | THREE.Points | THREE.LineSegments, xy: ArrayLike<number>): void {
  const n = xy.length / 2;
  const a = new Float32Array(3 * n);
  for (let i = 0; i < n; i++) {
    a[3 * i] = xy[2 * i];
    a[3 * i + 1] = xy[2 * i + 1];
  }
  obj.geometry.dispose();
  obj.geometry = new THREE.BufferGeometry().setAttribute('position', new THREE.BufferAttribute(a, 3));
}

// --- the side panel --------------------------------------------------------------------------
const gui = new GUI({ container: document.getElementById('gui')!, title: 'Curve editor' });
gui.add(state, 'type', types).name('curve type').onChange(rebuild);
const continuityCtl = gui.add(state, 'continuity', ['C0', 'C1', 'C2']).name('continuity').onChange(rebuild);
const alphaCtl = gui.add(state, 'alpha', 0, 1, 0.05).name('alpha (0 uniform, 0.5 centripetal, 1 chordal)').onChange(rebuild);
const closedCtl = gui.add(state, 'closed').name('closed').onChange(rebuild);
const degreeCtl = gui.add(state, 'degree', 1, 6, 1).name('degree').onChange(rebuild);
const clampedCtl = gui.add(state, 'clamped').name('clamped knots').onChange(rebuild);
gui.add(state, 'speed', ['parameter', 'constant']).name('ball speed').onChange(redraw);
gui.add(state, 'duration', 1, 20, 0.5).name('trip (s)');
gui.add(state, 'playing').name('play');
gui.add(state, 'showPolygon').name('control polygon').onChange(redraw);
gui.add(state, 'showTangents').name('tangents').onChange(redraw);
gui.add(state, 'showTimingDots').name('equal-time dots').onChange(redraw);
gui.add({ add: () => addPoint() }, 'add').name('add point');
gui.add({ remove: () => removePoint() }, 'remove').name('remove point');
gui.add({ reset: () => reset() }, 'reset').name('reset points');

const errorEl = document.getElementById('error')!;
const infoEl = document.getElementById('info')!;
const jointsEl = document.getElementById('joints') as HTMLTableElement;
const basisCanvas = document.getElementById('basis') as HTMLCanvasElement;

function updateControls(): void {
  const t = state.type;
  continuityCtl.show(t === 'bezier-spline');
  alphaCtl.show(t === 'catmull-rom');
  closedCtl.show(t === 'catmull-rom');
  degreeCtl.show(t === 'bspline');
  clampedCtl.show(t === 'bspline');
}

function addPoint(): void {
  const p = points[state.type];
  const step = state.type === 'bezier-spline' ? 3 : 1;
  for (let k = 0; k < step; k++) {
    const lx = p[p.length - 2], ly = p[p.length - 1];
    p.push(lx + 0.8, ly + (k % 2 === 0 ? 0.8 : -0.8));
  }
  if (state.type === 'hermite') tangents.push(2, 0);
  rebuild();
}

function removePoint(): void {
  const p = points[state.type];
  const step = state.type === 'bezier-spline' ? 3 : 1;
  if (p.length / 2 - step < 2) return;
  p.splice(p.length - 2 * step, 2 * step);
  if (state.type === 'hermite') tangents.splice(tangents.length - 2, 2);
  rebuild();
}

function reset(): void {
  points[state.type] = [...defaults[state.type]];
  tangents = [...defaultTangents];
  rebuild();
}

// --- building and drawing ------------------------------------------------------------------------
let redraws = 0;
let lastError = '';

function rebuild(): void {
  updateControls();
  const error = hud.engineCall(() => {
    curve.setType(state.type);
    curve.setPoints(points[state.type]);
    curve.setTangents(tangents);
    curve.setAlpha(state.alpha);
    curve.setDegree(state.degree);
    curve.setContinuity({ C0: 0, C1: 1, C2: 2 }[state.continuity]);
    curve.setClosed(state.closed);
    curve.setClamped(state.clamped);
    return curve.build();
  });
  lastError = error;
  errorEl.textContent = error;
  if (!error && state.type === 'bezier-spline') {
    // Show the handles where the continuity constraint puts them (C1 mirrors, C2 solves).
    points['bezier-spline'] = Array.from(curve.polygon());
  }
  redraw();
}

const names = ['none', 'C0', 'C1', 'C2'];

function redraw(): void {
  redraws++;
  const pts = points[state.type];
  const n = pts.length / 2;
  hud.engineCall(() => {
    setPositions(curveLine, curve.sample(512));
    setPositions(polygonLine, curve.polygon());
  });
  polygonLine.computeLineDistances();
  polygonLine.visible = state.showPolygon;

  const hermite = state.type === 'hermite';
  syncHandleCount(hermite ? 2 * n : n);
  for (let i = 0; i < n; i++) {
    handles[i].position.set(pts[2 * i], pts[2 * i + 1], 0.4);
    (handles[i].material as THREE.MeshBasicMaterial).color = handleColor(i, n);
  }
  const tips: number[] = [];
  if (hermite) {
    for (let i = 0; i < n; i++) {
      // The tangent handle sits at p + m / 3, where the equivalent Bezier handle is.
      const x = pts[2 * i] + tangents[2 * i] / 3, y = pts[2 * i + 1] + tangents[2 * i + 1] / 3;
      handles[n + i].position.set(x, y, 0.4);
      handles[n + i].scale.setScalar(0.7);
      (handles[n + i].material as THREE.MeshBasicMaterial).color = new THREE.Color(0x9be37c);
      tips.push(pts[2 * i], pts[2 * i + 1], x, y);
    }
  }
  setPositions(tangentLines, tips);
  tangentLines.visible = state.showTangents;

  // Equal-time dots: where the ball is at 24 equal steps of time, under the chosen speed.
  const dotXY: number[] = [];
  hud.engineCall(() => {
    for (let k = 0; k <= 24; k++) {
      const p = curve.pointAndTangent(parameterAt(k / 24));
      dotXY.push(p[0], p[1]);
    }
  });
  setPositions(dots, dotXY);
  dots.visible = state.showTimingDots;

  drawInfoAndJoints();
}

function parameterAt(f: number): number {
  if (state.speed === 'constant') return curve.parameterAtFraction(f);
  const a = curve.domainBegin(), b = curve.domainEnd();
  return a + (b - a) * f;
}

function drawInfoAndJoints(): void {
  const [a, b] = [curve.domainBegin(), curve.domainEnd()];
  const claimed = curve.claimedContinuity();
  infoEl.innerHTML = '';
  const lines = [
    `type: ${state.type}${lastError ? ' (last valid curve shown)' : ''}`,
    `domain: u in [${fmt(a)}, ${fmt(b)}]`,
    `length: ${fmt(curve.length())}`,
    `${state.type === 'hermite' ? 'equivalent Bezier points' : 'control points'}: ${curve.basisCount()}`,
    state.type === 'bezier' ? `degree: ${curve.basisCount() - 1}` : `claimed continuity: ${names[claimed + 1]}`,
  ];
  for (const l of lines) {
    const d = document.createElement('div');
    d.textContent = l;
    infoEl.appendChild(d);
  }
  const j = curve.joints();
  jointsEl.innerHTML = '';
  const head = jointsEl.insertRow();
  for (const h of ['u', 'C', 'G1', 'Δp', 'Δc′', 'Δc″', 'Δκ']) {
    const th = document.createElement('th');
    th.textContent = h;
    head.appendChild(th);
  }
  for (let k = 0; k < j.length; k += 7) {
    const row = jointsEl.insertRow();
    row.className = 'joint';
    const cells = [fmt(j[k]), names[j[k + 5] + 1], j[k + 6] ? 'yes' : 'no', gap(j[k + 1]), gap(j[k + 2]), gap(j[k + 3]), gap(j[k + 4])];
    for (const c of cells) row.insertCell().textContent = c;
  }
  if (j.length === 0) {
    const cell = jointsEl.insertRow().insertCell();
    cell.colSpan = 7;
    cell.style.textAlign = 'left';
    cell.textContent = 'one piece: no joints';
  }
}

function fmt(x: number): string {
  return Number.isFinite(x) ? String(Math.round(x * 1000) / 1000) : '-';
}
function gap(x: number): string {
  return x < 1e-9 ? '0' : x.toExponential(1);
}

// The basis functions over the domain, one colour per control point; the line marks the ball.
function drawBasis(u: number): void {
  const dpr = devicePixelRatio || 1;
  const w = basisCanvas.clientWidth * dpr, h = basisCanvas.clientHeight * dpr;
  if (basisCanvas.width !== w || basisCanvas.height !== h) {
    basisCanvas.width = w;
    basisCanvas.height = h;
  }
  const g = basisCanvas.getContext('2d')!;
  g.clearRect(0, 0, w, h);
  const pad = 24 * dpr;
  const x0 = pad, x1 = w - pad, y0 = h - pad, y1 = pad;
  g.strokeStyle = '#333';
  g.beginPath();
  g.moveTo(x0, y0);
  g.lineTo(x1, y0);
  g.moveTo(x0, y1);
  g.lineTo(x1, y1);
  g.stroke();
  g.fillStyle = '#999';
  g.font = `${11 * dpr}px monospace`;
  const [a, b] = [curve.domainBegin(), curve.domainEnd()];
  let rows: Float64Array;
  let m: number;
  let label: string;
  let domainA = a, domainB = b;
  const samples = 200;
  if (state.type === 'hermite') {
    // The four Hermite functions over the local parameter of the ball's segment.
    m = 4;
    rows = new Float64Array(samples * 4);
    for (let i = 0; i < samples; i++) rows.set(kinema.hermiteBasis(i / (samples - 1)), 4 * i);
    label = 'Hermite basis h00 h10 h01 h11 over s in [0, 1] of the current segment';
    domainA = 0;
    domainB = 1;
    u = u - Math.min(Math.floor(u), Math.round(b) - 1);
  } else {
    m = curve.basisCount();
    rows = hud.engineCall(() => curve.basisTable(samples).slice());
    label = `basis functions over u in [${fmt(a)}, ${fmt(b)}]`;
  }
  // Weights can leave [0, 1] (Hermite tangent functions, Catmull-Rom's outer points): widen to fit.
  let lo = 0, hi = 1;
  for (const v of rows) {
    lo = Math.min(lo, v);
    hi = Math.max(hi, v);
  }
  const yOf = (v: number) => y0 + ((y1 - y0) * (v - lo)) / (hi - lo);
  g.fillText(label, x0, 14 * dpr);
  g.fillText('1', 6 * dpr, yOf(1) + 4 * dpr);
  g.fillText('0', 6 * dpr, yOf(0) + 4 * dpr);
  g.strokeStyle = '#2a2e36';
  g.beginPath();
  g.moveTo(x0, yOf(0));
  g.lineTo(x1, yOf(0));
  g.stroke();
  g.lineWidth = 1.5 * dpr;
  for (let j = 0; j < m; j++) {
    g.strokeStyle = state.type === 'hermite' ? ['#ff7a7a', '#9be37c', '#7cc4ff', '#e3c77c'][j] : `#${handleColor(j, m).getHexString()}`;
    g.beginPath();
    for (let i = 0; i < samples; i++) {
      const x = x0 + ((x1 - x0) * i) / (samples - 1);
      const y = yOf(rows[i * m + j]);
      if (i === 0) g.moveTo(x, y);
      else g.lineTo(x, y);
    }
    g.stroke();
  }
  const ux = x0 + ((x1 - x0) * (u - domainA)) / (domainB - domainA || 1);
  g.strokeStyle = '#ffb347';
  g.lineWidth = 1 * dpr;
  g.beginPath();
  g.moveTo(ux, y0);
  g.lineTo(ux, y1);
  g.stroke();
}

// --- input: dragging handles -------------------------------------------------------------------
let dragging = -1;

function worldAt(ev: PointerEvent): THREE.Vector2 {
  const r = renderer.domElement.getBoundingClientRect();
  const ndc = new THREE.Vector2(((ev.clientX - r.left) / r.width) * 2 - 1, -((ev.clientY - r.top) / r.height) * 2 + 1);
  const v = new THREE.Vector3(ndc.x, ndc.y, 0).unproject(camera);
  return new THREE.Vector2(v.x, v.y);
}

renderer.domElement.addEventListener('pointerdown', (ev) => {
  const w = worldAt(ev);
  const pixel = (camera.right - camera.left) / renderer.domElement.clientWidth;
  let best = -1, bestD = 14 * pixel;
  handles.forEach((h, i) => {
    const d = Math.hypot(h.position.x - w.x, h.position.y - w.y);
    if (d < bestD) {
      best = i;
      bestD = d;
    }
  });
  if (best >= 0) {
    dragging = best;
    renderer.domElement.setPointerCapture(ev.pointerId);
  }
});

renderer.domElement.addEventListener('pointermove', (ev) => {
  if (dragging < 0) return;
  const w = worldAt(ev);
  const pts = points[state.type];
  const n = pts.length / 2;
  if (state.type === 'hermite' && dragging >= n) {
    const i = dragging - n;
    tangents[2 * i] = 3 * (w.x - pts[2 * i]);
    tangents[2 * i + 1] = 3 * (w.y - pts[2 * i + 1]);
  } else if (state.type === 'bezier-spline') {
    dragBezierSpline(pts, dragging, w);
  } else {
    pts[2 * dragging] = w.x;
    pts[2 * dragging + 1] = w.y;
  }
  rebuild();
});

// In a piecewise Bezier a joint carries its two handles along; with C1 the handle on the other
// side of a joint mirrors the one dragged, so the drag is what the user sees.
function dragBezierSpline(pts: number[], i: number, w: THREE.Vector2): void {
  const n = pts.length / 2;
  const dx = w.x - pts[2 * i], dy = w.y - pts[2 * i + 1];
  pts[2 * i] = w.x;
  pts[2 * i + 1] = w.y;
  if (i % 3 === 0) {
    for (const k of [i - 1, i + 1])
      if (k >= 0 && k < n) {
        pts[2 * k] += dx;
        pts[2 * k + 1] += dy;
      }
  } else if (state.continuity === 'C1') {
    const joint = i % 3 === 1 ? i - 1 : i + 1;
    const other = i % 3 === 1 ? i - 2 : i + 2;
    if (joint > 0 && joint < n - 1 && other >= 0 && other < n) {
      pts[2 * other] = 2 * pts[2 * joint] - w.x;
      pts[2 * other + 1] = 2 * pts[2 * joint + 1] - w.y;
    }
  }
}

const endDrag = () => {
  dragging = -1;
};
renderer.domElement.addEventListener('pointerup', endDrag);
renderer.domElement.addEventListener('pointercancel', endDrag);

// --- layout and the frame loop -------------------------------------------------------------------
function resize(): void {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setPixelRatio(devicePixelRatio || 1);
  renderer.setSize(w, h, false);
  const halfH = 4;
  const halfW = (halfH * w) / Math.max(1, h);
  camera.left = -halfW;
  camera.right = halfW;
  camera.top = halfH;
  camera.bottom = -halfH;
  camera.updateProjectionMatrix();
}
addEventListener('resize', resize);
resize();
rebuild();

let time = 0.3 * state.duration;
let last = performance.now();
let frames = 0;

function frame(now: number): void {
  hud.frame(now);
  if (state.playing) time += (now - last) / 1000;
  last = now;
  const f = (time % state.duration) / state.duration;
  const [u, p] = hud.engineCall(() => {
    const uu = parameterAt(f);
    return [uu, curve.pointAndTangent(uu).slice()] as const;
  });
  ball.position.set(p[0], p[1], 0.5);
  const scale = 0.25;
  setPositions(ballTangent, [p[0], p[1], p[0] + p[2] * scale, p[1] + p[3] * scale]);
  ballTangent.visible = state.showTangents;
  drawBasis(u);
  renderer.render(scene, camera);
  frames++;
  requestAnimationFrame(frame);
}
requestAnimationFrame(frame);

// Hooks for the browser tests: what was drawn, and where each handle is on the screen.
function handleScreen(i: number): { x: number; y: number } {
  const v = handles[i].position.clone().project(camera);
  const r = renderer.domElement.getBoundingClientRect();
  return { x: r.left + ((v.x + 1) / 2) * r.width, y: r.top + ((1 - v.y) / 2) * r.height };
}
(window as unknown as { __studio: object }).__studio = {
  page: 'curves',
  get ready() {
    return frames > 0;
  },
  get frames() {
    return frames;
  },
  get redraws() {
    return redraws;
  },
  get error() {
    return lastError;
  },
  curveSamples: () => Array.from(curve.sample(64)),
  handleCount: () => handles.length,
  handleScreen,
  jointCount: () => curve.joints().length / 7,
  setType: (t: CurveType) => {
    state.type = t;
    gui.controllersRecursive().forEach((c) => c.updateDisplay());
    rebuild();
  },
};

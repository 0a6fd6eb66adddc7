// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The lecture's example for every integrator side by side: mass 0.1 kg, x(0) = (0, 0),
// v(0) = (1, 2) m/s, force (0, -10) N, dt = 0.1 s (scenes/lecture-euler.json), run by the engine with
// each integrator. The left plot shows the paths against the exact one, the right one the error at
// the end time against dt on log axes (the slope is the integrator's order), and the tables the
// first steps and the final errors. With linear drag c the exact path is still closed-form:
// v(t) = v_inf + (v0 - v_inf) e^(-c t / m), v_inf = F / c.
import GUI from 'lil-gui';

import lecture from '../../scenes/lecture-euler.json?raw';
import './style.css';
import { loadEngine } from './engine';

const kinema = await loadEngine();
const base = JSON.parse(lecture);
const integrators = ['explicitEuler', 'semiImplicitEuler', 'velocityVerlet', 'rk4'] as const;
type Name = (typeof integrators)[number];
const colours: Record<Name, string> = { explicitEuler: '#ff6b5a', semiImplicitEuler: '#f2c14e', velocityVerlet: '#5ac8fa', rk4: '#7bd88f' };
const labels: Record<Name, string> = { explicitEuler: 'explicit Euler (the lecture)', semiImplicitEuler: 'semi-implicit Euler', velocityVerlet: 'velocity Verlet', rk4: 'RK4' };

const state = {
  dt: base.dt as number,
  duration: 0.4,
  mass: base.emitters[0].mass as number,
  vx: 1,
  vy: 2,
  force: base.forces.force[1] as number,
  drag: 0,
  show: Object.fromEntries(integrators.map((n) => [n, true])) as Record<Name, boolean>,
};

const world = new kinema.ParticleWorld();
const errorEl = document.getElementById('error')!;

function sceneJson(integrator: Name, dt: number): string {
  const s = structuredClone(base);
  s.integrator = integrator;
  s.dt = dt;
  s.forces = { gravity: [0, 0, 0], force: [0, state.force, 0], linearDrag: state.drag };
  const speed = Math.hypot(state.vx, state.vy);
  s.emitters[0].direction = speed > 0 ? [state.vx, state.vy, 0] : [1, 0, 0];
  s.emitters[0].speed = speed;
  s.emitters[0].mass = state.mass;
  return JSON.stringify(s);
}

/** The exact position at time t (constant force, optional linear drag). */
function exact(t: number): [number, number] {
  const m = state.mass;
  const c = state.drag;
  const v0 = [state.vx, state.vy];
  const f = [0, state.force];
  if (c === 0) return [v0[0] * t + (0.5 * f[0] * t * t) / m, v0[1] * t + (0.5 * f[1] * t * t) / m];
  const k = c / m;
  return [0, 1].map((i) => {
    const vInf = f[i] / c;
    return vInf * t + ((v0[i] - vInf) / k) * (1 - Math.exp(-k * t));
  }) as [number, number];
}

/** The engine's positions after each step of dt up to the duration (the first entry is the start). */
function run(integrator: Name, dt: number): [number, number][] | string {
  const error = world.load(sceneJson(integrator, dt));
  if (error) return error;
  const steps = Math.max(1, Math.round(state.duration / dt));
  // The burst is emitted at the start of the first step and integrated in it: step k gives x(k dt).
  const path: [number, number][] = [[0, 0]];
  const x = () => world.column('position_x')!;
  const y = () => world.column('position_y')!;
  for (let k = 0; k < steps; k++) {
    const e = world.step(dt);
    if (e) return e;
    path.push([x()[0], y()[0]]);
  }
  return path;
}

// --- drawing -----------------------------------------------------------------------------------
const pathsCanvas = document.getElementById('paths') as HTMLCanvasElement;
const errorsCanvas = document.getElementById('errors') as HTMLCanvasElement;

interface Frame { x0: number; x1: number; y0: number; y1: number; left: number; top: number; width: number; height: number }
function toScreen(f: Frame, x: number, y: number): [number, number] {
  return [f.left + ((x - f.x0) / (f.x1 - f.x0)) * f.width, f.top + (1 - (y - f.y0) / (f.y1 - f.y0)) * f.height];
}

function axes(g: CanvasRenderingContext2D, f: Frame, xLabel: string, yLabel: string, ticks: (v: number) => string, logTicks = false): void {
  g.strokeStyle = '#3a3f4a';
  g.fillStyle = '#9aa3b2';
  g.font = '12px system-ui, sans-serif';
  g.lineWidth = 1;
  g.strokeRect(f.left, f.top, f.width, f.height);
  const step = (a: number, b: number) => (logTicks ? 1 : Math.pow(10, Math.floor(Math.log10((b - a) / 2))));
  for (let v = Math.ceil(f.x0 / step(f.x0, f.x1)) * step(f.x0, f.x1); v <= f.x1 + 1e-9; v += step(f.x0, f.x1)) {
    const [sx] = toScreen(f, v, f.y0);
    g.fillText(ticks(v), sx - 10, f.top + f.height + 16);
  }
  for (let v = Math.ceil(f.y0 / step(f.y0, f.y1)) * step(f.y0, f.y1); v <= f.y1 + 1e-9; v += step(f.y0, f.y1)) {
    const [, sy] = toScreen(f, f.x0, v);
    g.fillText(ticks(v), f.left - 44, sy + 4);
  }
  g.fillText(xLabel, f.left + f.width / 2 - 20, f.top + f.height + 32);
  g.save();
  g.translate(f.left - 52, f.top + f.height / 2 + 20);
  g.rotate(-Math.PI / 2);
  g.fillText(yLabel, 0, 0);
  g.restore();
}

function prepare(canvas: HTMLCanvasElement): CanvasRenderingContext2D {
  const w = canvas.clientWidth;
  const h = canvas.clientHeight;
  canvas.width = Math.round(w * devicePixelRatio);
  canvas.height = Math.round(h * devicePixelRatio);
  const g = canvas.getContext('2d')!;
  g.setTransform(devicePixelRatio, 0, 0, devicePixelRatio, 0, 0);
  g.fillStyle = '#101216';
  g.fillRect(0, 0, w, h);
  return g;
}

const paths = new Map<Name, [number, number][]>();
const dts = [0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625, 0.003125];
const errors = new Map<Name, number[]>();

function compute(): void {
  errorEl.textContent = '';
  for (const n of integrators) {
    const p = run(n, state.dt);
    if (typeof p === 'string') {
      errorEl.textContent = p;
      return;
    }
    paths.set(n, p);
    errors.set(
      n,
      dts.map((dt) => {
        const q = run(n, dt);
        if (typeof q === 'string') return NaN;
        const t = (q.length - 1) * dt;
        const e = exact(t);
        return Math.hypot(q[q.length - 1][0] - e[0], q[q.length - 1][1] - e[1]);
      }),
    );
  }
  draw();
  tables();
}

function samplesOfExact(): [number, number][] {
  return Array.from({ length: 101 }, (_, i) => exact((i / 100) * state.duration));
}

function draw(): void {
  // Paths.
  let g = prepare(pathsCanvas);
  const all = [...paths.values()].flat();
  const samples = samplesOfExact();
  const xs = [...all, ...samples].map((p) => p[0]);
  const ys = [...all, ...samples].map((p) => p[1]);
  const pad = (a: number, b: number) => (b - a) * 0.08 + 1e-6;
  const f: Frame = {
    x0: Math.min(...xs) - pad(Math.min(...xs), Math.max(...xs)), x1: Math.max(...xs) + pad(Math.min(...xs), Math.max(...xs)),
    y0: Math.min(...ys) - pad(Math.min(...ys), Math.max(...ys)), y1: Math.max(...ys) + pad(Math.min(...ys), Math.max(...ys)),
    left: 64, top: 30, width: pathsCanvas.clientWidth - 90, height: pathsCanvas.clientHeight - 80,
  };
  axes(g, f, 'x (m)', 'y (m)', (v) => v.toFixed(Math.abs(v) < 1 ? 2 : 1));
  g.strokeStyle = '#e6e6e6';
  g.setLineDash([5, 4]);
  g.beginPath();
  samples.forEach(([x, y], i) => (i ? g.lineTo(...toScreen(f, x, y)) : g.moveTo(...toScreen(f, x, y))));
  g.stroke();
  g.setLineDash([]);
  for (const n of integrators) {
    if (!state.show[n]) continue;
    g.strokeStyle = g.fillStyle = colours[n];
    g.lineWidth = 2;
    g.beginPath();
    paths.get(n)!.forEach(([x, y], i) => (i ? g.lineTo(...toScreen(f, x, y)) : g.moveTo(...toScreen(f, x, y))));
    g.stroke();
    for (const [x, y] of paths.get(n)!) {
      const [sx, sy] = toScreen(f, x, y);
      g.beginPath();
      g.arc(sx, sy, 3.5, 0, 2 * Math.PI);
      g.fill();
    }
  }
  legend(g, f.left + 10, f.top + 10, true);
  // Error against dt, log-log.
  g = prepare(errorsCanvas);
  const floor = 1e-9;
  const logs = [...errors.values()].flat().filter((e) => e > 0).map((e) => Math.log10(Math.max(e, floor)));
  const fe: Frame = {
    x0: Math.log10(dts[dts.length - 1]) - 0.2, x1: Math.log10(dts[0]) + 0.2,
    y0: Math.floor(Math.min(...logs, -8)), y1: Math.ceil(Math.max(...logs, 0)),
    left: 64, top: 30, width: errorsCanvas.clientWidth - 90, height: errorsCanvas.clientHeight - 80,
  };
  axes(g, fe, 'dt (s)', `error at t = ${state.duration} s (m)`, (v) => `1e${Math.round(v)}`, true);
  for (const n of integrators) {
    if (!state.show[n]) continue;
    g.strokeStyle = g.fillStyle = colours[n];
    g.lineWidth = 2;
    g.beginPath();
    errors.get(n)!.forEach((e, i) => {
      const p = toScreen(fe, Math.log10(dts[i]), Math.log10(Math.max(e, floor)));
      if (i) g.lineTo(...p);
      else g.moveTo(...p);
    });
    g.stroke();
  }
  legend(g, fe.left + 10, fe.top + 10, false);
}

function legend(g: CanvasRenderingContext2D, x: number, y: number, exactLine: boolean): void {
  g.font = '12px system-ui, sans-serif';
  let row = 0;
  if (exactLine) {
    g.fillStyle = '#e6e6e6';
    g.fillText('- - exact', x, y + 12);
    row++;
  }
  for (const n of integrators) {
    if (!state.show[n]) continue;
    g.fillStyle = colours[n];
    g.fillText(`● ${labels[n]}`, x, y + 12 + 16 * row++);
  }
}

/** The slope of log error against log dt over the three finest steps whose errors are above float
 *  rounding (about 1e-7 of the path's size per step); NaN when every error is rounding (exact). */
function order(e: number[]): number {
  const size = Math.max(...samplesOfExact().map((p) => Math.hypot(p[0], p[1])), 1e-3);
  const floor = Math.log10(2e-5 * size);
  const pts = e.map((v, i) => [Math.log10(dts[i]), Math.log10(v)] as const).filter(([, v]) => Number.isFinite(v) && v > floor);
  if (pts.length < 2) return NaN;
  const [a, b] = [pts[Math.max(0, pts.length - 3)], pts[pts.length - 1]];
  return (b[1] - a[1]) / (b[0] - a[0]);
}

function tables(): void {
  const rows = Math.min(3, paths.get('explicitEuler')!.length - 1);
  const fmt = (v: number) => (Math.abs(v) < 5e-7 ? '0' : v.toFixed(4).replace(/\.?0+$/, ''));
  let html = `<tr><th>step</th>${integrators.map((n) => `<th style="color:${colours[n]}">${labels[n]}</th>`).join('')}<th>exact</th></tr>`;
  for (let k = 1; k <= rows; k++) {
    const e = exact(k * state.dt);
    html += `<tr><td>${k}</td>${integrators.map((n) => `<td data-integrator="${n}" data-step="${k}">(${fmt(paths.get(n)![k][0])}, ${fmt(paths.get(n)![k][1])})</td>`).join('')}<td>(${fmt(e[0])}, ${fmt(e[1])})</td></tr>`;
  }
  document.getElementById('steps')!.innerHTML = html;
  let summary = '<tr><th>integrator</th><th>error at the end (m)</th><th>order</th></tr>';
  for (const n of integrators) {
    const p = paths.get(n)!;
    const e = exact((p.length - 1) * state.dt);
    const err = Math.hypot(p[p.length - 1][0] - e[0], p[p.length - 1][1] - e[1]);
    const o = order(errors.get(n)!);
    summary += `<tr><td style="color:${colours[n]}">${labels[n]}</td><td data-error="${n}">${err.toExponential(2)}</td><td data-order="${n}">${Number.isFinite(o) ? o.toFixed(2) : 'exact'}</td></tr>`;
  }
  document.getElementById('summary')!.innerHTML = summary;
}

// --- the panel -----------------------------------------------------------------------------------
const gui = new GUI({ container: document.getElementById('gui')!, title: 'The lecture\'s example' });
gui.add(state, 'dt', 0.005, 0.2, 0.005).name('dt (s)').onFinishChange(compute);
gui.add(state, 'duration', 0.1, 2, 0.05).name('until t (s)').onFinishChange(compute);
gui.add(state, 'mass', 0.01, 2, 0.01).name('mass (kg)').onFinishChange(compute);
gui.add(state, 'vx', -5, 5, 0.1).name('v0 x (m/s)').onFinishChange(compute);
gui.add(state, 'vy', -5, 5, 0.1).name('v0 y (m/s)').onFinishChange(compute);
gui.add(state, 'force', -50, 50, 0.5).name('force y (N)').onFinishChange(compute);
gui.add(state, 'drag', 0, 2, 0.01).name('linear drag (N·s/m)').onFinishChange(compute);
const shown = gui.addFolder('Show');
for (const n of integrators) shown.add(state.show, n).name(labels[n]).onChange(draw);

addEventListener('resize', draw);
compute();

// For the browser tests.
(window as unknown as { __studio: unknown }).__studio = {
  ready: true,
  state,
  recompute: compute,
  path: (n: Name) => paths.get(n),
  errors: (n: Name) => errors.get(n),
  order: (n: Name) => order(errors.get(n)!),
};

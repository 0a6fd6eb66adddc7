// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Draws docs/img/integrator-error.svg (error against dt, log-log, one line per integrator) from the
// CSV that build/release/bench/kinema_integrator_error prints:
//   node scripts/plot-integrator-error.mjs [path/to/kinema_integrator_error] > docs/img/integrator-error.svg
import { execFileSync } from 'node:child_process';

const bin = process.argv[2] ?? 'build/release/bench/kinema_integrator_error';
const rows = execFileSync(bin, { encoding: 'utf8' }).trim().split('\n').slice(1).map((l) => l.split(','));
const series = new Map();
for (const [name, dt, err] of rows) {
  if (!series.has(name)) series.set(name, []);
  series.get(name).push([Number(dt), Math.max(Number(err), 1e-8)]);
}
const W = 740, H = 420, L = 70, R = 250, T = 30, B = 50;
const lx = (dt) => Math.log10(dt), ly = (e) => Math.log10(e);
const x0 = lx(1 / 1024), x1 = lx(0.25), y0 = -7, y1 = 1;
const X = (dt) => L + ((lx(dt) - x0) / (x1 - x0)) * (W - L - R);
const Y = (e) => T + ((y1 - ly(e)) / (y1 - y0)) * (H - T - B);
const colors = { explicitEuler: '#d9534f', semiImplicitEuler: '#f0ad4e', velocityVerlet: '#5cb85c', rk4: '#428bca' };
const labels = { explicitEuler: 'explicit Euler (the lecture), order 1', semiImplicitEuler: 'semi-implicit Euler, order 1',
  velocityVerlet: 'velocity Verlet, order 2', rk4: 'RK4, order 4 (float floor ~1e-6)' };
let svg = `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" font-family="sans-serif" font-size="12">\n`;
svg += `<rect width="${W}" height="${H}" fill="white"/>\n`;
svg += `<text x="${L}" y="18" font-size="14">Position error after 1 s against the time step (thrown mass with drag)</text>\n`;
for (let p = y0; p <= y1; p++) {
  svg += `<line x1="${L}" x2="${W - R}" y1="${Y(10 ** p)}" y2="${Y(10 ** p)}" stroke="#e5e5e5"/>`;
  svg += `<text x="${L - 8}" y="${Y(10 ** p) + 4}" text-anchor="end">1e${p}</text>\n`;
}
for (let k = 2; k <= 10; k += 2) {
  const dt = 1 / 2 ** k;
  svg += `<line y1="${T}" y2="${H - B}" x1="${X(dt)}" x2="${X(dt)}" stroke="#e5e5e5"/>`;
  svg += `<text x="${X(dt)}" y="${H - B + 16}" text-anchor="middle">1/${2 ** k}</text>\n`;
}
svg += `<text x="${(L + W - R) / 2}" y="${H - 12}" text-anchor="middle">dt (s)</text>\n`;
svg += `<text x="16" y="${(T + H - B) / 2}" transform="rotate(-90 16 ${(T + H - B) / 2})" text-anchor="middle">error (m)</text>\n`;
svg += `<rect x="${L}" y="${T}" width="${W - L - R}" height="${H - T - B}" fill="none" stroke="#888"/>\n`;
let legend = T + 10;
for (const [name, pts] of series) {
  const c = colors[name] ?? '#000';
  svg += `<polyline fill="none" stroke="${c}" stroke-width="2" points="${pts.map(([d, e]) => `${X(d).toFixed(1)},${Y(e).toFixed(1)}`).join(' ')}"/>\n`;
  for (const [d, e] of pts) svg += `<circle cx="${X(d).toFixed(1)}" cy="${Y(e).toFixed(1)}" r="3" fill="${c}"/>`;
  svg += `\n<rect x="${W - R + 10}" y="${legend - 8}" width="12" height="3" fill="${c}"/>`;
  svg += `<text x="${W - R + 26}" y="${legend}" font-size="10">${labels[name] ?? name}</text>\n`;
  legend += 18;
}
svg += '</svg>\n';
process.stdout.write(svg);

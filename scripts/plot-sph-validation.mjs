// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Draws the fluid validation plots of docs/sph.md from the CSV that
// build/release/bench/kinema_sph_validation prints (the runs take minutes, so they are saved first):
//   build/release/bench/kinema_sph_validation dam-break --shift 0.2 > dam.csv
//   node scripts/plot-sph-validation.mjs dam-break dam.csv > docs/img/dam-break-front.svg
//   build/release/bench/kinema_sph_validation hydrostatic 100 > column.csv
//   node scripts/plot-sph-validation.mjs hydrostatic column.csv > docs/img/hydrostatic-column.svg
import { readFileSync } from 'node:fs';

const [mode, file] = process.argv.slice(2);
if (!['dam-break', 'hydrostatic'].includes(mode) || !file) {
  process.stderr.write('usage: node scripts/plot-sph-validation.mjs dam-break|hydrostatic FILE.csv\n');
  process.exit(2);
}
const lines = readFileSync(file, 'utf8').trim().split('\n');
const header = lines[0].split(',');
const rows = lines.slice(1).map((l) => Object.fromEntries(l.split(',').map((v, i) => [header[i], Number(v)])));

const W = 740, H = 420, L = 70, R = 230, T = 34, B = 50;
const frame = (title, xlabel, ylabel, xs, ys, X, Y, xfmt, yfmt) => {
  let svg = `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" font-family="sans-serif" font-size="12">\n`;
  svg += `<rect width="${W}" height="${H}" fill="white"/>\n<text x="${L}" y="20" font-size="14">${title}</text>\n`;
  for (const y of ys) svg += `<line x1="${L}" x2="${W - R}" y1="${Y(y)}" y2="${Y(y)}" stroke="#e5e5e5"/><text x="${L - 8}" y="${Y(y) + 4}" text-anchor="end">${yfmt(y)}</text>\n`;
  for (const x of xs) svg += `<line y1="${T}" y2="${H - B}" x1="${X(x)}" x2="${X(x)}" stroke="#e5e5e5"/><text x="${X(x)}" y="${H - B + 16}" text-anchor="middle">${xfmt(x)}</text>\n`;
  svg += `<text x="${(L + W - R) / 2}" y="${H - 12}" text-anchor="middle">${xlabel}</text>\n`;
  svg += `<text x="16" y="${(T + H - B) / 2}" transform="rotate(-90 16 ${(T + H - B) / 2})" text-anchor="middle">${ylabel}</text>\n`;
  svg += `<rect x="${L}" y="${T}" width="${W - L - R}" height="${H - T - B}" fill="none" stroke="#888"/>\n`;
  return svg;
};
const line = (pts, color, dash = '') =>
  `<polyline fill="none" stroke="${color}" stroke-width="2" ${dash ? `stroke-dasharray="${dash}"` : ''} points="${pts.map(([x, y]) => `${x.toFixed(1)},${y.toFixed(1)}`).join(' ')}"/>\n`;
const dots = (pts, color) => pts.map(([x, y]) => `<circle cx="${x.toFixed(1)}" cy="${y.toFixed(1)}" r="3.5" fill="${color}"/>`).join('') + '\n';
const legend = (items) =>
  items.map(([label, color], k) => `<rect x="${W - R + 12}" y="${T + 10 + 20 * k - 8}" width="12" height="3" fill="${color}"/><text x="${W - R + 28}" y="${T + 10 + 20 * k}" font-size="11">${label}</text>\n`).join('');

let svg;
if (mode === 'dam-break') {
  const X = (t) => L + (t / 3) * (W - L - R), Y = (z) => T + ((4 - z) / 3) * (H - T - B);
  svg = frame('Dam break: surge front against Martin and Moyce 1952, Table 2', 'T* = t sqrt(2g/a)', 'Z* = z / a',
    [0, 0.5, 1, 1.5, 2, 2.5, 3], [1, 1.5, 2, 2.5, 3, 3.5, 4], X, Y, (x) => x, (y) => y);
  const band = rows.map((r) => [X(r.tstar), Y(r.zstar_experiment * 1.1)]).concat(rows.slice().reverse().map((r) => [X(r.tstar), Y(r.zstar_experiment * 0.9)]));
  svg += `<polygon fill="#cfe3f5" points="${band.map(([x, y]) => `${x.toFixed(1)},${y.toFixed(1)}`).join(' ')}"/>\n`;
  svg += dots(rows.map((r) => [X(r.tstar), Y(r.zstar_experiment)]), '#222');
  svg += line(rows.map((r) => [X(r.tstar), Y(r.zstar_simulated)]), '#d9534f');
  svg += line(rows.map((r) => [X(r.tstar), Y(Math.min(r.zstar_farthest, 4))]), '#f0ad4e', '5,4');
  svg += legend([['Martin and Moyce (experiment)', '#222'], ['within 10% of it', '#cfe3f5'], ['Kinema DFSPH: the front', '#d9534f'], ['Kinema: farthest particle', '#f0ad4e']]);
} else {
  const tmax = Math.max(...rows.map((r) => r.t));
  const X = (t) => L + (t / tmax) * (W - L - R), Y = (v) => T + ((Math.log10(0.3) - Math.log10(Math.max(v, 1e-5))) / (Math.log10(0.3) + 5)) * (H - T - B);
  svg = frame('Hydrostatic column: mean speed while it settles', 't (s)', 'mean speed (m/s)',
    [0, 1, 2, 3, 4, 5].filter((t) => t <= tmax), [1e-5, 1e-4, 1e-3, 1e-2, 1e-1], X, Y, (x) => x, (y) => y.toExponential(0));
  svg += `<line x1="${L}" x2="${W - R}" y1="${Y(1e-3)}" y2="${Y(1e-3)}" stroke="#5cb85c" stroke-dasharray="6,4"/>\n`;
  svg += line(rows.map((r) => [X(r.t), Y(r.mean_speed)]), '#428bca');
  svg += legend([['Kinema DFSPH (conjugate gradients)', '#428bca'], ['1 mm/s: at rest', '#5cb85c']]);
}
process.stdout.write(svg + '</svg>\n');

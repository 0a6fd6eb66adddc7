// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Curve benchmarks in one run: Kinema natively (Google Benchmark, when --native PATH is given),
// Kinema in wasm (the studio's module, in this node process), and the peer bezier-js (npm) on the
// same cubic, the lecture's p0 = (100, 260) ... p3 = (404, 260). Prints a Markdown table of medians.
//   node bench/curves.bench.mjs [--native ../build/release/bench/kinema_curve_bench] [--runs 15]
import { execFileSync } from 'node:child_process';
import os from 'node:os';

import { Bezier } from 'bezier-js';

import { loadKinema } from '../tests/load-kinema.mjs';
import { makeTimer, option } from './timing.mjs';

const runs = Number(option('--runs', 15));
const nativePath = option('--native', '');

const kinema = await loadKinema();
// ns per item (see timing.mjs).
const time = makeTimer(runs, 1e6);

let sink = 0;
const reps = 2000;
const n = kinema.benchBatchSize;
const wasm = {
  bezierBatch: time(() => (sink += kinema.benchBezierBatch(reps)), n * reps),
  bezierSingle: time(() => (sink += kinema.benchBezierOneByOne(reps)), n * reps),
  catmullRomBatch: time(() => (sink += kinema.benchCatmullRomBatch(500)), n * 500),
  bsplineBatch: time(() => (sink += kinema.benchBSplineBatch(500)), n * 500),
  arcLength6: time(() => (sink += kinema.benchBezierArcLength(20000, 1e-6)), 20000),
  arcLength9: time(() => (sink += kinema.benchBezierArcLength(20000, 1e-9)), 20000),
};

const curve = new Bezier(100, 260, 160, 85, 255, 345, 404, 260);
const ts = Array.from({ length: n }, (_, i) => i / (n - 1));
const peer = {
  bezierSingle: time(() => {
    for (let r = 0; r < 200; r++) for (const t of ts) sink += curve.get(t).x;
  }, n * 200),
  // getLUT caches its table when asked for the same size again: clear the cache so that every call
  // computes its 1024 points.
  bezierBatch: time(() => {
    for (let r = 0; r < 200; r++) {
      curve._lut = [];
      sink += curve.getLUT(n - 1).length;
    }
  }, n * 200),
  arcLength: time(() => {
    for (let r = 0; r < 20000; r++) sink += curve.length();
  }, 20000),
};

// Accuracy of each arc length against Kinema's 1e-14 answer (checked in the unit tests against
// closed forms).
const reference = kinema.benchBezierArcLength(1, 1e-14);
const accuracy = {
  kinema6: Math.abs(kinema.benchBezierArcLength(1, 1e-6) - reference) / reference,
  peer: Math.abs(curve.length() - reference) / reference,
};

let native = {};
if (nativePath) {
  const out = JSON.parse(execFileSync(nativePath, ['--benchmark_format=json', '--benchmark_repetitions=5',
    '--benchmark_report_aggregates_only=true', '--benchmark_min_time=0.2'], { encoding: 'utf8' }));
  const ns = (name) => {
    const b = out.benchmarks.find((x) => x.name === `${name}_median`);
    return b ? 1e9 / b.items_per_second : NaN;
  };
  native = {
    bezierBatch: ns('CubicBezierBatch/1024'),
    bezierSingle: ns('CubicBezierOneByOne'),
    catmullRomBatch: ns('CatmullRomBatch'),
    bsplineBatch: ns('UniformCubicBSplineBatch'),
    arcLength6: ns('CubicBezierArcLength/6'),
    arcLength9: ns('CubicBezierArcLength/9'),
    context: `${out.context.num_cpus} CPUs at ${out.context.mhz_per_cpu} MHz`,
  };
}

const f = (x, d = 2) => (Number.isFinite(x) ? x.toFixed(d) : '-');
const ratio = (a, b) => (Number.isFinite(a) && Number.isFinite(b) ? `${(a / b).toFixed(2)}x` : '-');
const rows = [
  ['cubic Bezier, batch of 1024 points (ns/point)', native.bezierBatch, wasm.bezierBatch, peer.bezierBatch, 'getLUT'],
  ['cubic Bezier, one by one (ns/point)', native.bezierSingle, wasm.bezierSingle, peer.bezierSingle, 'get(t)'],
  ['centripetal Catmull-Rom, 15 segments, batch (ns/point)', native.catmullRomBatch, wasm.catmullRomBatch, NaN, ''],
  ['uniform cubic B-spline, 13 spans, batch (ns/point)', native.bsplineBatch, wasm.bsplineBatch, NaN, ''],
  ['cubic Bezier arc length, rel. tol 1e-6 (ns/curve)', native.arcLength6, wasm.arcLength6, peer.arcLength, 'length()'],
  ['cubic Bezier arc length, rel. tol 1e-9 (ns/curve)', native.arcLength9, wasm.arcLength9, NaN, ''],
];
console.log(`Machine: ${os.cpus()[0]?.model ?? 'unknown'}, ${os.cpus().length} cores; node ${process.version}` +
  (native.context ? `; native: ${native.context}` : ''));
console.log('');
console.log('| benchmark | native | wasm (node) | wasm / native | bezier-js | bezier-js / native | bezier-js / wasm |');
console.log('|---|---:|---:|---:|---:|---:|---:|');
for (const [name, n, w, p, api] of rows) {
  console.log(`| ${name} | ${f(n)} | ${f(w)} | ${ratio(w, n)} | ${Number.isFinite(p) ? `${f(p)} (${api})` : '-'} | ${ratio(p, n)} | ${ratio(p, w)} |`);
}
console.log('');
console.log(`Arc-length error against a 1e-14 reference: Kinema at tol 1e-6 ${accuracy.kinema6.toExponential(1)}, bezier-js ${accuracy.peer.toExponential(1)}.`);
if (!Number.isFinite(sink)) console.log('(checksum not finite)');

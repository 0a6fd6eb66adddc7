// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Motion capture benchmarks in one run (issue 21's set): parsing CMU 01_01 (2752 frames, 31 joints)
// natively (Google Benchmark, with --native PATH), in wasm (the studio's module, in this node
// process) and by three.js's BVHLoader on the same text in the same process. Parsing alone is the
// text to numbers; "with import" adds the skeleton and the clip, which is what BVHLoader.parse makes.
// The text is handed to the module once before timing (a page copies a file's bytes in; embind's
// conversion of a 2 MB string would add 7 ms that belongs to neither parser).
//   node bench/mocap.bench.mjs [--native ../build/release/bench/kinema_mocap_bench] [--runs 9]
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import * as THREE from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';

import { loadKinema } from '../tests/load-kinema.mjs';
import { makeTimer, option } from './timing.mjs';

const runs = Number(option('--runs', 9));
const nativePath = option('--native', '');
const ms = makeTimer(runs, 1);  // milliseconds per item
const here = path.dirname(fileURLToPath(import.meta.url));
const file = path.resolve(here, '../../../shared/data/bvh/cmu_01_01.bvh');
const text = fs.readFileSync(file, 'utf8');

const kinema = await loadKinema();
let sink = 0;
kinema.benchBvhSetText(text);  // once: the text in the module's memory, as a page's file bytes would be
const wasm = {
  parse: ms(() => (sink += kinema.benchBvhParse(1, false)), 1),
  parseImport: ms(() => (sink += kinema.benchBvhParse(1, true)), 1),
};
// The studio page's work on a change of option: the whole capture retargeted onto RiggedFigure at
// 30 frames a second (MocapStudio.retarget: retarget_motion, the clip built, the ankles found).
const figureDir = path.resolve(here, '../../../shared/data/gltf/RiggedFigure');
const studio = new kinema.MocapStudio();
studio.loadCapture('cmu_01_01.bvh', new TextEncoder().encode(text));
studio.addCharacterFile('RiggedFigure0.bin', fs.readFileSync(path.join(figureDir, 'RiggedFigure0.bin')));
studio.loadCharacter('RiggedFigure.gltf', fs.readFileSync(path.join(figureDir, 'RiggedFigure.gltf')));
studio.loadMap(1, fs.readFileSync(path.resolve(here, '../../scenes/mocap/riggedfigure.bone-map.json'), 'utf8'));
const page = {};
const options = [['plain', 0, false], ['cleaned', 8, true]];
// Both first, a few times: whichever ran first otherwise paid for V8's tiering up of the module's
// code (measured 8 to 16 ms against 5.7 for the same work run second).
for (let k = 0; k < 5; k++) {
  for (const [, filter, fix] of options) {
    studio.setOptions(true, true, true, filter, fix, 30);
    sink += studio.retarget().length;
  }
}
for (const [name, filter, fix] of options) {
  studio.setOptions(true, true, true, filter, fix, 30);
  page[name] = ms(() => (sink += studio.retarget().length + studio.frameCount()), 1);
}
studio.delete();
const loader = new BVHLoader();
const three = ms(() => (sink += loader.parse(text).clip.tracks.length), 1);

let native = {};
if (nativePath) {
  const out = JSON.parse(execFileSync(nativePath, ['--benchmark_format=json', '--benchmark_repetitions=5',
    '--benchmark_report_aggregates_only=true'], { encoding: 'utf8' }));
  const time = (name) => {
    const b = out.benchmarks.find((x) => x.name === `${name}_median`);
    return b ? b.real_time * ({ ns: 1e-6, us: 1e-3, ms: 1 }[b.time_unit] ?? 1) : NaN;
  };
  native = {
    parse: time('BM_BvhParse_Cmu0101'),
    parseImport: time('BM_BvhParseAndImport_Cmu0101'),
    context: `${out.context.num_cpus} CPUs at ${out.context.mhz_per_cpu} MHz`,
  };
}

const f = (x, d = 2) => (Number.isFinite(x) ? x.toFixed(d) : '-');
const ratio = (a, b) => (Number.isFinite(a) && Number.isFinite(b) ? `${(a / b).toFixed(1)}x` : '-');
console.log(`Machine: ${os.cpus()[0]?.model ?? 'unknown'}, ${os.cpus().length} cores; node ${process.version}; three.js r${THREE.REVISION}` +
  (native.context ? `; native: ${native.context}` : ''));
console.log(`CMU 01_01: ${(text.length / 1e6).toFixed(2)} MB, 2752 frames of 96 channels; medians of ${runs} runs`);
console.log('');
console.log('| work (ms per file) | native | wasm | three.js BVHLoader.parse | wasm / native | three.js / wasm |');
console.log('|---|---:|---:|---:|---:|---:|');
console.log(`| parse (text to numbers) | ${f(native.parse)} | ${f(wasm.parse)} | - | ${ratio(wasm.parse, native.parse)} | ${ratio(three, wasm.parse)} |`);
console.log(`| parse with import (skeleton and clip) | ${f(native.parseImport)} | ${f(wasm.parseImport)} | ${f(three)} | ${ratio(wasm.parseImport, native.parseImport)} | ${ratio(three, wasm.parseImport)} |`);
console.log('');
console.log('| the mocap page, CMU 01_01 onto RiggedFigure at 30 fps (688 frames), wasm | ms per retarget | us per frame |');
console.log('|---|---:|---:|');
console.log(`| rotations and limb IK | ${f(page.plain)} | ${f((1000 * page.plain) / 688)} |`);
console.log(`| with an 8 Hz filter and foot-skate removal | ${f(page.cleaned)} | ${f((1000 * page.cleaned) / 688)} |`);
if (!Number.isFinite(sink)) console.log('(checksum not finite)');

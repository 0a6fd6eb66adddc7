// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Key-frame sampling benchmarks in one run: Kinema natively (Google Benchmark, with --native PATH),
// Kinema in wasm (the studio's module, in this node process), and the peer three.js AnimationMixer
// on a clip of the same shape: 1000 vec3 tracks of 100 keys 0.1 s apart, random values, bound to the
// positions of 1000 objects. Prints a Markdown table of medians (microseconds per update of the whole
// clip, and tracks per second).
//   node bench/anim.bench.mjs [--native ../build/release/bench/kinema_anim_bench] [--runs 15]
import { execFileSync } from 'node:child_process';
import os from 'node:os';

import * as THREE from 'three';

import { loadKinema } from '../tests/load-kinema.mjs';
import { makeTimer, option } from './timing.mjs';

const runs = Number(option('--runs', 15));
const nativePath = option('--native', '');
// Microseconds per update (see timing.mjs).
const time = makeTimer(runs, 1e3);

const kinema = await loadKinema();
const tracks = kinema.benchAnimTracks;
let sink = 0;
const wasm = {
  forwardLinear: time(() => (sink += kinema.benchAnimForward(0, 600)), 600),
  forwardCubic: time(() => (sink += kinema.benchAnimForward(1, 600)), 600),
  forwardSlerp: time(() => (sink += kinema.benchAnimForward(2, 200)), 200),
  seekLinear: time(() => (sink += kinema.benchAnimSeek(0, 300)), 300),
  seekCubic: time(() => (sink += kinema.benchAnimSeek(1, 300)), 300),
};

// three.js: the same clip shape in an AnimationMixer.
function threeMixer(interpolation, quaternion = false) {
  let seed = 1;
  const random = () => ((seed = (seed * 16807) % 2147483647) / 2147483647) * 2 - 1;
  const root = new THREE.Object3D();
  const list = [];
  const times = Float32Array.from({ length: 100 }, (_, k) => k * 0.1);
  for (let i = 0; i < tracks; i++) {
    const o = new THREE.Object3D();
    o.name = `node${i}`;
    root.add(o);
    const values = new Float32Array(100 * (quaternion ? 4 : 3)).map(random);
    list.push(quaternion
      ? new THREE.QuaternionKeyframeTrack(`node${i}.quaternion`, times, values)
      : new THREE.VectorKeyframeTrack(`node${i}.position`, times, values, interpolation));
  }
  const clip = new THREE.AnimationClip('bench', -1, list);
  const mixer = new THREE.AnimationMixer(root);
  mixer.clipAction(clip).play();
  return { mixer, root };
}
const peer = {};
for (const [name, interp, quat] of [['Linear', THREE.InterpolateLinear, false], ['Cubic', THREE.InterpolateSmooth, false],
  ['Slerp', THREE.InterpolateLinear, true]]) {
  const { mixer, root } = threeMixer(interp, quat);
  peer[`forward${name}`] = time(() => {
    for (let f = 0; f < 100; f++) mixer.update(1 / 60);
    sink += root.children[7].position.x;
  }, 100);
  if (!quat) {
    let i = 0;
    peer[`seek${name}`] = time(() => {
      for (let f = 0; f < 100; f++) mixer.setTime(((i++ * 0.7377) % 9.9));
      sink += root.children[7].position.x;
    }, 100);
  }
}

let native = {};
if (nativePath) {
  const out = JSON.parse(execFileSync(nativePath, ['--benchmark_format=json', '--benchmark_repetitions=5',
    '--benchmark_report_aggregates_only=true', '--benchmark_min_time=0.2'], { encoding: 'utf8' }));
  const us = (name) => {
    const b = out.benchmarks.find((x) => x.name === `${name}_median`);
    return b ? (tracks / b.items_per_second) * 1e6 : NaN;
  };
  native = {
    forwardLinear: us('ClipForwardLinear'), forwardCubic: us('ClipForwardCubic'), forwardSlerp: us('ClipForwardSlerp'),
    seekLinear: us('ClipSeekLinear'), seekCubic: us('ClipSeekCubic'),
    context: `${out.context.num_cpus} CPUs at ${out.context.mhz_per_cpu} MHz`,
  };
}

const f = (x, d = 2) => (Number.isFinite(x) ? x.toFixed(d) : '-');
const ratio = (a, b) => (Number.isFinite(a) && Number.isFinite(b) ? `${(a / b).toFixed(1)}x` : '-');
const mtracks = (us) => (Number.isFinite(us) ? `${(tracks / us).toFixed(0)} M` : '-');
console.log(`Machine: ${os.cpus()[0]?.model ?? 'unknown'}, ${os.cpus().length} cores; node ${process.version}; three.js r${THREE.REVISION}` +
  (native.context ? `; native: ${native.context}` : ''));
console.log('');
console.log('| 1000 tracks x 100 keys | native (us/update) | wasm (us/update) | three.js (us/update) | tracks/s native | tracks/s wasm | wasm / native | three.js / native | three.js / wasm |');
console.log('|---|---:|---:|---:|---:|---:|---:|---:|---:|');
for (const [label, key] of [['vec3 linear, forward 60 fps', 'forwardLinear'], ['vec3 cubic, forward 60 fps', 'forwardCubic'],
  ['quaternion slerp, forward 60 fps', 'forwardSlerp'], ['vec3 linear, random seeks', 'seekLinear'], ['vec3 cubic, random seeks', 'seekCubic']]) {
  const n = native[key], w = wasm[key], p = peer[key];
  console.log(`| ${label} | ${f(n)} | ${f(w)} | ${f(p)} | ${mtracks(n)} | ${mtracks(w)} | ${ratio(w, n)} | ${ratio(p, n)} | ${ratio(p, w)} |`);
}
if (!Number.isFinite(sink)) console.log('(checksum not finite)');

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Blend-shape benchmarks in one run (issue 22's set): the ICT face (24 591 vertices) with all 53
// expression shapes at non-zero weights, evaluated natively (Google Benchmark, with --native PATH),
// in wasm (the studio's module, in this node process) and by three.js's CPU morph path on the same
// .glb in the same process (Mesh.getVertexPosition for every vertex: what three.js does on the CPU
// for raycasting and bounding boxes; its GPU path morphs in the vertex shader).
//   node bench/morph.bench.mjs [--native ../build/release/bench/kinema_morph_bench] [--runs 15]
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

import '../tests/gltf-in-node.mjs';
import { loadKinema } from '../tests/load-kinema.mjs';
import { makeTimer, option } from './timing.mjs';

const runs = Number(option('--runs', 15));
const nativePath = option('--native', '');
const ms = makeTimer(runs, 1);
const here = path.dirname(fileURLToPath(import.meta.url));
const glb = fs.readFileSync(path.resolve(here, '../../../shared/data/face/ICTFace.glb'));

let seed = 3;
const random = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
const weights = Array.from({ length: 53 }, () => 0.05 + 0.9 * random());

const kinema = await loadKinema();
const face = new kinema.MorphMesh();
if (face.load('ICTFace.glb', glb)) throw new Error('ICTFace.glb did not load');
face.weights().set(weights);
let sink = 0;
// Both rows warmed first, many times: a row timed first otherwise pays for V8's tiering up of the
// module's code (0.31 ms read where the same work timed second takes 0.24).
for (let k = 0; k < 200; k++) face.evaluate(k % 2 === 0);
const wasm = {
  positions: ms(() => { face.evaluate(false); sink += face.positions()[7]; }, 1),
  withNormals: ms(() => { face.evaluate(true); sink += face.normals()[7]; }, 1),
};

const gltf = await new GLTFLoader().parseAsync(glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength), '');
let mesh = null;
gltf.scene.traverse((o) => { if (o.isMesh && !mesh) mesh = o; });
mesh.morphTargetInfluences.splice(0, 53, ...weights);
const out = new Float32Array(3 * face.vertexCount());
const v = new THREE.Vector3();
const three = ms(() => {
  for (let i = 0; i < face.vertexCount(); i++) {
    mesh.getVertexPosition(i, v);
    out[3 * i] = v.x;
    out[3 * i + 1] = v.y;
    out[3 * i + 2] = v.z;
  }
  sink += out[7];
}, 1);

let native = {};
if (nativePath) {
  const report = JSON.parse(execFileSync(nativePath, ['--benchmark_format=json', '--benchmark_repetitions=5', '--benchmark_report_aggregates_only=true'],
    { encoding: 'utf8' }));
  const time = (name) => {
    const b = report.benchmarks.find((x) => x.name === `${name}_median`);
    return b ? b.real_time * ({ ns: 1e-6, us: 1e-3, ms: 1 }[b.time_unit] ?? 1) : NaN;
  };
  native = {
    positions: time('BM_BlendShapes_IctAll53/1/real_time'),
    positions2: time('BM_BlendShapes_IctAll53/2/real_time'),
    withNormals: time('BM_BlendShapes_IctAll53_WithNormals/1/real_time'),
    context: `${report.context.num_cpus} CPUs at ${report.context.mhz_per_cpu} MHz`,
  };
}

const f = (x, d = 3) => (Number.isFinite(x) ? x.toFixed(d) : '-');
const ratio = (a, b) => (Number.isFinite(a) && Number.isFinite(b) ? `${(a / b).toFixed(1)}x` : '-');
console.log(`Machine: ${os.cpus()[0]?.model ?? 'unknown'}, ${os.cpus().length} cores; node ${process.version}; three.js r${THREE.REVISION}` +
  (native.context ? `; native: ${native.context}` : ''));
console.log(`ICT face: ${face.vertexCount()} vertices, 53 shapes all non-zero; medians of ${runs} runs`);
console.log('');
console.log('| work (ms per frame) | native, 1 thread | native, 2 threads | wasm | three.js getVertexPosition | wasm / native | three.js / wasm |');
console.log('|---|---:|---:|---:|---:|---:|---:|');
console.log(`| positions | ${f(native.positions)} | ${f(native.positions2)} | ${f(wasm.positions)} | ${f(three, 1)} | ${ratio(wasm.positions, native.positions)} | ${ratio(three, wasm.positions)} |`);
console.log(`| positions and normals (recomputed) | ${f(native.withNormals)} | - | ${f(wasm.withNormals)} | - | ${ratio(wasm.withNormals, native.withNormals)} | - |`);
if (!Number.isFinite(sink)) console.log('(checksum not finite)');
face.delete();

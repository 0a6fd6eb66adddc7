// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Skeleton benchmarks in one run (issue 20's set): Kinema natively (Google Benchmark, with --native
// PATH), Kinema in wasm (the studio's module, in this node process; the fixtures of
// bench/skeleton_fixtures.h), and the peers three.js offers for the same work:
//   - IK: three.js's CCDIKSolver on the same 10-joint chain (bones of 0.1 m up +y) towards the same
//     kind of targets (200 random, reachable), one sweep per update() until the effector is within
//     1e-3 of the chain's length or 1000 sweeps, from straight each time;
//   - CPU skinning: SkinnedMesh.applyBoneTransform over 100 000 vertices of 4 influences on 64 bones.
// Prints Markdown tables of medians.
//   node bench/skeleton.bench.mjs [--native ../build/release/bench/kinema_skeleton_bench] [--runs 9]
import { execFileSync } from 'node:child_process';
import os from 'node:os';

import * as THREE from 'three';
import { CCDIKSolver } from 'three/examples/jsm/animation/CCDIKSolver.js';

import { loadKinema } from '../tests/load-kinema.mjs';
import { makeTimer, option } from './timing.mjs';

const runs = Number(option('--runs', 9));
const nativePath = option('--native', '');
const us = makeTimer(runs, 1e3);  // microseconds per item
const ns = makeTimer(runs, 1e6);  // nanoseconds per item

const kinema = await loadKinema();
let sink = 0;
const solverNames = ['CCD (Wang 1991)', 'FABRIK (Aristidou 2011)', 'Jacobian transpose', 'DLS (Wampler 1986)', 'SDLS (Buss 2005)'];
const wasm = {
  localToModel: ns(() => (sink += kinema.benchSkeletonLocalToModel(1)), 64000),
  linear: ns(() => (sink += kinema.benchSkeletonSkin(0, 1)), kinema.benchSkeletonSkinVertices()),
  dual: ns(() => (sink += kinema.benchSkeletonSkin(1, 1)), kinema.benchSkeletonSkinVertices()),
  ik: solverNames.map((_, k) => us(() => (sink += kinema.benchSkeletonIk(k, 200)), 200)),
  sweeps: solverNames.map((_, k) => kinema.benchSkeletonIk(k, 200) / 200),
  twoBone: ns(() => (sink += kinema.benchSkeletonTwoBone(2000)), 2000),
};

// three.js's CCDIKSolver on the chain: 10 bones up +y and a target bone.
function threeChain() {
  const bones = [];
  for (let i = 0; i < 10; i++) {
    const b = new THREE.Bone();
    b.position.set(0, i === 0 ? 0 : 0.1, 0);
    if (i > 0) bones[i - 1].add(b);
    bones.push(b);
  }
  const target = new THREE.Bone();
  bones.push(target);
  const root = new THREE.Object3D();
  root.add(bones[0], target);
  const mesh = new THREE.SkinnedMesh(new THREE.BufferGeometry(), new THREE.MeshBasicMaterial());
  mesh.add(root);
  mesh.bind(new THREE.Skeleton(bones));
  const links = [];
  for (let i = 8; i >= 0; i--) links.push({ index: i });
  const solver = new CCDIKSolver(mesh, [{ target: 10, effector: 9, links, iteration: 1 }]);
  return { bones, target, root, solver };
}
let seed = 200;
const random = () => ((seed = (seed * 16807) % 2147483647) / 2147483647) * 2 - 1;
const targets = [];
while (targets.length < 200) {
  const p = new THREE.Vector3(random(), random(), random());
  if (p.length() < 0.9) targets.push(p.multiplyScalar(0.98));
}
const chain = threeChain();
let threeSweeps = 0, threeReached = 0;
const effectorPos = new THREE.Vector3();
const threeSolve = (t) => {
  for (const b of chain.bones) b.quaternion.identity();
  chain.target.position.copy(t);
  chain.root.updateMatrixWorld(true);
  for (let sweep = 1; sweep <= 1000; sweep++) {
    chain.solver.update();
    effectorPos.setFromMatrixPosition(chain.bones[9].matrixWorld);
    if (effectorPos.distanceTo(t) <= 0.9e-3) {
      threeSweeps += sweep;
      threeReached++;
      return;
    }
  }
  threeSweeps += 1000;
};
const peer = { ccd: us(() => targets.forEach(threeSolve), 200) };
threeSweeps = 0;
threeReached = 0;
targets.forEach(threeSolve);
peer.ccdSweeps = threeSweeps / 200;
peer.ccdReached = threeReached / 200;

// three.js's CPU skinning: applyBoneTransform on 100 000 vertices of 4 influences over 64 bones.
{
  const n = 100000;
  const bones = [];
  for (let i = 0; i < 64; i++) {
    const b = new THREE.Bone();
    b.position.set(random() * 0.1, 0.1, random() * 0.1);
    b.quaternion.setFromAxisAngle(new THREE.Vector3(0, 0, 1), 0.3);
    if (i > 0) bones[i - 1].add(b);
    bones.push(b);
  }
  const g = new THREE.BufferGeometry();
  const pos = new Float32Array(3 * n), index = new Uint16Array(4 * n), weight = new Float32Array(4 * n);
  for (let v = 0; v < n; v++) {
    pos.set([random(), random() + 1, random()], 3 * v);
    const base = Math.floor(((random() + 1) / 2) * 60);
    let sum = 0;
    for (let k = 0; k < 4; k++) {
      index[4 * v + k] = base + k;
      weight[4 * v + k] = 0.1 + (random() + 1) / 2;
      sum += weight[4 * v + k];
    }
    for (let k = 0; k < 4; k++) weight[4 * v + k] /= sum;
  }
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setAttribute('skinIndex', new THREE.BufferAttribute(index, 4));
  g.setAttribute('skinWeight', new THREE.BufferAttribute(weight, 4));
  const mesh = new THREE.SkinnedMesh(g, new THREE.MeshBasicMaterial());
  mesh.add(bones[0]);
  mesh.bind(new THREE.Skeleton(bones));
  mesh.updateMatrixWorld(true);
  mesh.skeleton.update();
  const v = new THREE.Vector3();
  peer.applyBoneTransform = ns(() => {
    for (let i = 0; i < n; i++) {
      v.fromBufferAttribute(g.attributes.position, i);
      mesh.applyBoneTransform(i, v);
    }
    sink += v.x;
  }, n);
}

let native = {};
if (nativePath) {
  const out = JSON.parse(execFileSync(nativePath, ['--benchmark_format=json', '--benchmark_repetitions=5',
    '--benchmark_report_aggregates_only=true', '--benchmark_min_time=0.2'], { encoding: 'utf8' }));
  const median = (name) => out.benchmarks.find((x) => x.name === `${name}_median`);
  const perItem = (name, scale) => {
    const b = median(name);
    return b ? scale / b.items_per_second : NaN;
  };
  const time = (name) => {
    const b = median(name);
    return b ? b.real_time * ({ ns: 1e-3, us: 1, ms: 1e3 }[b.time_unit] ?? 1) : NaN;
  };
  native = {
    localToModel: perItem('BM_LocalToModel_1000x64', 1e9),
    linear: perItem('BM_SkinLinearBlend4_Positions/1/real_time', 1e9),
    linear2: perItem('BM_SkinLinearBlend4_Positions/2/real_time', 1e9),
    dual: perItem('BM_SkinDualQuaternion4_Positions/1/real_time', 1e9),
    ik: ['IkCcdWang1991', 'IkFabrikAristidou2011', 'IkJacobianTransposeWolovich1984', 'IkDlsWampler1986', 'IkSdlsBuss2005'].map((s) => time(`BM_${s}_Chain10`)),
    twoBone: time('BM_IkTwoBone') * 1e3,
    context: `${out.context.num_cpus} CPUs at ${out.context.mhz_per_cpu} MHz`,
  };
}

const f = (x, d = 2) => (Number.isFinite(x) ? x.toFixed(d) : '-');
const ratio = (a, b) => (Number.isFinite(a) && Number.isFinite(b) ? `${(a / b).toFixed(1)}x` : '-');
const mverts = (nsPerVertex) => (Number.isFinite(nsPerVertex) ? `${(1e3 / nsPerVertex).toFixed(0)} M` : '-');
console.log(`Machine: ${os.cpus()[0]?.model ?? 'unknown'}, ${os.cpus().length} cores; node ${process.version}; three.js r${THREE.REVISION}` +
  (native.context ? `; native: ${native.context}` : ''));
console.log('');
console.log('| work | native | wasm | three.js | wasm / native | three.js / wasm |');
console.log('|---|---:|---:|---:|---:|---:|');
console.log(`| local-to-model, 1000 skeletons of 64 joints (ns per joint) | ${f(native.localToModel)} | ${f(wasm.localToModel)} | - | ${ratio(wasm.localToModel, native.localToModel)} | - |`);
console.log(`| linear blend skinning, 4 influences, 1 thread (vertices/s) | ${mverts(native.linear)} | ${mverts(wasm.linear)} | ${mverts(peer.applyBoneTransform)} (applyBoneTransform) | ${ratio(wasm.linear, native.linear)} | ${ratio(peer.applyBoneTransform, wasm.linear)} |`);
console.log(`| linear blend skinning, 4 influences, 2 threads natively (vertices/s) | ${mverts(native.linear2)} | - | - | - | - |`);
console.log(`| dual quaternion skinning, 4 influences, 1 thread (vertices/s) | ${mverts(native.dual)} | ${mverts(wasm.dual)} | - | ${ratio(wasm.dual, native.dual)} | - |`);
for (const [k, name] of solverNames.entries()) {
  const peerCell = k === 0 ? `${f(peer.ccd)} (CCDIKSolver, ${f(peer.ccdSweeps, 1)} sweeps, ${(100 * peer.ccdReached).toFixed(0)}% reached)` : '-';
  console.log(`| IK ${name}, 10 joints to 1e-3 of the length (us per solve; ${f(wasm.sweeps[k], 1)} sweeps) | ${f(native.ik?.[k])} | ${f(wasm.ik[k])} | ${peerCell} | ${ratio(wasm.ik[k], native.ik?.[k])} | ${k === 0 ? ratio(peer.ccd, wasm.ik[k]) : '-'} |`);
}
console.log(`| two-bone IK (ns per solve) | ${f(native.twoBone, 0)} | ${f(wasm.twoBone, 0)} | - | ${ratio(wasm.twoBone, native.twoBone)} | - |`);
if (!Number.isFinite(sink)) console.log('(checksum not finite)');

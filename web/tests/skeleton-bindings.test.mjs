// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The skeleton bindings in node, on the studio's .wasm: IK solves give the same bits as the native
// command line (kinema ik), and a glTF character's skinning matrices are three.js's own
// Skeleton.boneMatrices (what the studio hands three.js for GPU skinning), with its feet kept on the
// ground by the foot-planting recipe.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';

import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

import { inlineGltf } from './gltf-in-node.mjs';
import { loadKinema } from './load-kinema.mjs';

const kinema = await loadKinema();
const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const shared = path.resolve(root, '../shared/data/gltf');
const native = path.join(root, 'build/release/apps/kinema/kinema');

function near(actual, expected, tol, what) {
  assert.ok(Math.abs(actual - expected) <= tol, `${what}: ${actual} is not within ${tol} of ${expected}`);
}

test('IK in wasm gives the native command line\'s bits, for every solver', () => {
  assert.ok(fs.existsSync(native), `${native} is missing: build the release preset first (scripts/test.sh builds it)`);
  const cases = [
    ['chain10.json', ['0.3,0.5,0.2'], ['ccd', 'fabrik', 'jacobian-transpose', 'dls', 'sdls']],
    ['arm.json', ['0.5,1.6,0.3'], ['ccd', 'fabrik', 'jacobian-transpose', 'dls', 'sdls']],
    ['tree-y.json', ['0.2,0.8,0.1', '-0.3,0.7,0'], ['fabrik', 'jacobian-transpose', 'dls', 'sdls']],
  ];
  const rig = new kinema.IkRig();
  for (const [file, targets, solvers] of cases) {
    const chainPath = path.join(root, 'scenes/ik', file);
    for (const solver of solvers) {
      const args = ['ik', chainPath, ...targets.flatMap((t) => ['--target', t]), '--solver', solver];
      const cli = JSON.parse(execFileSync(native, args, { encoding: 'utf8' }));
      assert.equal(rig.load(fs.readFileSync(chainPath, 'utf8')), '');
      targets.forEach((t, k) => rig.setTarget(k, ...t.split(',').map(Number)));
      assert.equal(rig.solve(solver, 1e-3, 100), '');
      assert.equal(rig.reached(), cli.reached, `${file} ${solver}: reached`);
      assert.equal(rig.iterations(), cli.iterations, `${file} ${solver}: iterations`);
      assert.equal(rig.error(), Math.fround(cli.error), `${file} ${solver}: error`);
      const p = rig.positions();
      cli.joints.forEach((j, i) => {
        // The command line prints each float as its shortest decimal: fround gives the float back.
        for (let c = 0; c < 3; c++) assert.equal(p[3 * i + c], Math.fround(j.position[c]), `${file} ${solver}: ${j.name}.position[${c}]`);
      });
    }
  }
  assert.match(rig.solve('ccd', 1e-3, 100), /a tree needs a solver of every effector at once/);
  assert.match(rig.load('{"format": "kinema-ik-chain", "version": 1, "joints": []}'), /^joints: expected from 2 to 1024 joints/);
  assert.equal(rig.jointCount(), 9, 'a refused file leaves the rig');
  rig.delete();
});

test('posing and skinning in wasm give the native command line\'s bits (kinema pose), both methods', () => {
  assert.ok(fs.existsSync(native), `${native} is missing: build the release preset first (scripts/test.sh builds it)`);
  const dir = path.join(shared, 'CesiumMan');
  const gltfPath = path.join(dir, 'CesiumMan.gltf');
  const figure = new kinema.Figure();
  figure.addFile('CesiumMan_data.bin', fs.readFileSync(path.join(dir, 'CesiumMan_data.bin')));
  assert.equal(figure.load('CesiumMan.gltf', fs.readFileSync(gltfPath)), '');
  for (const method of ['linear', 'dual-quaternion']) {
    const times = [0.25, 1.3];
    const cli = JSON.parse(execFileSync(native, ['pose', gltfPath, '--at', times.join(','), '--method', method], { encoding: 'utf8', maxBuffer: 1 << 26 }));
    times.forEach((t, i) => {
      figure.update(0, t, false, false);
      const mine = figure.skinnedPositions(0, method);
      const theirs = cli.meshes[0].positions[i];
      assert.equal(mine.length, theirs.length);
      for (let k = 0; k < mine.length; k++) assert.equal(mine[k], Math.fround(theirs[k]), `${method} at ${t}: coordinate ${k}`);
    });
  }
  figure.delete();
});


test('a character\'s skinning matrices are three.js\'s bone matrices, and planted feet stay on the ground', async () => {
  for (const model of ['CesiumMan', 'RiggedFigure']) {
    const dir = path.join(shared, model);
    assert.ok(fs.existsSync(dir), `${dir} is missing: these tests need ../shared/data beside the checkout`);
    const gltfPath = path.join(dir, `${model}.gltf`);
    const figure = new kinema.Figure();
    const gltf = JSON.parse(fs.readFileSync(gltfPath, 'utf8'));
    for (const b of gltf.buffers) figure.addFile(b.uri, fs.readFileSync(path.join(dir, b.uri)));
    assert.equal(figure.load(`${model}.gltf`, fs.readFileSync(gltfPath)), '');
    assert.equal(figure.rig(), 'legs,head,arm', `${model}: the recipes' joints are found by name`);

    const three = await new Promise((resolve, reject) => new GLTFLoader().parse(inlineGltf(gltfPath), '', resolve, reject));
    let skinned;
    three.scene.traverse((o) => {
      if (o.isSkinnedMesh && !skinned) skinned = o;
    });
    const mixer = new THREE.AnimationMixer(three.scene);
    mixer.clipAction(three.animations[0]).play();
    const duration = figure.duration(0);
    let worst = 0;
    for (const t of [0, 0.13 * duration, 0.5 * duration, 0.91 * duration]) {
      mixer.setTime(t);
      three.scene.updateMatrixWorld(true);
      skinned.skeleton.update();
      figure.update(0, t, false, false);
      const mine = figure.skinMatrices(0);
      const theirs = skinned.skeleton.boneMatrices;
      assert.equal(mine.length, theirs.length);
      for (let i = 0; i < mine.length; i++) worst = Math.max(worst, Math.abs(mine[i] - theirs[i]));
    }
    assert.ok(worst < 1e-4, `${model}: skinning matrices differ from three.js's by ${worst}`);

    // Feet on rippled, tilted ground: each ankle as high above the ground under it as the clip has it
    // above y = 0.
    for (const t of [0.2 * duration, 0.6 * duration]) {
      figure.setGround(0, 1, 0);
      figure.update(0, t, false, false);
      const flat = [...figure.ankleHeights()];
      figure.setGround(0.04, 0.7, 0.08);
      figure.update(0, t, true, false);
      assert.ok(figure.feetReached(), `${model} at ${t}: feet not planted (error ${figure.feetError()})`);
      [...figure.ankleHeights()].forEach((h, k) => near(h, flat[k], 1e-3, `${model} at ${t}: ankle ${k} above the ground`));
    }
    // The head turns to a point in front: the aim's angular error is small.
    figure.setGround(0, 1, 0);
    figure.setLookTarget(0.5, 1.6, 2);
    figure.update(0, 0.3 * duration, false, true);
    assert.ok(figure.headAngularError() < 0.05, `${model}: the head is ${figure.headAngularError()} rad off its target`);
    figure.delete();
  }
});

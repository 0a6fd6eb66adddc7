// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The anim bindings in node, on the studio's .wasm, checked against three.js where it has the same
// thing: Euler angles, glTF loading, and three.js's GLTFLoader reading Kinema's exported glTF.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';

import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

import { loadKinema } from './load-kinema.mjs';

const kinema = await loadKinema();
const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const shared = path.resolve(root, '../shared/data/gltf');

function near(actual, expected, tol, what) {
  assert.ok(Math.abs(actual - expected) <= tol, `${what}: ${actual} is not within ${tol} of ${expected}`);
}

test('Euler angles in every order give three.js quaternions', () => {
  let seed = 3;
  const random = () => ((seed = (seed * 16807) % 2147483647) / 2147483647) * 6 - 3;
  for (const order of ['XYZ', 'YXZ', 'ZXY', 'ZYX', 'YZX', 'XZY']) {
    for (let i = 0; i < 20; i++) {
      const [x, y, z] = [random(), random(), random()];
      const q = new THREE.Quaternion().setFromEuler(new THREE.Euler(x, y, z, order));
      const k = kinema.quatFromEuler(x, y, z, order);
      [q.x, q.y, q.z, q.w].forEach((v, c) => near(k[c], v, 1e-12, `${order} component ${c}`));
    }
  }
});

test('an AnimClip samples, edits and round-trips the shipped clips', () => {
  const clip = new kinema.AnimClip();
  const text = fs.readFileSync(path.join(root, 'scenes/clips/lecture-ball.json'), 'utf8');
  assert.equal(clip.load(text), '');
  const ball = clip.sample(0.6);
  near(ball[0], 2.6, 1e-6, 'x');
  near(ball[1], 1.6, 1e-6, 'y (the lecture prints 2.4; see docs/curves.md)');
  assert.equal(clip.setKey(0, 1, 1, 1, 2), '');  // the second key's y: 0 -> 2
  near(clip.sample(0.6)[1], 4 * 0.4 + 2 * 0.6, 1e-6, 'y after the edit');
  assert.match(clip.setKey(0, 1, NaN, 0, 0), /keys\[1\]\.time/);  // refused, nothing changed
  near(clip.sample(0.6)[1], 2.8, 1e-6, 'y after a refused edit');
  assert.equal(clip.setInterpolation(0, 0, 'bezier'), '');
  assert.equal(clip.setEasing(0, 0, 'quadInOut'), '');
  const again = new kinema.AnimClip();
  assert.equal(again.load(clip.toJson()), '');
  assert.equal(again.keyInterpolation(0, 0), 'bezier');
  assert.equal(again.keyEasing(0, 0), 'quadInOut');
  for (const t of [0, 0.3, 0.77, 1]) assert.deepEqual([...again.sample(t)], [...clip.sample(t)]);
  const bounce = new kinema.AnimClip();
  assert.equal(bounce.load(fs.readFileSync(path.join(root, 'scenes/clips/bouncing-ball.json'), 'utf8')), '');
  assert.equal(bounce.trackCount(), 5);
  assert.equal(bounce.markerCount(), 2);
  for (const c of [clip, again, bounce]) c.delete();
});

test('a glTF file read from memory samples as three.js does', () => {
  const dir = path.join(shared, 'BoxAnimated');
  assert.ok(fs.existsSync(dir), `${dir} is missing: these tests need ../shared/data beside the checkout`);
  const file = new kinema.AnimGltf();
  file.addFile('BoxAnimated0.bin', fs.readFileSync(path.join(dir, 'BoxAnimated0.bin')));
  assert.equal(file.load('BoxAnimated.gltf', fs.readFileSync(path.join(dir, 'BoxAnimated.gltf'))), '');
  assert.equal(file.clipCount(), 1);
  const clip = new kinema.AnimClip();
  assert.equal(clip.load(file.clipJson(0)), '');
  const ref = JSON.parse(fs.readFileSync(path.join(dir, 'reference_samples.json'), 'utf8'));
  for (const [i, t] of ref.times.entries()) {
    const values = clip.sample(t);
    for (let k = 0; k < clip.trackCount(); k++) {
      const node = ref.nodes.find((n) => n.node === clip.trackNodeIndex(k));
      const expected = node.samples[i][clip.trackProperty(k)];
      const off = clip.trackOffset(k);
      const sign = clip.trackProperty(k) === 'rotation' && expected.reduce((s, v, c) => s + v * values[off + c], 0) < 0 ? -1 : 1;
      expected.forEach((v, c) => near(sign * values[off + c], v, 1e-5, `node ${node.node} ${clip.trackProperty(k)} at ${t}`));
    }
  }
  const bad = new kinema.AnimGltf();
  assert.match(bad.load('BoxAnimated.gltf', fs.readFileSync(path.join(dir, 'BoxAnimated.gltf'))), /^BoxAnimated\.gltf: /);
  for (const o of [file, clip, bad]) o.delete();
});

test('three.js GLTFLoader plays Kinema\'s exported glTF as Kinema does', async () => {
  const clip = new kinema.AnimClip();
  assert.equal(clip.load(fs.readFileSync(path.join(root, 'scenes/clips/bouncing-ball.json'), 'utf8')), '');
  const glb = clip.gltf().slice();
  assert.ok(glb.length > 100, 'the export is empty');
  const gltf = await new Promise((resolve, reject) =>
    new GLTFLoader().parse(glb.buffer, '', resolve, reject));
  assert.equal(gltf.animations.length, 1);
  const tracks = gltf.animations[0].tracks;
  // translation, scale, rotation (colour and alpha are not glTF node properties).
  assert.deepEqual(tracks.map((t) => t.name.split('.').pop()).sort(), ['position', 'quaternion', 'scale']);
  const offsets = { position: 0, scale: 3, quaternion: 6 };
  for (const t of [0, 0.1, 0.33, 0.6, 0.61, 1.0, 1.5, 2.39]) {
    const mine = clip.sample(t);
    for (const track of tracks) {
      const kind = track.name.split('.').pop();
      const theirs = track.createInterpolant().evaluate(t);
      const off = offsets[kind];
      const sign = kind === 'quaternion' && [0, 1, 2, 3].reduce((s, c) => s + theirs[c] * mine[off + c], 0) < 0 ? -1 : 1;
      // Baked where glTF cannot say it (eased and Bezier segments), refined to 1e-4 of the range.
      for (let c = 0; c < theirs.length; c++) near(sign * theirs[c], mine[off + c], 1e-3, `${kind}[${c}] at ${t}`);
    }
  }
  clip.delete();
});

test('the lecture\'s explicit Euler example through the particle bindings', () => {
  const world = new kinema.ParticleWorld();
  assert.equal(world.load(fs.readFileSync(path.join(root, 'scenes/lecture-euler.json'), 'utf8')), '');
  const expected = [[0.1, 0.2], [0.2, -0.6], [0.3, -2.4]];
  for (const [x, y] of expected) {
    assert.equal(world.step(0), '');
    near(world.column('position_x')[0], x, 1e-6, 'x');
    near(world.column('position_y')[0], y, 2e-6, 'y');
  }
  assert.match(world.load('{"emitters": [{"rate": "lots"}]}'), /^emitters\[0\]\.rate: expected a number/);
  assert.equal(world.size(), 1, 'a refused scene leaves the running one');
  world.delete();
});

test('a particle world gives springs, pins, drawing hints and the depth order as typed arrays', () => {
  const world = new kinema.ParticleWorld();
  assert.equal(world.load(fs.readFileSync(path.join(root, 'scenes/rope.json'), 'utf8')), '');
  assert.deepEqual(JSON.parse(world.render()), { blending: 'normal', sprite: 'ball', springs: true });
  const springs = world.springs();
  assert.ok(springs instanceof Uint32Array);
  assert.equal(springs.length, 2 * (40 + 39));
  assert.deepEqual([...springs.slice(0, 2)], [0, 1], 'the first segment joins the first two particles');
  assert.deepEqual([...world.pinned()], [0]);
  assert.ok(world.place(40, 0, 5, 0));
  assert.equal(world.column('position_y')[40], 5);
  assert.equal(world.place(41, 0, 0, 0), false, 'no particle 41');
  // Far to near along -z from z = 10: the particles sorted by decreasing distance.
  const x = world.column('position_x');
  world.place(3, 0, 0, -50);
  const order = world.depthOrder(0, 0, 10, 0, 0, -1);
  assert.equal(order.length, 41);
  assert.equal(order[0], 3, 'the farthest first');
  const z = world.column('position_z');
  for (let i = 1; i < order.length; i++) assert.ok(10 - z[order[i - 1]] >= 10 - z[order[i]]);
  assert.ok(x.length >= 41);
  world.delete();
});

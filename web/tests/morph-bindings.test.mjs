// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The morph bindings in node, on the studio's .wasm: the ICT face's 53 expression shapes evaluated by
// Kinema against three.js's own CPU morphing (Mesh.getVertexPosition with morphTargetInfluences, on
// the same .glb loaded by its GLTFLoader), and the face's jaw where jawOpen puts it.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';

import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

import './gltf-in-node.mjs';
import { loadKinema } from './load-kinema.mjs';

const kinema = await loadKinema();
const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const faceDir = path.resolve(root, '../shared/data/face');
const glb = fs.readFileSync(path.join(faceDir, 'ICTFace.glb'));
const faceJson = JSON.parse(fs.readFileSync(path.join(faceDir, 'ICTFace.json'), 'utf8'));

function loadFace() {
  const face = new kinema.MorphMesh();
  assert.equal(face.load('ICTFace.glb', glb), '');
  return face;
}

test('Kinema evaluates the ICT face\'s 53 shapes as three.js morphs it on the CPU', async () => {
  const face = loadFace();
  assert.equal(face.vertexCount(), 24591);
  assert.equal(face.shapeCount(), 53);
  assert.deepEqual(Array.from({ length: 53 }, (_, i) => face.shapeName(i)), faceJson.expressions);
  const gltf = await new GLTFLoader().parseAsync(glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength), '');
  let mesh = null;
  gltf.scene.traverse((o) => { if (o.isMesh && !mesh) mesh = o; });
  assert.ok(mesh && mesh.morphTargetInfluences.length === 53, 'three.js finds the 53 morph targets');
  let seed = 11;
  const random = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
  for (const trial of ['all at 1', 'random']) {
    const w = Array.from({ length: 53 }, () => (trial === 'all at 1' ? 1 : random() < 0.3 ? 0 : random()));
    face.weights().set(w);
    face.evaluate(false);
    const p = face.positions();
    mesh.morphTargetInfluences.splice(0, 53, ...w);
    const v = new THREE.Vector3();
    let worst = 0;
    for (let i = 0; i < face.vertexCount(); i += 3) {
      mesh.getVertexPosition(i, v);
      worst = Math.max(worst, Math.abs(v.x - p[3 * i]), Math.abs(v.y - p[3 * i + 1]), Math.abs(v.z - p[3 * i + 2]));
    }
    console.log(`${trial}: worst difference from three.js ${worst.toExponential(2)} m`);
    assert.ok(worst < 1e-6, `${trial}: Kinema's positions are three.js's within 1e-6 m (worst ${worst})`);
  }
  face.delete();
});

test('jawOpen drops the chin, and normals follow the open mouth', () => {
  const face = loadFace();
  const chin = faceJson.landmark_vertices[8];  // the 68-point layout's chin
  const neutral = Array.from(face.positions().slice(3 * chin, 3 * chin + 3));
  const w = face.weights();
  w.fill(0);
  w[face.find('jawOpen')] = 1;
  face.evaluate(true);
  const open = Array.from(face.positions().slice(3 * chin, 3 * chin + 3));
  const drop = neutral[1] - open[1];
  console.log(`jawOpen = 1 moves the chin down ${(100 * drop).toFixed(2)} cm`);
  assert.ok(drop > 0.005 && drop < 0.05, `the chin drops a centimetre or a few (${drop} m)`);
  const n = face.normals();
  let unit = 0;
  for (let i = 0; i < face.vertexCount(); i++) unit = Math.max(unit, Math.abs(Math.hypot(n[3 * i], n[3 * i + 1], n[3 * i + 2]) - 1));
  assert.ok(unit < 1e-5, `every normal is unit length (worst ${unit})`);
  assert.match(new kinema.MorphMesh().load('x.glb', new Uint8Array([1, 2, 3])), /^x\.glb/);
  face.delete();
});

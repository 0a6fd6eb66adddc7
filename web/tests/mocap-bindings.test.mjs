// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The mocap page's session (MocapStudio) in node, on the studio's .wasm: what it plays is what the
// native `kinema retarget` writes (both played by three.js: the studio's own export and the command
// line's file), its BVH export reads back in three.js's BVHLoader, foot-skate removal lowers the
// skate it shows, and bad input gets an error naming the file, line or bone.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';

import * as THREE from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

import './gltf-in-node.mjs';
import { loadKinema } from './load-kinema.mjs';

const kinema = await loadKinema();
const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const shared = path.resolve(root, '../shared/data');
const native = path.join(root, 'build/release/apps/kinema/kinema');
const figureDir = path.join(shared, 'gltf/RiggedFigure');
const mapFile = path.join(root, 'scenes/mocap/riggedfigure.bone-map.json');

function session(capture) {
  const s = new kinema.MocapStudio();
  assert.equal(s.loadCapture(path.basename(capture), fs.readFileSync(capture)), '');
  s.addCharacterFile('RiggedFigure0.bin', fs.readFileSync(path.join(figureDir, 'RiggedFigure0.bin')));
  assert.equal(s.loadCharacter('RiggedFigure.gltf', fs.readFileSync(path.join(figureDir, 'RiggedFigure.gltf'))), '');
  assert.equal(s.loadMap(1, fs.readFileSync(mapFile, 'utf8')), '');
  return s;
}

const parseGlb = (bytes) => new GLTFLoader().parseAsync(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength), '');

/** three.js plays a glTF's first animation: each joint's world position at t. */
function player(gltf) {
  const mixer = new THREE.AnimationMixer(gltf.scene);
  const action = mixer.clipAction(gltf.animations[0]);
  action.setLoop(THREE.LoopOnce);
  action.clampWhenFinished = true;
  action.play();
  return (t, name) => {
    mixer.setTime(t);
    gltf.scene.updateMatrixWorld(true);
    return gltf.scene.getObjectByName(name).getWorldPosition(new THREE.Vector3());
  };
}

test('the mocap page plays what kinema retarget writes, and its .glb export is that file as three.js plays it', async () => {
  assert.ok(fs.existsSync(native), `${native} is missing: build the release preset first (scripts/test.sh builds it)`);
  const capture = path.join(shared, 'bvh/cmu_01_01.bvh');
  const s = session(capture);
  s.setOptions(true, true, true, 8, true, 30);
  assert.equal(s.retarget(), '');
  assert.equal(s.frameCount(), 688);
  const out = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'kinema-mocap-')), 'figure.glb');
  execFileSync(native, ['retarget', capture, path.join(figureDir, 'RiggedFigure.gltf'), out, '--map', mapFile, '--fix-feet', '--filter', '8'], { stdio: 'pipe' });
  const cli = player(await parseGlb(fs.readFileSync(out)));
  const exported = player(await parseGlb(s.exportGlb()));
  const worst = { cli: 0, exported: 0 };
  for (let f = 0; f < s.frameCount(); f += 7) {
    const t = f * s.frameTime();
    s.update(t);
    const p = s.characterPositions();
    for (let j = 0; j < s.characterJointCount(); j++) {
      const name = s.characterJointName(j);
      const here = new THREE.Vector3(p[3 * j], p[3 * j + 1], p[3 * j + 2]);
      worst.cli = Math.max(worst.cli, here.distanceTo(cli(t, name)));
      worst.exported = Math.max(worst.exported, here.distanceTo(exported(t, name)));
    }
  }
  console.log(`the page's pose against three.js playing kinema retarget's file: ${worst.cli.toExponential(2)}; its own export: ${worst.exported.toExponential(2)} (figure units)`);
  assert.ok(worst.cli < 1e-4, `the page plays what the command line writes (worst ${worst.cli})`);
  assert.ok(worst.exported < 1e-4, `the exported .glb plays the same (worst ${worst.exported})`);
  s.delete();
});

test('the mocap page\'s BVH export reads in three.js\'s BVHLoader, and foot-skate removal lowers the skate it shows', () => {
  const s = session(path.join(root, 'scenes/mocap/walk.bvh'));
  s.setOptions(true, true, true, 0, false, 30);
  assert.equal(s.retarget(), '');
  const liveWorst = () => {
    let w = 0;
    for (let f = 0; f < s.frameCount(); f++) w = Math.max(w, ...s.skateAt(f));
    return w;
  };
  const before = { reported: s.skateBefore(), live: liveWorst() };
  const contacts = [0, 1].map((k) => Array.from(s.contacts(k)).reduce((a, b) => a + b, 0) / s.frameCount());
  s.setOptions(true, true, true, 0, true, 30);
  assert.equal(s.retarget(), '');
  const after = { reported: s.skateAfter(), live: liveWorst() };
  console.log(`the walk on RiggedFigure: feet down ${contacts.map((c) => (100 * c).toFixed(0)).join('% and ')}% of frames; skate ${before.reported.toFixed(4)} (live worst ${before.live.toFixed(4)}) before, ${after.reported.toFixed(5)} (${after.live.toFixed(5)}) after`);
  for (const c of contacts) assert.ok(c > 0.4 && c < 0.8, `each foot is down for about the walk's 60% duty (${c})`);
  assert.ok(before.live > 0.005, `the retargeted walk skates (${before.live})`);
  assert.ok(after.live < 1e-4 && after.reported < 1e-4, `foot-skate removal holds the planted feet (${after.reported})`);
  // The skate shown live grows over a contact to the worst the clean-up reports (the live one is
  // horizontal, the reported one in 3D: no more than it).
  assert.ok(before.live <= before.reported + 1e-6, `live ${before.live} <= reported ${before.reported}`);

  const bvh = new BVHLoader().parse(s.exportBvh());
  assert.equal(bvh.clip.tracks.length > 0, true);
  assert.ok(Math.abs(bvh.clip.duration - s.duration()) < 1e-6, `the BVH lasts ${bvh.clip.duration} s, the motion ${s.duration()} s`);
  // Its hips, played by three.js, are where the page has them.
  const rootBone = bvh.skeleton.bones[0];
  const holder = new THREE.Object3D();
  holder.add(rootBone);
  const mixer = new THREE.AnimationMixer(holder);
  const action = mixer.clipAction(bvh.clip);
  action.setLoop(THREE.LoopOnce);
  action.clampWhenFinished = true;
  action.play();
  let worst = 0;
  for (let f = 0; f < s.frameCount(); f += 5) {
    const t = f * s.frameTime();
    mixer.setTime(t);
    holder.updateMatrixWorld(true);
    s.update(t);
    const p = s.characterPositions();
    for (let j = 0; j < s.characterJointCount(); j++) {
      const bone = holder.getObjectByName(s.characterJointName(j));
      if (!bone) continue;
      worst = Math.max(worst, bone.getWorldPosition(new THREE.Vector3()).distanceTo(new THREE.Vector3(p[3 * j], p[3 * j + 1], p[3 * j + 2])));
    }
  }
  assert.ok(worst < 1e-3, `three.js plays the exported BVH where the page poses the figure (worst ${worst})`);
  s.delete();
});

test('the mocap page names what is wrong: the file and line of a bad capture, the bone a map lacks', () => {
  const s = new kinema.MocapStudio();
  const bad = 'HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Wrotation\n}\n';
  assert.match(s.loadCapture('bad.bvh', new TextEncoder().encode(bad)), /^bad\.bvh:5:/);
  assert.equal(s.hasCapture(), false);
  assert.match(s.retarget(), /open a capture and a character first/);
  const walk = session(path.join(root, 'scenes/mocap/walk.bvh'));
  const hips = Array.from({ length: walk.boneCount() }, (_, b) => walk.boneName(b)).indexOf('hips');
  assert.equal(walk.setMappedJoint(1, hips, -1), true);
  assert.match(walk.retarget(), /hips/);
  assert.equal(walk.setMappedJoint(1, hips, 10000), false);
  assert.match(walk.loadMap(1, '{"format": "kinema-bone-map", "version": 1, "bones": {"hips": "no_such_joint"}}'), /no_such_joint/);
  walk.delete();
  s.delete();
});

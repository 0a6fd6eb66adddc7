// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Retargeting CMU 01_01 onto RiggedFigure, Kinema's (`kinema retarget`, loaded back by three.js's
// GLTFLoader and played by its AnimationMixer) beside three.js's own SkeletonUtils.retargetClip (what
// web users run today) on the same capture and character, measured the same way: the hands' and
// feet's paths about the shoulders and hips, divided by the limb's length, against the capture's (as
// three.js's BVHLoader and AnimationMixer play it). The issue asks 5% of the limb's length.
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
import * as SkeletonUtils from 'three/examples/jsm/utils/SkeletonUtils.js';

import { inlineGltf } from './gltf-in-node.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const shared = path.resolve(root, '../shared/data');
const native = path.join(root, 'build/release/apps/kinema/kinema');
const mapFile = path.join(root, 'scenes/mocap/riggedfigure.bone-map.json');


const parseGltf = (data) => new Promise((resolve, reject) => new GLTFLoader().parse(data, '', resolve, reject));

// The limbs, by the capture's names and the figure's (the shipped bone map).
const figureBones = JSON.parse(fs.readFileSync(mapFile, 'utf8')).bones;
const cmuBones = {
  leftUpperLeg: 'LeftUpLeg', leftLowerLeg: 'LeftLeg', leftFoot: 'LeftFoot', rightUpperLeg: 'RightUpLeg', rightLowerLeg: 'RightLeg', rightFoot: 'RightFoot',
  leftUpperArm: 'LeftArm', leftLowerArm: 'LeftForeArm', leftHand: 'LeftHand', rightUpperArm: 'RightArm', rightLowerArm: 'RightForeArm', rightHand: 'RightHand',
  hips: 'Hips', spine: 'LowerBack', chest: 'Spine', neck: 'Neck', head: 'Head',
};
const limbs = [['leftUpperLeg', 'leftLowerLeg', 'leftFoot'], ['rightUpperLeg', 'rightLowerLeg', 'rightFoot'],
  ['leftUpperArm', 'leftLowerArm', 'leftHand'], ['rightUpperArm', 'rightLowerArm', 'rightHand']];

/** World positions of the named bones of `object` (all three of each limb). */
function limbPositions(object, names) {
  object.updateMatrixWorld(true);
  return limbs.map((l) => l.map((b) => object.getObjectByName(names[b]).getWorldPosition(new THREE.Vector3())));
}
const limbLength = (p) => p[1].distanceTo(p[0]) + p[2].distanceTo(p[1]);
/** The limb's end about its root, in limb lengths. */
const reach = (p, length) => p[2].clone().sub(p[0]).divideScalar(length);

test('CMU 01_01 on RiggedFigure: Kinema\'s retargeting and three.js\'s SkeletonUtils.retargetClip, measured alike', async () => {
  assert.ok(fs.existsSync(native), `${native} is missing: build the release preset first (scripts/test.sh builds it)`);
  const bvhFile = path.join(shared, 'bvh/cmu_01_01.bvh');
  const figureFile = path.join(shared, 'gltf/RiggedFigure/RiggedFigure.gltf');
  const fps = 30;

  // The capture as three.js plays it.
  const capture = new BVHLoader().parse(fs.readFileSync(bvhFile, 'utf8'));
  const captureRoot = new THREE.Object3D();
  captureRoot.add(capture.skeleton.bones[0]);
  captureRoot.updateMatrixWorld(true);
  const captureLengths = limbPositions(captureRoot, cmuBones).map(limbLength);  // (before any frame: the OFFSETs)
  const captureMixer = new THREE.AnimationMixer(captureRoot);
  captureMixer.clipAction(capture.clip).play();

  // Kinema: the command line writes the animated figure; three.js loads and plays it.
  const out = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'kinema-mocap-')), 'figure-walk.glb');
  execFileSync(native, ['retarget', bvhFile, figureFile, out, '--map', mapFile, '--fps', String(fps)], { stdio: 'pipe' });
  const kinemaGltf = await parseGltf(fs.readFileSync(out).buffer);
  const kinemaMixer = new THREE.AnimationMixer(kinemaGltf.scene);
  const kinemaAction = kinemaMixer.clipAction(kinemaGltf.animations[0]);
  kinemaAction.setLoop(THREE.LoopOnce);
  kinemaAction.clampWhenFinished = true;
  kinemaAction.play();

  // three.js: retargetClip onto the same figure, bone names by the same map, the hips scaled by the
  // hip heights as Kinema scales them.
  const threeGltf = await parseGltf(inlineGltf(figureFile));
  const figureLengths = limbPositions(threeGltf.scene, figureBones).map(limbLength);
  let skinned = null;
  threeGltf.scene.traverse((o) => { if (o.isSkinnedMesh && !skinned) skinned = o; });
  assert.ok(skinned, 'RiggedFigure has a skinned mesh');
  const names = {};
  for (const [bone, joint] of Object.entries(figureBones)) if (cmuBones[bone]) names[joint] = cmuBones[bone];
  const retargeted = SkeletonUtils.retargetClip(skinned, capture.skeleton, capture.clip, { names, hip: 'Hips', fps, scale: 0.038 });
  const threeMixer = new THREE.AnimationMixer(skinned);
  threeMixer.clipAction(retargeted).play();

  const worst = { kinema: [0, 0, 0, 0], three: [0, 0, 0, 0] };
  const frames = Math.floor(capture.clip.duration * fps);
  for (let f = 0; f < frames; f += 4) {
    const t = f / fps;
    captureMixer.setTime(t);
    kinemaMixer.setTime(t);
    threeMixer.setTime(t);
    const c = limbPositions(captureRoot, cmuBones);
    const k = limbPositions(kinemaGltf.scene, figureBones);
    const h = limbPositions(threeGltf.scene, figureBones);
    for (let l = 0; l < 4; l++) {
      const want = reach(c[l], captureLengths[l]);
      worst.kinema[l] = Math.max(worst.kinema[l], reach(k[l], figureLengths[l]).distanceTo(want));
      worst.three[l] = Math.max(worst.three[l], reach(h[l], figureLengths[l]).distanceTo(want));
    }
  }
  const show = (w) => w.map((x) => x.toFixed(4)).join(', ');
  console.log(`limb paths, worst difference in limb lengths (left leg, right leg, left arm, right arm): Kinema ${show(worst.kinema)}; three.js SkeletonUtils.retargetClip ${show(worst.three)}`);
  for (const w of worst.kinema) assert.ok(w < 0.05, `Kinema's retargeting follows the capture's limb paths within 5%: ${show(worst.kinema)}`);
  for (const w of worst.three) assert.ok(Number.isFinite(w));
});

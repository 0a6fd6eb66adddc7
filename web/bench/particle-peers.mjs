// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The peers' fountains for web/bench/particles.bench.mjs: scenes/fountain.json at 30 times its rate
// (90 000 particles a second from a cone of radius 0.08 m and half-angle 0.18 rad, speed 7.5 +- 0.6
// m/s, lifetimes 2.2 +- 0.4 s, gravity, a floor with restitution 0.3, colour and size over life) in
// three.quarks and in Babylon.js's CPU ParticleSystem, each stepped at 60 Hz without drawing.
import * as THREE from 'three';
import { ParticleSystem as QuarksSystem } from 'three.quarks';
import {
  ApplyCollision, ApplyForce, Bezier, ColorOverLife, ColorRange, ConeEmitter, ConstantColor, ConstantValue, IntervalValue,
  PiecewiseBezier, SizeOverLife, Vector3, Vector4,
} from 'quarks.core';
import { NullEngine } from '@babylonjs/core/Engines/nullEngine.js';
import { Color4 } from '@babylonjs/core/Maths/math.color.js';
import { Vector3 as BVector3 } from '@babylonjs/core/Maths/math.vector.js';
import { ParticleSystem as BabylonSystem } from '@babylonjs/core/Particles/particleSystem.js';
import { Scene } from '@babylonjs/core/scene.js';
import { Logger } from '@babylonjs/core/Misc/logger.js';

const rate = 3000 * 30;
const dt = 1 / 60;

/** three.quarks: returns { step(), live() }. The simulation step only (its batch renderer's buffer
 *  fill is not counted). */
export function quarksFountain() {
  const floor = {
    resolve(pos, normal) {
      if (pos.y >= 0) return false;
      pos.y = 0;
      normal.set(0, 1, 0);
      return true;
    },
  };
  const ps = new QuarksSystem({
    looping: true,
    duration: 10,
    startLife: new IntervalValue(1.8, 2.6),
    startSpeed: new IntervalValue(6.9, 8.1),
    startSize: new IntervalValue(0.03, 0.05),
    startColor: new ConstantColor(new Vector4(0.35, 0.65, 1, 0.9)),
    emissionOverTime: new ConstantValue(rate),
    shape: new ConeEmitter({ radius: 0.08, angle: 0.18, thickness: 1 }),
    material: new THREE.MeshBasicMaterial(),
    worldSpace: true,
    behaviors: [
      new ApplyForce(new Vector3(0, -1, 0), new ConstantValue(9.81)),
      new ApplyCollision(floor, 0.3),
      new ColorOverLife(new ColorRange(new Vector4(0.35, 0.65, 1, 0.9), new Vector4(0.35, 0.65, 1, 0))),
      new SizeOverLife(new PiecewiseBezier([[new Bezier(1, 0.83, 0.67, 0.5), 0]])),
    ],
  });
  new THREE.Scene().add(ps.emitter);
  ps.emitter.updateMatrixWorld(true);
  return { step: () => ps.update(dt), live: () => ps.particleNum };
}

/** Babylon.js: the CPU ParticleSystem on a NullEngine, advanced by animate(true) (the simulation
 *  without the vertex-buffer fill, which a NullEngine would not draw anyway). */
export function babylonFountain() {
  Logger.LogLevels = Logger.ErrorLogLevel;
  const scene = new Scene(new NullEngine());
  const ps = new BabylonSystem('fountain', 6700 * 30, scene);
  ps.emitter = new BVector3(0, 0.05, 0);
  ps.createConeEmitter(0.08, 0.18);
  ps.emitRate = rate;
  ps.minLifeTime = 1.8;
  ps.maxLifeTime = 2.6;
  ps.minEmitPower = 6.9;
  ps.maxEmitPower = 8.1;
  ps.minSize = 0.03;
  ps.maxSize = 0.05;
  ps.gravity = new BVector3(0, -9.81, 0);
  ps.addColorGradient(0, new Color4(0.35, 0.65, 1, 0.9));
  ps.addColorGradient(1, new Color4(0.35, 0.65, 1, 0));
  ps.addSizeGradient(0, 1);
  ps.addSizeGradient(1, 0.5);
  ps.updateSpeed = dt;
  ps.preWarmStepOffset = 1;
  ps.start();
  return { step: () => ps.animate(true), live: () => ps.getActiveCount() };
}

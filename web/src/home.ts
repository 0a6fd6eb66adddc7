// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The studio's home page: every page, and a small live scene so that the frame time and the
// engine's time per frame are there from the start.
import * as THREE from 'three';

import './style.css';
import { loadEngine } from './engine';
import { FrameHud } from './hud';
import { pages } from './pages';

const list = document.getElementById('pages')!;
for (const page of pages) {
  const li = document.createElement('li');
  const a = document.createElement('a');
  a.href = page.href;
  a.textContent = page.title;
  const p = document.createElement('p');
  p.textContent = page.summary;
  li.append(a, p);
  list.appendChild(li);
}

const params = new URLSearchParams(location.search);
const autoplay = params.get('autoplay') !== '0';
const kinema = await loadEngine();
const hud = new FrameHud();

const canvas = document.getElementById('preview') as HTMLCanvasElement;
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
const scene = new THREE.Scene();
const camera = new THREE.OrthographicCamera(-6, 6, 1.6, -1.6, -10, 10);

// A centripetal Catmull-Rom curve through a wave, and a ball travelling along it at constant speed.
const curve = new kinema.Curve2();
curve.setType('catmull-rom');
curve.setPoints([-5, 0, -3, 1, -1, -0.8, 1, 0.9, 3, -1, 5, 0.3]);
curve.build();
const samples = curve.sample(300);
const line = new THREE.Line(
  new THREE.BufferGeometry().setAttribute('position', toPositions(samples)),
  new THREE.LineBasicMaterial({ color: 0x7cc4ff }),
);
const ball = new THREE.Mesh(new THREE.CircleGeometry(0.15, 24), new THREE.MeshBasicMaterial({ color: 0xffb347 }));
scene.add(line, ball);

function toPositions(xy: Float64Array): THREE.BufferAttribute {
  const n = xy.length / 2;
  const a = new Float32Array(3 * n);
  for (let i = 0; i < n; i++) {
    a[3 * i] = xy[2 * i];
    a[3 * i + 1] = xy[2 * i + 1];
  }
  return new THREE.BufferAttribute(a, 3);
}

function resize(): void {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  renderer.setSize(w, h, false);
  const half = (1.6 * w) / h;
  camera.left = -half;
  camera.right = half;
  camera.updateProjectionMatrix();
}
resize();
addEventListener('resize', resize);

let frames = 0;
function frame(now: number): void {
  hud.frame(now);
  const f = autoplay ? ((now / 1000) % 4) / 4 : 0.3;
  const p = hud.engineCall(() => curve.pointAndTangent(curve.parameterAtFraction(f)));
  ball.position.set(p[0], p[1], 0.1);
  renderer.render(scene, camera);
  frames++;
  (window as unknown as { __studio: object }).__studio = { ready: true, frames, page: 'home' };
  requestAnimationFrame(frame);
}
requestAnimationFrame(frame);

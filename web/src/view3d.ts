// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// What the 3D pages share (the animation, particle and fluid pages): a three.js view in the page's #view element (renderer, scene,
// perspective camera with orbit controls, resized with the window), the ray under the pointer, and a
// world point's place on the page.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export interface View3d {
  view: HTMLElement;
  renderer: THREE.WebGLRenderer;
  scene: THREE.Scene;
  camera: THREE.PerspectiveCamera;
  controls: OrbitControls;
  /** Fits the canvas and the camera to the #view element (also on every window resize). */
  resize(): void;
  /** The ray from the camera under the pointer. */
  ray(e: PointerEvent): THREE.Ray;
  /** A world point's position on the page, in CSS pixels. */
  screenOf(p: THREE.Vector3): [number, number];
}

export function createView3d(fov: number, near: number, far: number): View3d {
  const view = document.getElementById('view')!;
  // preserveDrawingBuffer: the browser tests read the canvas back.
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x101216);
  const camera = new THREE.PerspectiveCamera(fov, 1, near, far);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;
  const resize = () => {
    const w = view.clientWidth;
    const h = view.clientHeight;
    renderer.setPixelRatio(devicePixelRatio);
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  };
  addEventListener('resize', resize);
  const ray = (e: PointerEvent) => {
    const rect = renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1);
    const caster = new THREE.Raycaster();
    caster.setFromCamera(ndc, camera);
    return caster.ray;
  };
  const screenOf = (p: THREE.Vector3): [number, number] => {
    const rect = renderer.domElement.getBoundingClientRect();
    const q = p.clone().project(camera);
    return [rect.left + ((q.x + 1) / 2) * rect.width, rect.top + ((1 - q.y) / 2) * rect.height];
  };
  return { view, renderer, scene, camera, controls, resize, ray, screenOf };
}

/** The studio's lighting for lit (non-particle) scenes: a sky-ground hemisphere and a sun. */
export function addStudioLights(scene: THREE.Scene): void {
  scene.add(new THREE.HemisphereLight(0xdde6ff, 0x202020, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 2.0);
  sun.position.set(4, 8, 6);
  scene.add(sun);
}

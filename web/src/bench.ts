// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The particle benchmark in the browser (web/bench/particles.bench.mjs --chromium opens it): the
// same Kinema rows as in node, with the studio's module (?module=simd) or the no-SIMD build copied
// to dist/nosimd/ (?module=nosimd). Not linked from the studio's home page.
import fountainJson from '../../scenes/fountain.json?raw';
import { loadEngine } from './engine';
import type { KinemaModule } from './kinema';

interface BenchModule extends KinemaModule {
  benchGravitySetup(n: number): void;
  benchGravityStep(steps: number): number;
  benchFountainSetup(json: string, scale: number): number;
  benchFountainStep(steps: number): number;
}

const params = new URLSearchParams(location.search);
const runs = Number(params.get('runs') ?? 9);
const median = (a: number[]) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];

function rate(step: () => number): number {
  // Warm up for a second: Chromium tiers wasm up from its baseline compiler in the background.
  for (const end = performance.now() + 1000; performance.now() < end; ) step();
  const t: number[] = [];
  for (let r = 0; r < runs; r++) {
    const t0 = performance.now();
    const n = step();
    t.push(n / ((performance.now() - t0) / 1e3));
  }
  return median(t);
}

async function load(): Promise<BenchModule> {
  if (params.get('module') === 'nosimd') {
    const url = new URL('./nosimd/kinema_web.mjs', location.href).href;
    const { default: create } = await import(/* @vite-ignore */ url);
    return create();
  }
  return (await loadEngine()) as BenchModule;
}

const k = await load();
k.benchGravitySetup(1 << 20);
const gravity = rate(() => (k.benchGravityStep(10), 10 * (1 << 20)));
const live = k.benchFountainSetup(fountainJson, 30);
const fountain = rate(() => k.benchFountainStep(10));
const liveLarge = k.benchFountainSetup(fountainJson, 150);
const fountainLarge = rate(() => k.benchFountainStep(4));
const result = { gravity, fountain, live, fountainLarge, liveLarge };
document.getElementById('out')!.textContent = JSON.stringify(result, null, 2);
(window as unknown as { __bench: unknown }).__bench = { done: true, result };

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The particle benchmark in the browser (web/bench/particles.bench.mjs --chromium opens it): the
// same Kinema rows as in node, with the studio's module (?module=simd) or the no-SIMD build copied
// to dist/nosimd/ (?module=nosimd). Not linked from the studio's home page.
import fountainJson from '../../scenes/fountain.json?raw';
import { loadEngine } from './engine';
import type { KinemaModule } from './kinema';
import { type BenchEngine, kinemaRows, rateTimer } from '../bench/particle-rows.mjs';

interface BenchModule extends KinemaModule, BenchEngine {}

const params = new URLSearchParams(location.search);
const rate = rateTimer(Number(params.get('runs') ?? 9));

async function load(): Promise<BenchModule> {
  if (params.get('module') === 'nosimd') {
    const url = new URL('./nosimd/kinema_web.mjs', location.href).href;
    const { default: create } = await import(/* @vite-ignore */ url);
    return create();
  }
  return (await loadEngine()) as BenchModule;
}

const result = kinemaRows(await load(), fountainJson, rate);
document.getElementById('out')!.textContent = JSON.stringify(result, null, 2);
(window as unknown as { __bench: unknown }).__bench = { done: true, result };

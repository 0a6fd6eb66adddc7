// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Loads the engine (the wasm module built by CMake into src/generated/) once per page.
import createKinema from './generated/kinema_web.mjs';
import type { KinemaModule } from './kinema';

let engine: Promise<KinemaModule> | undefined;

export function loadEngine(): Promise<KinemaModule> {
  engine ??= createKinema();
  return engine;
}

/** The fluid pages' engine: on a cross-origin isolated page the threaded fluid module (built by the
 *  wasm-threads preset into public/mt/, served as it is), with `threads` of them for each world
 *  (the URL's ?threads=N, else the machine's cores, at most 4: the module starts a pool of 3 workers);
 *  elsewhere, or with ?threads=1, the single-threaded engine. */
export interface FluidEngine {
  module: Pick<KinemaModule, 'FluidWorld' | 'plyMeshJson'>;
  threads: number;
  /** Whether the fluid's memory is shared (views into it are then copied before WebGL reads them). */
  shared: boolean;
}

export async function loadFluidEngine(): Promise<FluidEngine> {
  const asked = Number(new URLSearchParams(location.search).get('threads'));
  const threads = Math.max(1, Math.min(4, asked >= 1 ? Math.floor(asked) : navigator.hardwareConcurrency || 1));
  if (globalThis.crossOriginIsolated && threads > 1) {
    try {
      const url = new URL('mt/kinema_fluid_mt.mjs', document.baseURI).href;
      const create = ((await import(/* @vite-ignore */ url)) as { default: () => Promise<FluidEngine['module']> }).default;
      return { module: await create(), threads, shared: true };
    } catch (e) {
      console.warn(`the threaded fluid module did not load (${String(e)}); running on one thread`);
    }
  }
  return { module: await loadEngine(), threads: 1, shared: false };
}

/** Calls `once` (an engine step that returns '' or a blow-up message) n times, stopping at the first
 *  message, which it returns: the pages' test hooks step their worlds with it. */
export function repeatSteps(n: number, once: () => string): string {
  for (let i = 0; i < n; i++) {
    const e = once();
    if (e) return e;
  }
  return '';
}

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

/** Calls `once` (an engine step that returns '' or a blow-up message) n times, stopping at the first
 *  message, which it returns: the pages' test hooks step their worlds with it. */
export function repeatSteps(n: number, once: () => string): string {
  for (let i = 0; i < n; i++) {
    const e = once();
    if (e) return e;
  }
  return '';
}

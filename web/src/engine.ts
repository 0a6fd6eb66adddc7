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

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Loads the studio's own wasm module in node. Emscripten 3.1.6's ES6 glue uses bare __dirname and
// require and cannot fetch its .wasm in node 20, so both are shimmed and the binary is passed in.
import fs from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
export const modulePath = path.resolve(here, '../src/generated/kinema_web.mjs');

/** The engine module at `file` (the studio's by default; the benchmarks also load the no-SIMD build). */
export async function loadKinema(file = modulePath) {
  if (!fs.existsSync(file)) {
    throw new Error(`${file} is missing: build the wasm preset first (scripts/test.sh builds it)`);
  }
  globalThis.__dirname = path.dirname(file);
  globalThis.require = createRequire(import.meta.url);
  const { default: createKinema } = await import(pathToFileURL(file).href);
  return createKinema({ wasmBinary: fs.readFileSync(file.replace(/\.mjs$/, '.wasm')) });
}

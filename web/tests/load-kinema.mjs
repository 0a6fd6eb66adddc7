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

export async function loadKinema() {
  if (!fs.existsSync(modulePath)) {
    throw new Error(`${modulePath} is missing: build the wasm preset first (scripts/test.sh builds it)`);
  }
  globalThis.__dirname = path.dirname(modulePath);
  globalThis.require = createRequire(import.meta.url);
  const { default: createKinema } = await import(pathToFileURL(modulePath).href);
  return createKinema({ wasmBinary: fs.readFileSync(modulePath.replace(/\.mjs$/, '.wasm')) });
}

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// What the node benchmarks share: their command-line options, the median timer, and the preview
// server the Chromium runs load the built studio from.
import { spawn } from 'node:child_process';
import path from 'node:path';
import { performance } from 'node:perf_hooks';
import { fileURLToPath } from 'node:url';

const webRoot = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

/** The value after `name` on the command line, or `fallback`. */
export function option(name, fallback) {
  const args = process.argv.slice(2);
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
}

export const median = (a) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];

/**
 * A timer: timer(fn, count) is the median over `runs` timings of fn(), which does `count` items,
 * after three warm-up calls (the first long calls run in V8's baseline tier), in milliseconds times
 * `scale` per item (1e6: ns per item, 1e3: us per item).
 */
export function makeTimer(runs, scale) {
  return (fn, count) => {
    for (let i = 0; i < 3; i++) fn();
    const t = [];
    for (let r = 0; r < runs; r++) {
      const t0 = performance.now();
      fn();
      t.push(((performance.now() - t0) * scale) / count);
    }
    return median(t);
  };
}

/**
 * `vite preview` of a built studio (`dist`, default web/dist) on 127.0.0.1:port, once it answers
 * for `page`; resolves to the server's process (kill() it when done). --bypass-lock lets several run
 * at once (an A/B serves two builds).
 */
export async function startPreview(port, { dist = 'dist', page = 'index.html' } = {}) {
  const server = spawn(process.execPath, ['node_modules/vite/bin/vite.js', 'preview', '--host', '127.0.0.1', '--port', String(port), '--strictPort', '--bypass-lock',
    '--outDir', path.resolve(webRoot, dist)], { cwd: webRoot, stdio: 'ignore' });
  for (let i = 0; i < 150; i++) {
    try {
      if ((await fetch(`http://127.0.0.1:${port}/${page}`)).ok) return server;
    } catch {
      // not listening yet
    }
    await new Promise((r) => setTimeout(r, 200));
  }
  server.kill();
  throw new Error(`vite preview of ${dist} did not answer on port ${port} within 30 s`);
}

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// What the node benchmarks share: their command-line options and the median timer.
import { performance } from 'node:perf_hooks';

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

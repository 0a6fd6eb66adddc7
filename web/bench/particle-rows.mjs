// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The particle benchmark's Kinema rows and their timer, shared by node (bench/particles.bench.mjs)
// and Chromium (src/bench.ts, the bench page), so both measure the same work the same way. Uses
// only the global `performance`, which node and browsers both have.

const median = (a) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];

/**
 * A timer: rate(step) is the median over `runs` calls of step(), each returning how many particles
 * it stepped, in particles per second. A second of warm-up first: wasm engines tier code up from
 * their baseline compiler in the background.
 */
export function rateTimer(runs) {
  return (step) => {
    for (const end = performance.now() + 1000; performance.now() < end; ) step();
    const t = [];
    for (let r = 0; r < runs; r++) {
      const t0 = performance.now();
      const n = step();
      t.push(n / ((performance.now() - t0) / 1e3));
    }
    return median(t);
  };
}

/** Kinema's rows: 2^20 particles under gravity, and the fountain scene at 30x and 150x. */
export function kinemaRows(k, fountainJson, rate) {
  k.benchGravitySetup(1 << 20);
  const gravity = rate(() => (k.benchGravityStep(10), 10 * (1 << 20)));
  const live = k.benchFountainSetup(fountainJson, 30);
  const fountain = rate(() => k.benchFountainStep(10));
  const liveLarge = k.benchFountainSetup(fountainJson, 150);
  const fountainLarge = rate(() => k.benchFountainStep(4));
  return { gravity, fountain, live, fountainLarge, liveLarge };
}

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The studio's fluid in one run: the dam break at the studio's size (10 648 particles, r = 2.25 mm)
// for 100 steps from the release, by each solver, natively (kinema run, 1 and 2 threads, with
// --native PATH), in wasm in this node process (the studio's SIMD module, one thread) and in
// headless Chromium on the studio's fluid page (--chromium; on one thread, ?threads=1, and on two,
// the threaded module; the time the page measures around each engine call). Prints a Markdown
// table: median ms per step, particle-steps per second, and the simulated time per wall-clock second.
//   node bench/fluid.bench.mjs [--native ../build/release/apps/kinema/kinema] [--chromium] [--steps 100]
//     [--dist DIR] (the built studio Chromium loads; default web/dist: another build beside it, A/B)
//     [--threads 1,2] (the page's thread counts)
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { loadKinema } from '../tests/load-kinema.mjs';
import { median, option, startPreview } from './timing.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const steps = Number(option('--steps', 100));
const nativePath = option('--native', '');
const chromium = process.argv.includes('--chromium');
const dist = option('--dist', 'dist');
const pageThreads = String(option('--threads', '1,2')).split(',').map(Number);
const scene = JSON.parse(fs.readFileSync(path.resolve(here, '../../scenes/fluid-dam-break.json'), 'utf8'));
const solvers = [
  ['DFSPH, conjugate gradients', { solver: 'dfsph', linearSolver: 'cg' }],
  ['DFSPH, Jacobi', { solver: 'dfsph', linearSolver: 'jacobi' }],
  ['WCSPH (Becker and Teschner)', { solver: 'becker2007' }],
];
const sceneFor = (fluid, threads) => ({ ...scene, fluid: { ...scene.fluid, particleRadius: 0.00225, capacity: 65536, threads, ...fluid } });

const rows = [];
function row(where, solver, msPerStep, particles, dtMean, extra = '') {
  rows.push(`| ${where} | ${solver} | ${particles} | ${msPerStep.toFixed(1)} | ${((particles * 1000) / msPerStep / 1e6).toFixed(3)} M | ${(dtMean / msPerStep * 1000).toFixed(3)} | ${extra} |`);
}

// wasm in node: the median step time over `steps` steps from the release.
const k = await loadKinema();
for (const [name, fluid] of solvers) {
  const w = new k.FluidWorld();
  const error = w.load(JSON.stringify(sceneFor(fluid, 1)));
  if (error) throw new Error(error);
  const t = [];
  for (let s = 0; s < steps; s++) {
    const t0 = performance.now();
    const e = w.step();
    t.push(performance.now() - t0);
    if (e) throw new Error(e);
  }
  const st = JSON.parse(w.stats());
  row('wasm (node, SIMD, 1 thread)', name, median(t), w.size(), st.time / st.steps, `${st.pressureIterations} it., error ${(st.densityError * 100).toFixed(3)}%`);
  w.delete();
}

// Natively: kinema run for as many frames as take about `steps` steps (its summary's seconds and steps).
if (nativePath) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'kinema-fluid-bench-'));
  for (const threads of [1, 2]) {
    for (const [name, fluid] of solvers) {
      const file = path.join(dir, 'scene.json');
      fs.writeFileSync(file, JSON.stringify(sceneFor(fluid, threads)));
      const frames = fluid.solver === 'becker2007' ? 2 : 7;  // ~100 steps from the release
      const out = execFileSync(nativePath, ['run', file, '--frames', String(frames), '--out', path.join(dir, 'out')], { encoding: 'utf8' });
      const summary = JSON.parse(out.trim().split('\n').pop());
      row(`native (kinema run, ${threads} thread${threads > 1 ? 's' : ''})`, name, (summary.seconds * 1000) / summary.steps, summary.particles,
        summary.simulatedSeconds / summary.steps, `${summary.meanPressureIterations.toFixed(1)} it. (mean), error ${(summary.meanDensityError * 100).toFixed(3)}%`);
    }
  }
  fs.rmSync(dir, { recursive: true, force: true });
}

// In the studio page, in headless Chromium (served by vite preview from web/dist).
if (chromium) {
  const { chromium: browser } = await import('playwright-core');
  const port = 8191;
  const server = await startPreview(port, { dist: path.resolve(dist), page: 'fluid.html' });
  try {
    const b = await browser.launch({ executablePath: '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--disable-gpu'] });
    // One thread (the single-threaded module) and two (the threaded one: the page is isolated).
    for (const threads of pageThreads) {
      const page = await b.newPage();
      await page.goto(`http://127.0.0.1:${port}/fluid.html?autoplay=0&scene=dam-break&threads=${threads}`);
      await page.waitForFunction(() => window.__studio?.ready === true, null, { timeout: 60000 });
      const got = await page.evaluate(() => window.__studio.world.threads());
      if (got !== threads) throw new Error(`the page runs on ${got} threads, not ${threads}`);
      for (const [name, fluid] of solvers) {
        const r = await page.evaluate(([f, n]) => {
          const s = window.__studio;
          s.show('dam-break');
          Object.assign(s.edit().fluid, f);
          s.restart();
          const error = s.step(n);
          const st = JSON.parse(s.world.stats());
          return { error, ms: s.stepMs(), particles: s.world.size(), dt: st.time / st.steps, it: st.pressureIterations, err: st.densityError };
        }, [fluid, steps]);
        if (r.error) throw new Error(r.error);
        row(`Chromium (the studio page, ${threads} thread${threads > 1 ? 's' : ''})`, name, r.ms, r.particles, r.dt,
          `${r.it} it., error ${(r.err * 100).toFixed(3)}%; median of the last 60 steps`);
      }
      await page.close();
    }
    await b.close();
  } finally {
    server.kill();
  }
}

console.log(`Dam break (scenes/fluid-dam-break.json at r = 2.25 mm), ${steps} steps from the release; ${os.cpus()[0].model}`);
console.log('| where | solver | particles | ms per step | particle-steps/s | simulated s per wall s | notes |');
console.log('|---|---|---|---|---|---|---|');
for (const r of rows) console.log(r);

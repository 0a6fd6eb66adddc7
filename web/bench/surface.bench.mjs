// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The fluid surfaces in wasm (docs/benchmarks.md, "Fluid surfaces"). --node: the studio's module in
// node on the native benchmark's particle columns (bench/surface_fixtures.h: 100 k and 1 M particles,
// voxel r and 2r, one thread), beside the native benchmark run in the same process tree (--native
// PATH to kinema_surface_bench). Otherwise headless Chromium on the fluid page's dam break at the studio's resolution (r = 2.25 mm, 10 648 particles), 60 frames in:
// the engine's marching-cubes mesh of the particles in wasm (world.surface, one and two threads),
// and each pass of the screen-space liquid (measured in the page with a finish() after each; these
// machines render WebGL in software, so the numbers are for relative cost only).
//
//   node bench/surface.bench.mjs [--runs 10] [--dist DIR]
//   node bench/surface.bench.mjs --node [--native ../build/release/bench/kinema_surface_bench]
import { execFileSync } from 'node:child_process';
import path from 'node:path';
import { performance } from 'node:perf_hooks';

import { loadKinema } from '../tests/load-kinema.mjs';
import { median, option, startPreview } from './timing.mjs';

const runs = Number(option('--runs', '10'));
const dist = option('--dist', 'dist');
if (process.argv.includes('--node')) {
  const kinema = await loadKinema();
  const native = option('--native', undefined);
  for (const n of [100000, 1000000]) {
    kinema.benchSurfaceSetup(n);
    for (const voxel of [10, 20]) {
      let triangles = 0;
      const times = [];
      for (let i = 0; i < 4; i++) {
        const t0 = performance.now();
        triangles = kinema.benchSurfaceMesh(voxel);
        times.push(performance.now() - t0);
      }
      times.shift();  // the first call grows the module's memory
      let nativeMs = '-';
      if (native) {
        const out = execFileSync(native, [`--benchmark_filter=^ParticleSurface/${n}/1/${voxel}/`, '--benchmark_format=json', '--benchmark_repetitions=3'], { encoding: 'utf8' });
        const rows = JSON.parse(out).benchmarks.filter((b) => b.aggregate_name === 'median');
        nativeMs = rows.length ? rows[0].real_time.toFixed(0) : '-';
      }
      console.log(`${n} particles, voxel ${voxel / 10} r, 1 thread: wasm ${median(times).toFixed(0)} ms (${triangles} triangles), native ${nativeMs} ms`);
    }
  }
  process.exit(0);
}
const { chromium } = await import('playwright-core');
const port = 8193;
const server = await startPreview(port, { dist: path.resolve(dist), page: 'fluid.html' });
try {
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--disable-gpu'] });
  for (const threads of [1, 2]) {
    const page = await browser.newPage({ viewport: { width: 1200, height: 800 } });
    await page.goto(`http://127.0.0.1:${port}/fluid.html?autoplay=0&scene=dam-break&threads=${threads}&draw=liquid`);
    await page.waitForFunction(() => window.__studio?.ready === true, null, { timeout: 60000 });
    const r = await page.evaluate((n) => {
      const s = window.__studio;
      const error = s.frames(60);
      const mesh = [], passes = [];
      let triangles = 0;
      for (let i = 0; i < n; i++) {
        const t0 = performance.now();
        triangles = s.world.surface(0, 0, 'zhu-bridson', 0);
        mesh.push(performance.now() - t0);
        passes.push(s.liquid().passMs);
      }
      return { error, particles: s.world.size(), threads: s.world.threads(), triangles, mesh, passes };
    }, runs);
    if (r.error) throw new Error(r.error);
    const pass = (k) => median(r.passes.map((p) => p[k])).toFixed(1);
    console.log(`Chromium, ${r.threads} thread${r.threads > 1 ? 's' : ''}, ${r.particles} particles: marching cubes (wasm) ${median(r.mesh).toFixed(1)} ms ` +
      `(${r.triangles} triangles); screen-space passes (ms): scene ${pass('scene')}, depth ${pass('depth')}, thickness ${pass('thickness')}, ` +
      `smoothing ${pass('smoothing')}, shading ${pass('shading')}`);
    await page.close();
  }
  await browser.close();
} finally {
  server.kill();
}

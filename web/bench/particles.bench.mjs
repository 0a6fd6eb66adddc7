// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Particle benchmarks in one run: Kinema natively (Google Benchmark, with --native PATH), Kinema in
// wasm in this node process with SIMD (the studio's module) and without (--nosimd MODULE, the
// wasm-nosimd preset's build), Kinema in headless Chromium (--chromium: the studio's bench page),
// and the peers three.quarks and Babylon.js on the same fountain (bench/particle-peers.mjs).
// Prints a Markdown table of medians in particle updates per second.
//   node bench/particles.bench.mjs [--native ../build/release/bench/kinema_particles_bench]
//        [--nosimd ../build/wasm-nosimd/web/kinema_web.mjs] [--chromium] [--runs 9]
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { loadKinema } from '../tests/load-kinema.mjs';
import { babylonFountain, quarksFountain } from './particle-peers.mjs';
import { kinemaRows as sharedRows, rateTimer } from './particle-rows.mjs';
import { option, startPreview } from './timing.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const runs = Number(option('--runs', 9));
const nativePath = option('--native', '');
const nosimdPath = option('--nosimd', path.resolve(here, '../../build/wasm-nosimd/web/kinema_web.mjs'));
const fountainJson = fs.readFileSync(path.resolve(here, '../../scenes/fountain.json'), 'utf8');

const rate = rateTimer(runs);
const kinemaRows = (k) => sharedRows(k, fountainJson, rate);

const simd = kinemaRows(await loadKinema());
let nosimd = null;
if (fs.existsSync(nosimdPath)) nosimd = kinemaRows(await loadKinema(nosimdPath));

const peers = {};
for (const [name, make] of [['three.quarks', quarksFountain], ['Babylon.js', babylonFountain]]) {
  const f = make();
  for (let i = 0; i < 150; i++) f.step();
  peers[name] = {
    rate: rate(() => {
      let n = 0;
      for (let i = 0; i < 5; i++) {
        n += f.live();
        f.step();
      }
      return n;
    }),
    live: f.live(),
  };
}

let native = null;
if (nativePath) {
  const out = execFileSync(nativePath, ['--benchmark_format=json', '--benchmark_repetitions=5', '--benchmark_report_aggregates_only=true',
    '--benchmark_filter=GravityExplicitEuler/1048576|FountainStep'], { encoding: 'utf8', maxBuffer: 1 << 24 });
  const medians = JSON.parse(out).benchmarks.filter((b) => b.aggregate_name === 'median');
  native = Object.fromEntries(medians.map((b) => [b.run_name, b.items_per_second]));
}

let chromium = null;
if (process.argv.includes('--chromium')) chromium = await runInChromium(fs.existsSync(nosimdPath) ? nosimdPath : null);

const M = (v) => (v >= 1e9 ? `${(v / 1e9).toFixed(2)} G` : `${(v / 1e6).toFixed(1)} M`);
console.log(`Particle updates per second (medians of ${runs}), ${os.cpus()[0].model}, node ${process.version}`);
console.log('');
console.log('| work | native 1 thread | native 2 threads | wasm SIMD (node) | wasm no SIMD (node) | wasm SIMD (Chromium) | wasm no SIMD (Chromium) |');
console.log('|---|---:|---:|---:|---:|---:|---:|');
const cell = (v) => (v ? M(v) : '-');
console.log(`| gravity, explicit Euler, 2^20 particles | ${cell(native?.['GravityExplicitEuler/1048576/1'])} | ${cell(native?.['GravityExplicitEuler/1048576/2'])} | ${M(simd.gravity)} | ${cell(nosimd?.gravity)} | ${cell(chromium?.simd?.gravity)} | ${cell(chromium?.nosimd?.gravity)} |`);
console.log(`| fountain at 30x (${Math.round(simd.live / 1e3)} k live) | ${cell(native?.['FountainStep/1/30'])} | ${cell(native?.['FountainStep/2/30'])} | ${M(simd.fountain)} | ${cell(nosimd?.fountain)} | ${cell(chromium?.simd?.fountain)} | ${cell(chromium?.nosimd?.fountain)} |`);
console.log(`| fountain at 150x (${Math.round(simd.liveLarge / 1e3)} k live) | ${cell(native?.['FountainStep/1/150'])} | ${cell(native?.['FountainStep/2/150'])} | ${M(simd.fountainLarge)} | ${cell(nosimd?.fountainLarge)} | ${cell(chromium?.simd?.fountainLarge)} | ${cell(chromium?.nosimd?.fountainLarge)} |`);
console.log('');
console.log('| peer in node, the same fountain at 30x | live | particles/s | Kinema wasm SIMD / peer |');
console.log('|---|---:|---:|---:|');
for (const [name, p] of Object.entries(peers)) {
  console.log(`| ${name} | ${Math.round(p.live / 1e3)} k | ${M(p.rate)} | ${(simd.fountain / p.rate).toFixed(0)}x |`);
}
if (chromium) {
  console.log('');
  console.log(`In Chromium, one step of 2^20 particles: gravity ${(1e3 * (1 << 20) / chromium.simd.gravity).toFixed(2)} ms, the full fountain at ${Math.round(chromium.simd.liveLarge / 1e3)} k live ${(1e3 * chromium.simd.liveLarge / chromium.simd.fountainLarge).toFixed(2)} ms (a 60 Hz frame is 16.7 ms).`);
}

// The same Kinema rows in headless Chromium, through the studio's bench page (vite preview of web/dist).
async function runInChromium(nosimdModule) {
  const { chromium: browserType } = await import('playwright-core');
  const webRoot = path.resolve(here, '..');
  if (!fs.existsSync(path.join(webRoot, 'dist/bench.html'))) throw new Error('web/dist/bench.html is missing: run `npx vite build` first');
  if (nosimdModule) {
    fs.mkdirSync(path.join(webRoot, 'dist/nosimd'), { recursive: true });
    for (const ext of ['.mjs', '.wasm']) fs.copyFileSync(nosimdModule.replace(/\.mjs$/, ext), path.join(webRoot, `dist/nosimd/kinema_web${ext}`));
  }
  const port = 8197;
  const server = await startPreview(port, { page: 'bench.html' });
  try {
    const browser = await browserType.launch({ executablePath: '/usr/bin/chromium', args: ['--headless', '--no-sandbox', '--disable-gpu'] });
    const page = await browser.newPage();
    const result = {};
    for (const variant of nosimdModule ? ['simd', 'nosimd'] : ['simd']) {
      await page.goto(`http://127.0.0.1:${port}/bench.html?runs=${runs}&module=${variant}`);
      await page.waitForFunction(() => window.__bench?.done === true, null, { timeout: 300000 });
      result[variant] = await page.evaluate(() => window.__bench.result);
    }
    await browser.close();
    return result;
  } finally {
    server.kill();
  }
}

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// A/B of studio builds on the fluid page: each DIR (a built web/dist, copied aside) served by vite
// preview, its page opened afresh each round (an open page renders and steals the CPU), the dam break
// run 100 steps by DFSPH with conjugate gradients, the page's median ms per step of the last 60.
// Rounds alternate the builds, so a noisy machine slows both alike; prints each round and the median.
//   THREADS=2 ROUNDS=7 node bench/fluid-ab.bench.mjs DIR_A DIR_B [...]
import path from 'node:path';

import { chromium } from 'playwright-core';

import { median, startPreview } from './timing.mjs';

const dists = process.argv.slice(2);
const threads = Number(process.env.THREADS ?? 2);
const rounds = Number(process.env.ROUNDS ?? 6);
const servers = [];
for (let k = 0; k < dists.length; k++) servers.push(await startPreview(8200 + k, { dist: path.resolve(dists[k]), page: 'fluid.html' }));
const b = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--disable-gpu'] });
const res = dists.map(() => []);
for (let r = 0; r < rounds; r++) {
  for (let k = 0; k < dists.length; k++) {
    const page = await b.newPage();
    await page.goto(`http://127.0.0.1:${8200 + k}/fluid.html?autoplay=0&scene=dam-break&threads=${threads}`);
    await page.waitForFunction(() => window.__studio?.ready === true, null, { timeout: 60000 });
    const ms = await page.evaluate(() => {
      const s = window.__studio;
      s.show('dam-break');
      Object.assign(s.edit().fluid, { solver: 'dfsph', linearSolver: 'cg' });
      s.restart();
      s.step(100);
      return [s.stepMs(), s.world.threads()];
    });
    res[k].push(ms);
    await page.close();
  }
}
for (let k = 0; k < dists.length; k++) console.log(dists[k], 'threads', res[k][0][1], 'per round:', res[k].map((x) => x[0].toFixed(1)).join(' '), '| median', median(res[k].map((x) => x[0])).toFixed(1));
await b.close();
servers.forEach((s) => s.kill());

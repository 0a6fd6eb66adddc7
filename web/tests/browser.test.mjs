// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The studio in headless Chromium (Debian's, driven by playwright-core), served by `vite preview`
// from the production build on 127.0.0.1. Every page must load with a clean console; the curve
// editor must redraw when a control point is dragged.
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { chromium } from 'playwright-core';

const here = path.dirname(fileURLToPath(import.meta.url));
const webRoot = path.resolve(here, '..');
const port = Number(process.env.KINEMA_TEST_PORT ?? 8181);
const base = `http://127.0.0.1:${port}`;
const shots = process.env.KINEMA_SCREENSHOTS ?? path.resolve(webRoot, '../build/screenshots');

let server;
let context;

// Messages of the software renderer that are not errors of ours.
const benign = [/GPU stall due to ReadPixels/, /Automatic fallback to software WebGL/];

async function waitForServer(url, ms) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    try {
      const r = await fetch(url);
      if (r.ok) return;
    } catch {
      // not up yet
    }
    await new Promise((r) => setTimeout(r, 200));
  }
  throw new Error(`the preview server did not answer at ${url} within ${ms} ms`);
}

before(async () => {
  assert.ok(fs.existsSync(path.join(webRoot, 'dist/index.html')), 'web/dist is missing: run `npm run build` first');
  server = spawn(process.execPath, ['node_modules/vite/bin/vite.js', 'preview', '--host', '127.0.0.1', '--port', String(port), '--strictPort'], {
    cwd: webRoot,
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  server.stderr.on('data', (d) => process.stderr.write(d));
  await waitForServer(`${base}/index.html`, 20000);
  context = await chromium.launchPersistentContext(fs.mkdtempSync(path.join(os.tmpdir(), 'kinema-chromium-')), {
    executablePath: '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1200, height: 800 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  fs.mkdirSync(shots, { recursive: true });
});

after(async () => {
  await context?.close();
  server?.kill();
});

async function open(url) {
  const page = await context.newPage();
  const problems = [];
  page.on('console', (m) => {
    if ((m.type() === 'error' || m.type() === 'warning') && !benign.some((b) => b.test(m.text()))) problems.push(`${m.type()}: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()}`));
  page.on('request', (r) => {
    if (!r.url().startsWith(base) && !r.url().startsWith('data:')) problems.push(`request to another origin: ${r.url()}`);
  });
  await page.goto(`${base}/${url}`);
  await page.waitForFunction(() => window.__studio?.ready === true, null, { timeout: 30000 });
  return { page, problems };
}

test('the home page lists every studio page and shows frame and engine time', async () => {
  const { page, problems } = await open('index.html');
  const links = await page.$$eval('#pages a', (as) => as.map((a) => a.getAttribute('href')));
  // Served cross-origin isolated, so that the engine time per frame has microsecond resolution.
  assert.equal(await page.evaluate(() => window.crossOriginIsolated), true);
  assert.ok(links.includes('curves.html'), `the home page lists ${links}`);
  await page.waitForFunction(() => /frame [0-9.]+ ms .* engine [0-9.]+ ms/.test(document.getElementById('hud')?.textContent ?? ''), null, { timeout: 20000 });
  await page.screenshot({ path: path.join(shots, 'home.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('the curve editor redraws the curve when a control point is dragged', async () => {
  const { page, problems } = await open('curves.html?autoplay=0');
  const before = await page.evaluate(() => ({ samples: window.__studio.curveSamples(), redraws: window.__studio.redraws }));
  const from = await page.evaluate(() => window.__studio.handleScreen(1));
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(from.x + 40, from.y + 60, { steps: 5 });
  await page.mouse.up();
  const afterDrag = await page.evaluate(() => ({ samples: window.__studio.curveSamples(), redraws: window.__studio.redraws }));
  assert.ok(afterDrag.redraws > before.redraws, 'the drag redrew the curve');
  const moved = afterDrag.samples.reduce((m, v, i) => Math.max(m, Math.abs(v - before.samples[i])), 0);
  assert.ok(moved > 0.1, `the curve moved by ${moved}`);
  // The first sample is the first control point, which did not move: c(0) = p0.
  assert.equal(afterDrag.samples[0], before.samples[0]);
  await page.screenshot({ path: path.join(shots, 'curves-bezier.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('every curve type draws, with its joints listed', async () => {
  const { page, problems } = await open('curves.html?autoplay=0');
  for (const type of ['bezier', 'bezier-spline', 'hermite', 'catmull-rom', 'bspline']) {
    const r = await page.evaluate((t) => {
      window.__studio.setType(t);
      return { error: window.__studio.error, samples: window.__studio.curveSamples(), joints: window.__studio.jointCount(),
        rows: document.querySelectorAll('#joints tr.joint').length };
    }, type);
    assert.equal(r.error, '', `${type} builds`);
    assert.ok(r.samples.every(Number.isFinite), `${type} samples are finite`);
    assert.equal(r.rows, r.joints, `${type}: one table row per joint`);
    if (type !== 'bezier') assert.ok(r.joints > 0, `${type} has joints`);
    await page.waitForTimeout(100);
    await page.screenshot({ path: path.join(shots, `curves-${type}.png`) });
  }
  assert.deepEqual(problems, []);
  await page.close();
});

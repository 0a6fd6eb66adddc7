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
    if (!r.url().startsWith(base) && !r.url().startsWith(`blob:${base}`) && !r.url().startsWith('data:')) problems.push(`request to another origin: ${r.url()}`);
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

test('the animation page animates its object, and an edited key changes the curve and the object', async () => {
  const { page, problems } = await open('animation.html?autoplay=0&clip=lecture');
  // The lecture's ball at t = 0.6 with linear keys: (2.6, 1.6) (the lecture prints 2.4 for y, an
  // arithmetic slip; see docs/curves.md).
  const before = await page.evaluate(() => ({ ball: window.__studio.objectState('ball'), curve: window.__studio.curve(0, 1) }));
  assert.ok(Math.abs(before.ball.position[0] - 2.6) < 1e-6 && Math.abs(before.ball.position[1] - 1.6) < 1e-6,
    `the ball is at ${before.ball.position}`);
  // Drag the second key's y (track 0, key 1, component 1) up in the graph editor.
  const [x, y] = await page.evaluate(() => window.__studio.keyPixel(0, 1, 1));
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.move(x, y - 50, { steps: 5 });
  await page.mouse.up();
  await page.waitForTimeout(100);
  const after = await page.evaluate(() => ({ ball: window.__studio.objectState('ball'), curve: window.__studio.curve(0, 1),
    key: Array.from(window.__studio.clip.keys(0)) }));
  assert.ok(after.key[5] > 0.2, `the key's y went up to ${after.key[5]}`);
  assert.ok(Math.abs(after.key[0 + 4] - 1) < 0.02, `the key stayed near t = 1 (${after.key[4]})`);
  const moved = after.curve.reduce((m, v, i) => Math.max(m, Math.abs(v - before.curve[i])), 0);
  assert.ok(moved > 0.2, `the curve moved by ${moved}`);
  assert.ok(after.ball.position[1] > before.ball.position[1] + 0.1, `the ball rose from ${before.ball.position[1]} to ${after.ball.position[1]}`);
  // The segment's interpolation through the side panel: linear -> bezier changes the curve.
  await page.evaluate(() => { window.__studio.state.key = 0; });
  const control = (name) => page.locator('.lil-controller').filter({ has: page.locator('.lil-name', { hasText: new RegExp(`^${name}$`) }) }).locator('select');
  await control('to next key').selectOption('bezier');
  await control('easing').selectOption('quadInOut');
  const curved = await page.evaluate(() => ({ interp: window.__studio.clip.keyInterpolation(0, 0), ease: window.__studio.clip.keyEasing(0, 0),
    curve: window.__studio.curve(0, 1) }));
  assert.equal(curved.interp, 'bezier');
  assert.equal(curved.ease, 'quadInOut');
  assert.ok(curved.curve.some((v, i) => Math.abs(v - after.curve[i]) > 1e-3), 'the curve changed with the interpolation');
  await page.screenshot({ path: path.join(shots, 'animation-lecture.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('the bouncing ball animates position, rotation, scale, colour and alpha together', async () => {
  const { page, problems } = await open('animation.html?autoplay=0');
  const at = async (t) => page.evaluate((time) => {
    window.__studio.state.time = time;
    return new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => resolve(window.__studio.objectState('ball')))));
  }, t);
  const a = await at(0.3);
  const b = await at(1.0);
  for (const key of ['position', 'quaternion', 'scale', 'color']) {
    assert.ok(a[key].some((v, i) => Math.abs(v - b[key][i]) > 1e-3), `${key} changes between 0.3 s and 1 s`);
  }
  assert.ok(Math.abs(a.opacity - b.opacity) > 1e-3, 'alpha changes');
  await page.screenshot({ path: path.join(shots, 'animation-bouncing-ball.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('a glTF file opened by the file picker plays as three.js samples it', async () => {
  const dir = path.resolve(webRoot, '../../shared/data/gltf/AnimatedCube');
  assert.ok(fs.existsSync(dir), `${dir} is missing: these tests need ../shared/data beside the checkout`);
  const { page, problems } = await open('animation.html?autoplay=0');
  await page.setInputFiles('#open-gltf', [path.join(dir, 'AnimatedCube.gltf'), path.join(dir, 'AnimatedCube.bin')]);
  await page.waitForFunction(() => window.__studio.gltfNodeCount() > 0, null, { timeout: 20000 });
  const ref = JSON.parse(fs.readFileSync(path.join(dir, 'reference_samples.json'), 'utf8'));
  for (const i of [3, 7, 12]) {
    const t = ref.times[i];
    const q = await page.evaluate((time) => {
      window.__studio.state.playing = false;
      window.__studio.state.time = time;
      return new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => resolve(window.__studio.objectState('AnimatedCube').quaternion))));
    }, t);
    const expected = ref.nodes[0].samples[i].rotation;
    const sign = q.reduce((s, v, c) => s + v * expected[c], 0) < 0 ? -1 : 1;
    q.forEach((v, c) => assert.ok(Math.abs(sign * v - expected[c]) < 1e-5, `rotation[${c}] at ${t}: ${v} vs ${expected[c]}`));
  }
  assert.match(await page.textContent('#error'), /not given \(textures\?\)/);  // the sample ships without its texture
  await page.screenshot({ path: path.join(shots, 'animation-gltf.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('CSS easing and steps() agree with Chromium\'s own CSS animations', async () => {
  const { page, problems } = await open('animation.html?autoplay=0');
  const worst = await page.evaluate(() => {
    const k = window.__studio.engine;
    const el = document.createElement('div');
    document.body.appendChild(el);
    let worstDiff = 0;
    const cases = [['ease', (x) => k.ease('cssEase', x)], ['ease-in', (x) => k.ease('cssEaseIn', x)], ['ease-out', (x) => k.ease('cssEaseOut', x)],
      ['ease-in-out', (x) => k.ease('cssEaseInOut', x)], ['steps(4, jump-start)', (x) => k.cssSteps(x, 4, 0)],
      ['steps(4, jump-end)', (x) => k.cssSteps(x, 4, 1)], ['steps(5, jump-none)', (x) => k.cssSteps(x, 5, 2)],
      ['steps(3, jump-both)', (x) => k.cssSteps(x, 3, 3)]];
    for (const [easing, mine] of cases) {
      const anim = el.animate([{ opacity: 0 }, { opacity: 1 }], { duration: 1000, easing, fill: 'both' });
      anim.pause();
      for (let i = 1; i < 40; i++) {
        const x = i / 40 + 0.0031;  // off the step boundaries
        anim.currentTime = x * 1000;
        const theirs = Number(getComputedStyle(el).opacity);
        worstDiff = Math.max(worstDiff, Math.abs(theirs - mine(x)));
      }
      anim.cancel();
    }
    return worstDiff;
  });
  assert.ok(worst < 1e-4, `Kinema's CSS easing differs from Chromium's by ${worst}`);
  assert.deepEqual(problems, []);
  await page.close();
});

// Counts pixels of the 3D view that are 'blue' (water) or 'bright' (anything drawn over the background).
async function countPixels(page, kind) {
  return page.evaluate((k) => {
    const c = document.querySelector('#view canvas');
    const g = document.createElement('canvas');
    g.width = c.width;
    g.height = c.height;
    const ctx = g.getContext('2d');
    ctx.drawImage(c, 0, 0);
    const d = ctx.getImageData(0, 0, g.width, g.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (k === 'blue' ? d[i + 2] > 120 && d[i + 2] > d[i] + 40 : d[i] + d[i + 1] + d[i + 2] > 200) n++;
    }
    return n;
  }, kind);
}

test('the particle page simulates the fountain and draws every live particle', async () => {
  const { page, problems } = await open('particles.html?autoplay=0');
  const r = await page.evaluate(() => {
    const error = window.__studio.step(90);
    return { error, count: window.__studio.particleCount() };
  });
  assert.equal(r.error, '');
  // 3000 per second for 1.5 s, none expired yet (lifetimes 2.2 +- 0.4 s).
  assert.ok(Math.abs(r.count - 4500) <= 2, `${r.count} particles after 1.5 s`);
  await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
  assert.equal(await page.evaluate(() => window.__studio.drawCount()), r.count, 'every live particle is drawn');
  // The jet rises: the highest particles are well above the emitter.
  const top = await page.evaluate(() => Math.max(...window.__studio.world.column('position_y').slice(0, window.__studio.particleCount())));
  assert.ok(top > 2, `the fountain reaches ${top} m`);
  // Something was drawn: the canvas is not all background.
  const lit = await countPixels(page, 'blue');
  assert.ok(lit > 500, `${lit} blue pixels`);
  await page.screenshot({ path: path.join(shots, 'particles-fountain.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('the fire scene colours and grows its particles over their lives', async () => {
  const { page, problems } = await open('particles.html?autoplay=0&scene=fire');
  const r = await page.evaluate(() => {
    const error = window.__studio.step(60);
    const w = window.__studio.world;
    const n = w.size();
    const age = w.column('age').slice(0, n), life = w.column('lifetime').slice(0, n), g = w.column('color_g').slice(0, n);
    // Young particles are yellow-white (green high), old ones dark red to grey (green low).
    let young = 0, old = 0, ny = 0, no = 0;
    for (let i = 0; i < n; i++) {
      const u = age[i] / life[i];
      if (u < 0.1) { young += g[i]; ny++; } else if (u > 0.6 && u < 0.8) { old += g[i]; no++; }
    }
    return { error, n, young: young / ny, old: old / no };
  });
  assert.equal(r.error, '');
  assert.ok(r.n > 3000, `${r.n} particles`);
  assert.ok(r.young > 0.5 && r.old < 0.2, `green falls over life: ${r.young} young, ${r.old} old`);
  await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
  await page.screenshot({ path: path.join(shots, 'particles-fire.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('every particle scene runs for 100 frames and draws its particles with a clean console', async () => {
  const { page, problems } = await open('particles.html?autoplay=0');
  for (const name of ['fountain', 'fire', 'smoke', 'fireworks', 'snow', 'rope', 'cloth']) {
    const r = await page.evaluate((n) => {
      window.__studio.show(n);
      const error = window.__studio.step(100);
      window.__studio.render();
      return { error, count: window.__studio.particleCount(), drawn: window.__studio.drawCount() };
    }, name);
    assert.equal(r.error, '', name);
    assert.ok(r.count > 0, `${name}: ${r.count} particles`);
    assert.equal(r.drawn, r.count, `${name}: every live particle is drawn`);
    const lit = await countPixels(page, 'bright');
    assert.ok(lit > 100, `${name}: ${lit} bright pixels`);
    await page.screenshot({ path: path.join(shots, `particles-${name}.png`) });
  }
  assert.deepEqual(problems, []);
  await page.close();
});

test('fireworks burst into sparks where their rockets die (sub-emitters)', async () => {
  const { page, problems } = await open('particles.html?autoplay=0&scene=fireworks');
  const r = await page.evaluate(() => {
    const error = window.__studio.step(100);  // the first rocket lives 1.05 to 1.45 s
    const w = window.__studio.world;
    const n = w.size();
    const emitter = w.column('emitter').slice(0, n);
    const y = w.column('position_y').slice(0, n);
    const sparks = [0, 0, 0, 0];
    let high = 0;
    for (let i = 0; i < n; i++) {
      sparks[emitter[i]]++;
      if (emitter[i] > 0 && y[i] > 8) high++;
    }
    return { error, sparks, high };
  });
  assert.equal(r.error, '');
  assert.ok(r.sparks[1] + r.sparks[2] + r.sparks[3] >= 400, `sparks ${r.sparks}`);
  assert.ok(r.high > 100, `${r.high} sparks high in the sky, where the rocket died`);
  assert.deepEqual(problems, []);
  await page.close();
});

test('snow sticks to the ground and the box, drawn sorted back to front', async () => {
  const { page, problems } = await open('particles.html?autoplay=0&scene=snow');
  const r = await page.evaluate(() => {
    const error = window.__studio.step(420);
    window.__studio.render();
    const w = window.__studio.world;
    const n = w.size();
    const x = w.column('position_x'), y = w.column('position_y'), vy = w.column('velocity_y');
    let ground = 0, box = 0;
    for (let i = 0; i < n; i++) {
      if (y[i] < 0.001 && vy[i] === 0) ground++;
      if (Math.abs(y[i] - 0.8) < 0.001 && Math.abs(x[i] - 0.5) < 0.9 && vy[i] === 0) box++;
    }
    return { error, ground, box, sorted: window.__studio.sorted() };
  });
  assert.equal(r.error, '');
  assert.ok(r.ground > 100, `${r.ground} flakes on the ground`);
  assert.ok(r.box > 5, `${r.box} flakes on the box`);
  assert.ok(r.sorted, 'alpha-blended sprites are sorted');
  assert.deepEqual(problems, []);
  await page.close();
});

test('the rope and the cloth draw their springs, and a pinned point follows the mouse', async () => {
  const { page, problems } = await open('particles.html?autoplay=0&scene=rope');
  assert.equal(await page.evaluate(() => window.__studio.springLines()), 40 + 39, 'structural and bend springs');
  await page.evaluate(() => window.__studio.step(30));
  await page.evaluate(() => window.__studio.render());
  const before = await page.evaluate(() => [window.__studio.world.column('position_x')[0], window.__studio.world.column('position_y')[0]]);
  assert.deepEqual(before.map((v) => Math.round(v * 1000) / 1000), [-1.6, 2.6], 'the pinned end has not moved');
  const [sx, sy] = await page.evaluate(() => window.__studio.screenOf(0));
  await page.mouse.move(sx, sy);
  await page.mouse.down();
  await page.mouse.move(sx + 60, sy + 40, { steps: 4 });
  await page.mouse.up();
  const after = await page.evaluate(() => [window.__studio.world.column('position_x')[0], window.__studio.world.column('position_y')[0]]);
  assert.ok(after[0] > before[0] + 0.2 && after[1] < before[1] - 0.1, `dragged to ${after}`);
  await page.evaluate(() => window.__studio.show('cloth'));
  // 24 x 24: structural 2 x 24 x 23, shear 2 x 23 x 23, bend 2 x 24 x 22.
  assert.equal(await page.evaluate(() => window.__studio.springLines()), 1104 + 1058 + 1056);
  // Instanced spheres instead of sprites: one instance per particle, drawn.
  const spheres = await page.evaluate(() => {
    window.__studio.state.shape = 'spheres';
    window.__studio.step(10);
    window.__studio.render();
    return window.__studio.drawCount();
  });
  assert.equal(spheres, 576);
  assert.ok((await countPixels(page, 'bright')) > 1000, 'the spheres are drawn');
  assert.deepEqual(problems, []);
  await page.close();
});

test('smoke steps through its sprite sheet over each puff\'s life', async () => {
  const { page, problems } = await open('particles.html?autoplay=0&scene=smoke');
  const r = await page.evaluate(() => {
    const error = window.__studio.step(180);
    const w = window.__studio.world;
    const n = w.size();
    const frame = w.column('frame'), age = w.column('age'), life = w.column('lifetime');
    let wrong = 0;
    const seen = new Set();
    for (let i = 0; i < n; i++) {
      seen.add(frame[i]);
      if (frame[i] !== Math.floor(Math.min(age[i] / life[i], 1) * 16) % 16) wrong++;
    }
    return { error, n, frames: seen.size, wrong };
  });
  assert.equal(r.error, '');
  assert.ok(r.frames >= 10, `${r.frames} different frames in use`);
  assert.ok(r.wrong <= r.n / 100, `${r.wrong} of ${r.n} particles off their frame (age fractions on a frame edge may round either way)`);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the integrators page shows the lecture\'s steps and each integrator\'s order', async () => {
  const { page, problems } = await open('integrators.html');
  const cells = await page.evaluate(() =>
    [1, 2, 3].map((k) => document.querySelector(`td[data-integrator="explicitEuler"][data-step="${k}"]`).textContent));
  assert.deepEqual(cells, ['(0.1, 0.2)', '(0.2, -0.6)', '(0.3, -2.4)']);
  const orders = await page.evaluate(() => {
    window.__studio.state.drag = 0.3;
    window.__studio.recompute();
    return ['explicitEuler', 'semiImplicitEuler', 'velocityVerlet', 'rk4'].map((n) => window.__studio.order(n));
  });
  assert.ok(Math.abs(orders[0] - 1) < 0.15 && Math.abs(orders[1] - 1) < 0.15, `Euler orders ${orders}`);
  assert.ok(Math.abs(orders[2] - 2) < 0.2, `Verlet order ${orders[2]}`);
  assert.ok(orders[3] > 3.5, `RK4 order ${orders[3]}`);
  await page.screenshot({ path: path.join(shots, 'integrators.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

// The fluid page's particles as plain arrays (positions and speeds of the live ones).
function fluidState() {
  const w = window.__studio.world;
  const n = w.size();
  const c = (name) => Array.from(w.column(name).slice(0, n));
  const [x, y, z, vx, vy, vz] = ['position_x', 'position_y', 'position_z', 'velocity_x', 'velocity_y', 'velocity_z'].map(c);
  return { n, x, y, z, speed: vx.map((v, i) => Math.hypot(v, vy[i], vz[i])), radius: w.radius() };
}

test('the fluid page runs a dam break until the water settles level inside its tank', async () => {
  const { page, problems } = await open('fluid.html?autoplay=0&scene=dam-break&radius=0.005');
  // Water's own viscosity (1e-6 m^2/s) and free-slip walls damp a sloshing tank over minutes at
  // this resolution; the test thickens it to 1e-3 m^2/s (a light oil) against no-slip walls, so
  // that five seconds settle it (a seiche in a layer H deep decays in about H^2 / nu = 1 s).
  const r = await page.evaluate(`(() => {
    const fluidState = ${fluidState.toString()};
    window.__studio.edit().fluid.viscosity = 0.001;
    window.__studio.edit().boundaries[0].viscosity = 0.001;
    window.__studio.restart();
    const error = window.__studio.frames(300);
    return { error, box: window.__studio.container(), ...fluidState() };
  })()`);
  assert.equal(r.error, '');
  // The shipped column, 0.1 x 0.2 x 0.05 m on a lattice of 2r = 1 cm: 10 x 20 x 5 particles.
  assert.equal(r.n, 1000);
  const [lo, hi] = r.box;
  const outside = r.x.filter((x, i) => x < lo[0] || x > hi[0] || r.y[i] < lo[1] || r.y[i] > hi[1] || r.z[i] < lo[2] || r.z[i] > hi[2]).length;
  assert.equal(outside, 0, 'no particle left the tank');
  // Five seconds on, the water lies still and level: the column's volume (0.1 x 0.2 m in section)
  // spread over the 0.6 m tank stands 0.2 / 6 = 33 mm deep, so the particles' mean height is half
  // of that, and none is higher than that depth and a particle or two.
  const mean = r.speed.reduce((a, b) => a + b, 0) / r.n;
  const meanY = r.y.reduce((a, b) => a + b, 0) / r.n;
  const top = Math.max(...r.y);
  const depth = 0.2 / 6;
  assert.ok(mean < 0.01, `mean speed ${mean} m/s after 5 s`);
  assert.ok(Math.abs(meanY - depth / 2) < 0.1 * depth, `mean height ${meanY} m against ${depth / 2} m`);
  assert.ok(top < depth + 4 * r.radius, `the highest particle at ${top} m (depth ${depth} m)`);
  await page.evaluate(() => window.__studio.render());
  await page.screenshot({ path: path.join(shots, 'fluid-dam-break.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('the fluid page draws the water as its surface mesh: closed, around the particles, inside the tank', async () => {
  const { page, problems } = await open('fluid.html?autoplay=0&scene=dam-break&radius=0.005&draw=surface');
  const r = await page.evaluate(`(() => {
    const fluidState = ${fluidState.toString()};
    const error = window.__studio.frames(20);
    window.__studio.render();
    return { error, box: window.__studio.container(), surface: window.__studio.surface(), ...fluidState() };
  })()`);
  assert.equal(r.error, '');
  const { triangles, indices, positions, visible } = r.surface;
  assert.equal(visible, true);
  assert.ok(triangles > 500, `${triangles} triangles`);
  // Closed and consistently wound: every edge is used once each way.
  const edges = new Map();
  for (let t = 0; t < triangles; t++) {
    for (let k = 0; k < 3; k++) {
      const a = indices[3 * t + k], b = indices[3 * t + ((k + 1) % 3)];
      edges.set(`${a} ${b}`, (edges.get(`${a} ${b}`) ?? 0) + 1);
    }
  }
  let unmatched = 0;
  for (const [key, count] of edges) {
    const [a, b] = key.split(' ');
    if (count !== 1 || edges.get(`${b} ${a}`) !== 1) unmatched++;
  }
  assert.equal(unmatched, 0, 'edges not shared by exactly two triangles running opposite ways');
  // Around the particles: every vertex within a kernel radius (4r) of the fluid's bounding box, and
  // inside the tank but for a particle's radius.
  const lo = [Math.min(...r.x), Math.min(...r.y), Math.min(...r.z)], hi = [Math.max(...r.x), Math.max(...r.y), Math.max(...r.z)];
  const used = new Set(indices);
  let far = 0, out = 0;
  for (const v of used) {
    for (let c = 0; c < 3; c++) {
      const p = positions[3 * v + c];
      if (p < lo[c] - 4 * r.radius || p > hi[c] + 4 * r.radius) far++;
      if (p < r.box[0][c] - 2 * r.radius || p > r.box[1][c] + 2 * r.radius) out++;
    }
  }
  assert.equal(far, 0, 'surface vertices far from the particles');
  assert.equal(out, 0, 'surface vertices outside the tank');
  await page.screenshot({ path: path.join(shots, 'fluid-surface.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('the fluid page draws the water as a screen-space liquid that covers every particle, as its golden image', async () => {
  const { page, problems } = await open('fluid.html?autoplay=0&scene=dam-break&radius=0.005&draw=liquid');
  const r = await page.evaluate(() => {
    const error = window.__studio.frames(20);
    return { error, ...window.__studio.liquid(), image: window.__studio.canvasImage(48, 32) };
  });
  await page.screenshot({ path: path.join(shots, 'fluid-liquid.png') });
  assert.equal(r.error, '');
  assert.equal(r.particles, 1000);
  // Each particle's centre and half its radius around it are liquid after the depth smoothing: no
  // holes where the particles are.
  assert.equal(r.covered, r.particles, `${r.particles - r.covered} particles not covered: ${JSON.stringify(r.uncovered)}`);
  for (const [pass, ms] of Object.entries(r.passMs)) assert.ok(Number.isFinite(ms) && ms >= 0, `${pass}: ${ms} ms`);
  // The drawn canvas, averaged over 48 x 32 cells, against the golden one (UPDATE_GOLDEN=1 rewrites
  // it; look at build/screenshots/fluid-liquid.png before committing a new one).
  const golden = path.join(here, 'golden/fluid-liquid.json');
  if (process.env.UPDATE_GOLDEN) fs.writeFileSync(golden, JSON.stringify(r.image) + '\n');
  const want = JSON.parse(fs.readFileSync(golden, 'utf8'));
  assert.equal(r.image.length, want.length);
  let sum = 0, worst = 0;
  for (let i = 0; i < want.length; i++) {
    const d = Math.abs(r.image[i] - want[i]);
    sum += d;
    worst = Math.max(worst, d);
  }
  // (Drawn twice the same here: 0 and 0. The water's blue halved gives a mean of 0.32 and a worst cell
  // of 41: the liquid covers a band of the canvas, so the mean is diluted and the worst cell decides.)
  assert.ok(sum / want.length < 0.1, `mean difference ${(sum / want.length).toFixed(2)} of 255 from the golden image`);
  assert.ok(worst < 12, `largest cell difference ${worst} of 255 from the golden image`);
  // The reflection is the environment map's: the sky gradient instead changes the drawn liquid.
  const sky = await page.evaluate(() => {
    window.__studio.liquidLook.reflection = 'sky';
    window.__studio.liquid();
    return window.__studio.canvasImage(48, 32);
  });
  let changed = 0;
  for (let i = 0; i < want.length; i++) changed += Math.abs(sky[i] - r.image[i]) >= 1 ? 1 : 0;
  assert.ok(changed > 10, `${changed} cells changed with the sky's reflection instead of the room's`);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the fluid page steps on two threads in the threaded module, to the bits of one thread', async () => {
  // The page is cross-origin isolated (vite.config.ts), so ?threads=2 loads public/mt/'s module;
  // ?threads=1 the single-threaded engine. The engine's threads split every pass by particle and
  // add per-particle sums in the same order, so both must give the same positions bit for bit.
  const run = async (threads) => {
    const { page, problems } = await open(`fluid.html?autoplay=0&scene=dam-break&radius=0.006&threads=${threads}`);
    const r = await page.evaluate(`(() => {
      const fluidState = ${fluidState.toString()};
      const error = window.__studio.step(60);
      return { error, threads: window.__studio.world.threads(), isolated: crossOriginIsolated, ...fluidState() };
    })()`);
    const drawn = await page.evaluate(() => { window.__studio.render(); return window.__studio.drawnMatchesWorld(); });
    assert.deepEqual(problems, []);
    await page.close();
    return { ...r, drawn };
  };
  const [one, two] = [await run(1), await run(2)];
  assert.equal(two.isolated, true);
  assert.equal(one.threads, 1);
  assert.equal(two.threads, 2, 'the engine runs on two threads (the threaded module loaded)');
  assert.equal(one.error, '');
  assert.equal(two.error, '');
  assert.ok(two.n > 500, `${two.n} particles`);
  assert.equal(two.n, one.n);
  assert.equal(two.drawn, true, 'the spheres drawn from the shared memory are the fluid\'s particles');
  const moved = two.speed.filter((v) => v > 0.05).length;
  assert.ok(moved > two.n / 10, `the column collapses (${moved} particles faster than 5 cm/s)`);
  for (const k of ['x', 'y', 'z']) {
    const differ = two[k].findIndex((v, i) => !Object.is(v, one[k][i]));
    assert.equal(differ, -1, `${k} of particle ${differ}: ${two[k][differ]} on two threads, ${one[k][differ]} on one`);
  }
});

test('every fluid scene runs with each solver, kernel and neighbour structure and draws every particle', async () => {
  const { page, problems } = await open('fluid.html?autoplay=0&radius=0.006');
  for (const name of ['dam-break', 'double-dam-break', 'drop-into-pool', 'pour-over-obstacle']) {
    const r = await page.evaluate((n) => {
      window.__studio.show(n);
      const error = window.__studio.frames(20);
      window.__studio.render();
      return { error, count: window.__studio.world.size(), drawn: window.__studio.drawCount(), same: window.__studio.drawnMatchesWorld() };
    }, name);
    assert.equal(r.error, '', name);
    assert.ok(r.count > 100, `${name}: ${r.count} particles`);
    assert.equal(r.drawn, r.count, `${name}: every particle is drawn`);
    // Drawn where they are: the fluid's sort moves its columns' buffers, and stale views once drew
    // other columns as positions (a scatter far outside the tank).
    assert.equal(r.same, true, `${name}: the spheres are the fluid's particles`);
    const lit = await countPixels(page, 'bright');
    assert.ok(lit > 500, `${name}: ${lit} bright pixels`);
    await page.screenshot({ path: path.join(shots, `fluid-${name}.png`) });
  }
  // The panel's choices all run: the page restarts the scene from the edited JSON.
  for (const [key, values] of [['solver', ['becker2007', 'mueller2003', 'dfsph']], ['linearSolver', ['jacobi', 'cg']], ['kernel', ['wendland', 'mueller2003', 'cubic']], ['neighbourSearch', ['kdtree', 'octree', 'grid']]]) {
    for (const v of values) {
      const r = await page.evaluate(([k, value]) => {
        const s = window.__studio;
        s.show('dam-break');
        s.edit().fluid[k] = value;
        s.restart();
        return { error: s.frames(10), loaded: document.getElementById('error').textContent, count: s.world.size() };
      }, [key, v]);
      assert.equal(r.loaded, '', `${key} ${v}`);
      assert.equal(r.error, '', `${key} ${v}`);
      assert.ok(r.count > 100, `${key} ${v}: ${r.count} particles`);
    }
  }
  assert.deepEqual(problems, []);
  await page.close();
});

test('the droplet beads up with the panel\'s surface tension, spreads into a puddle without it and pulls round without gravity', async () => {
  const { page, problems } = await open('fluid.html?autoplay=0&scene=droplet');
  const shapes = [];
  for (const [gamma, gravity] of [[5, -9.81], [0, -9.81], [5, 0]]) {
    const r = await page.evaluate(`(() => {
      const fluidState = ${fluidState.toString()};
      window.__studio.edit().fluid.surfaceTension = ${gamma};
      window.__studio.edit().fluid.gravity = [0, ${gravity}, 0];
      window.__studio.restart();
      let error = '';
      while (!error && window.__studio.world.time() < 0.3) error = window.__studio.step(10);
      return { error, t: window.__studio.world.time(), ...fluidState() };
    })()`);
    assert.equal(r.error, '');
    assert.equal(r.n, 1728);  // the scene's 24 mm cube on a 2 mm lattice
    const width = Math.max(...r.x) - Math.min(...r.x);
    const height = Math.max(...r.y) - Math.min(...r.y);
    const meanY = r.y.reduce((a, b) => a + b, 0) / r.n;
    const c = ['x', 'y', 'z'].map((k) => r[k].reduce((a, b) => a + b, 0) / r.n);
    const reach = Math.max(...r.x.map((x, i) => Math.hypot(x - c[0], r.y[i] - c[1], r.z[i] - c[2])));
    shapes.push({ gamma, gravity, width, height, meanY, reach, t: r.t });
    if (gamma > 0 && gravity < 0) await page.screenshot({ path: path.join(shots, 'fluid-droplet.png') });
  }
  // 0.3 s on (it lands at 0.05 s): held together, a drop about 41 mm across with its mean height at
  // 6 mm; without surface tension a puddle from wall to wall, its mean height at 3 mm.
  const [drop, puddle, weightless] = shapes;
  assert.ok(drop.width < 0.045, `the drop stays off the 60 mm tank's walls: ${JSON.stringify(shapes)}`);
  assert.ok(puddle.width > 0.057, `the puddle reaches them: ${JSON.stringify(shapes)}`);
  assert.ok(drop.meanY > 1.5 * puddle.meanY, `the drop stands higher: ${JSON.stringify(shapes)}`);
  // Weightless (the panel's gravity at 0), the cube pulls round: its farthest particle from the centre
  // comes in from the cube's corner (19.1 mm: half the diagonal of 22 mm between the corner particles'
  // centres) towards the sphere of the same volume (13.9 mm, a radius in from its surface).
  assert.ok(weightless.reach < 0.0155, `weightless: ${JSON.stringify(weightless)}`);
  assert.deepEqual(problems, []);
  await page.close();
});

test('pressing on the water and dragging moves it along with the pointer', async () => {
  const { page, problems } = await open('fluid.html?autoplay=0&scene=drop-into-pool&radius=0.008');
  // The same 12 steps twice, from the same start: once left alone, once dragged to the right from
  // the middle of the pool's front top edge.
  const run = async (drag) => {
    await page.evaluate(() => window.__studio.show('drop-into-pool'));
    await page.evaluate(() => window.__studio.render());
    const at = await page.evaluate(() => {
      const w = window.__studio.world;
      const [x, y, z] = ['position_x', 'position_y', 'position_z'].map((c) => w.column(c));
      let best = -1, bestD = Infinity;
      for (let i = 0; i < w.size(); i++) {
        const d = Math.hypot(x[i] - 0.16, y[i] - 0.06, z[i] - 0.31);
        if (d < bestD) { bestD = d; best = i; }
      }
      return { i: best, xy: window.__studio.screenOf(best), p: [x[best], y[best], z[best]] };
    });
    let error = '';
    if (drag) {
      await page.mouse.move(at.xy[0], at.xy[1]);
      await page.mouse.down();
    }
    // One pointer move per step, as the page's loop sees a moving pointer.
    for (let k = 0; k < 12; k++) {
      if (drag) await page.mouse.move(at.xy[0] + 4 * (k + 1), at.xy[1]);
      error ||= await page.evaluate(() => window.__studio.step(1));
    }
    if (drag) await page.mouse.up();
    const r = await page.evaluate(`(() => { const fluidState = ${fluidState.toString()}; const w = window.__studio.world;
      return { ...fluidState(), vx: Array.from(w.column('velocity_x').slice(0, w.size())) }; })()`);
    return { ...r, at, error };
  };
  const calm = await run(false);
  const dragged = await run(true);
  assert.equal(calm.error, '');
  assert.equal(dragged.error, '');
  // The water within 4 cm of the pressed point (the pointer dragged 5 cm of water that way) moves
  // right, the pointer's way (+x on the screen and in the world), and much faster than left alone.
  const p = dragged.at.p;
  const near = (s) => s.x.map((x, i) => i).filter((i) => Math.hypot(s.x[i] - p[0], s.y[i] - p[1], s.z[i] - p[2]) < 0.04);
  const meanVx = (s) => near(s).reduce((a, i) => a + s.vx[i], 0) / Math.max(1, near(s).length);
  assert.ok(near(dragged).length > 20, `${near(dragged).length} particles near the pointer`);
  assert.ok(meanVx(dragged) > 0.03 && meanVx(dragged) > meanVx(calm) + 0.03, `dragged ${meanVx(dragged)} m/s to the right against ${meanVx(calm)} m/s left alone`);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the IK page: dragging the target moves the chain, and reached turns false past full reach', async () => {
  const { page, problems } = await open('ik.html?scene=chain');
  await page.waitForFunction(() => window.__studio.frames > 5);
  const start = await page.evaluate(() => ({ last: window.__studio.last(), effector: window.__studio.effector(0), target: window.__studio.target(0) }));
  assert.equal(start.last.reached, true, `the chain reaches its first target (error ${start.last.error})`);
  // Drag the gizmo's centre (it moves the target in the view plane).
  const drag = async (dx, dy) => {
    const from = await page.evaluate(() => window.__studio.targetScreen(0));
    await page.mouse.move(from.x, from.y);
    await page.mouse.down();
    await page.mouse.move(from.x + dx, from.y + dy, { steps: 8 });
    await page.mouse.up();
    await page.waitForFunction((n) => window.__studio.frames > n, (await page.evaluate(() => window.__studio.frames)) + 3);
    return page.evaluate(() => ({ last: window.__studio.last(), effector: window.__studio.effector(0), target: window.__studio.target(0),
      reach: window.__studio.rig.reach(0) }));
  };
  const near = await drag(-60, -40);
  const moved = Math.hypot(...near.target.map((v, i) => v - start.target[i]));
  assert.ok(moved > 0.05, `the drag moved the target by ${moved} m`);
  assert.equal(near.last.reached, true, `reached after a small drag (error ${near.last.error})`);
  const gap = Math.hypot(...near.effector.map((v, i) => v - near.target[i]));
  assert.ok(gap <= 1e-3 + 1e-6, `the effector follows the target (${gap} m off)`);
  await page.screenshot({ path: path.join(shots, 'ik-chain.png') });
  // Far past full reach: not reached, and FABRIK lays the chain straight towards it.
  const far = await drag(700, -250);
  const distance = Math.hypot(...far.target);
  assert.ok(distance > far.reach, `the target went out of reach (${distance} m against ${far.reach} m)`);
  assert.equal(far.last.reached, false, 'reached turns false past full reach');
  assert.ok(Math.abs(far.last.error - (distance - far.reach)) < 1e-4, `error ${far.last.error} is distance less reach ${distance - far.reach}`);
  await page.screenshot({ path: path.join(shots, 'ik-out-of-reach.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('the IK page\'s forward kinematics turns each joint in turn, the bones keeping their lengths', async () => {
  const { page, problems } = await open('ik.html?scene=chain');
  const rest = await page.evaluate(() => {
    const s = window.__studio;
    s.state.mode = 'forward';
    s.switchScene('chain');
    s.state.sweep = true;
    return s.positions();
  });
  // The sweep swings joint 0 out and back, then joint 1, ...: mid-swing, then on the second joint.
  await page.waitForFunction(() => window.__studio.state.bend > 30, null, { timeout: 60000 });
  const later = await page.evaluate(() => window.__studio.positions());
  await page.waitForFunction(() => window.__studio.state.joint >= 1, null, { timeout: 60000 });
  const tip = rest.length - 3;
  const moved = Math.hypot(later[tip] - rest[tip], later[tip + 1] - rest[tip + 1], later[tip + 2] - rest[tip + 2]);
  assert.ok(moved > 0.01, `the chain's tip moved by ${moved} m`);
  for (let j = 1; j < rest.length / 3; j++) {
    const bone = Math.hypot(later[3 * j] - later[3 * j - 3], later[3 * j + 1] - later[3 * j - 2], later[3 * j + 2] - later[3 * j - 1]);
    assert.ok(Math.abs(bone - 0.25) < 1e-5, `bone ${j} is ${bone} m long`);
  }
  // The root stays where it is: forward kinematics moves what comes after a joint, never before.
  assert.deepEqual(later.slice(0, 3), rest.slice(0, 3));
  await page.screenshot({ path: path.join(shots, 'ik-forward.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('the IK page solves with every solver, within limits, on the chain, the arm and the Y tree', async () => {
  const { page, problems } = await open('ik.html?scene=chain');
  const runs = await page.evaluate(async () => {
    const s = window.__studio;
    const out = [];
    const frame = () => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    for (const [scene, limits, solvers] of [['chain', 'hinges', ['fabrik', 'ccd', 'dls', 'sdls', 'jacobian-transpose']], ['chain', 'cones', ['fabrik', 'ccd', 'dls', 'sdls']],
      ['arm', 'none', ['fabrik', 'ccd', 'dls', 'sdls']], ['tree', 'none', ['fabrik', 'dls', 'sdls', 'jacobian-transpose']]]) {
      s.state.limits = limits;
      s.switchScene(scene);
      for (const solver of solvers) {
        s.state.solver = solver;
        await frame();
        out.push({ scene, limits, solver, error: document.getElementById('error').textContent, last: s.last() });
      }
    }
    return out;
  });
  for (const r of runs) {
    assert.equal(r.error, '', `${r.scene} ${r.limits} ${r.solver}: no error`);
    assert.ok(Number.isFinite(r.last.error) && r.last.iterations >= 0, `${r.scene} ${r.limits} ${r.solver}: a result`);
  }
  assert.ok(runs.filter((r) => r.scene === 'tree').every((r) => r.last.reached), 'the Y tree reaches both targets');
  await page.screenshot({ path: path.join(shots, 'ik-tree.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('the IK page\'s character draws with a clean console and its feet stay on the ground', async () => {
  const { page, problems } = await open('ik.html?scene=character&autoplay=0');
  await page.waitForFunction(() => window.__studio.characterLoaded(), null, { timeout: 30000 });
  const frames = await page.evaluate(async () => {
    const s = window.__studio;
    const out = [];
    for (let i = 0; i < 8; i++) {
      s.state.time = 0.17 * i;
      await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
      const f = s.figure();
      const drawn = { reached: f.feetReached(), error: f.feetError(), heights: Array.from(f.ankleHeights()) };
      // The clip's own ankle heights above flat ground at y = 0, with nothing planted.
      f.setGround(0, 1, 0);
      f.update(0, s.state.time, false, false);
      drawn.clip = Array.from(f.ankleHeights());
      f.setGround(s.state.amplitude, s.state.wavelength, s.state.tilt);
      out.push(drawn);
    }
    return out;
  });
  for (const [i, f] of frames.entries()) {
    assert.ok(f.reached && f.error < 1e-3, `frame ${i}: the feet are planted (error ${f.error} m)`);
    // Each ankle is as high above the rippled ground under it as the clip has it above flat ground.
    f.heights.forEach((h, k) => assert.ok(Math.abs(h - f.clip[k]) < 1e-3, `frame ${i}: ankle ${k} is ${h} m above the ground, the clip has ${f.clip[k]} m`));
  }
  await page.screenshot({ path: path.join(shots, 'ik-character.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('the mocap page plays CMU 01_01 on the stick figure and the character, and foot-skate removal lowers the skate shown', async () => {
  const { page, problems } = await open('mocap.html?autoplay=0');
  await page.waitForFunction(() => window.__studio.loaded().motion && window.__studio.loaded().meshes > 0, null, { timeout: 30000 });
  assert.equal((await page.evaluate(() => window.__studio.loaded())).capture, 'walk.bvh', 'the page opens on Kinema\'s own walk');
  // CMU 01_01 through the file picker.
  await page.setInputFiles('#open-file', path.resolve(webRoot, '../../shared/data/bvh/cmu_01_01.bvh'));
  await page.waitForFunction(() => window.__studio.loaded().capture === 'cmu_01_01.bvh', null, { timeout: 30000 });
  const frame = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  // Both figures play: the stick figure's and the character's joints move between two times.
  const at = async (t) => {
    await page.evaluate((t) => { window.__studio.state.time = t; }, t);
    await frame();
    return page.evaluate(() => ({ stick: Array.from(window.__studio.studio.capturePositions(window.__studio.state.time)),
      figure: Array.from(window.__studio.studio.characterPositions()), error: document.getElementById('error').textContent }));
  };
  const a = await at(3.0);
  const b = await at(3.5);
  // Side by side: the capture's hips (scaled to the character's) beside the retargeted ones.
  const hips = await page.evaluate(() => window.__studio.hips());
  assert.ok(Math.abs(hips.stick[1] - hips.character[1]) < 1e-3 && Math.abs(hips.stick[2] - hips.character[2]) < 1e-3 && hips.stick[0] < hips.character[0] - 0.3,
    `the stick figure walks beside the character: hips at ${hips.stick} and ${hips.character}`);
  const moved = (p, q) => Math.max(...p.map((v, i) => Math.abs(v - q[i])));
  assert.equal(a.error, '', 'no error shown');
  assert.ok(moved(a.stick, b.stick) > 1, `the stick figure moves (${moved(a.stick, b.stick)} capture units)`);
  assert.ok(moved(a.figure, b.figure) > 0.05, `the character moves (${moved(a.figure, b.figure)} m)`);
  // The skate shown, over a stretch of frames, with foot-skate removal off and then on.
  const shown = async (fix) => {
    await page.evaluate((fix) => {
      window.__studio.state.fixFeet = fix;
      window.__studio.retarget();
    }, fix);
    let worst = 0;
    for (let t = 2; t < 8; t += 0.2) {
      await page.evaluate((t) => { window.__studio.state.time = t; }, t);
      await frame();
      worst = Math.max(worst, ...(await page.evaluate(() => window.__studio.shownSkate())));
    }
    return { worst, text: await page.textContent('#skate') };
  };
  const before = await shown(false);
  await page.screenshot({ path: path.join(shots, 'mocap-skate.png') });
  const after = await shown(true);
  await page.screenshot({ path: path.join(shots, 'mocap-fixed.png') });
  console.log(`mocap page, CMU 01_01 on RiggedFigure: live skate up to ${before.worst.toFixed(4)} m before, ${after.worst.toFixed(5)} m after; panel "${before.text}" / "${after.text}"`);
  assert.ok(before.worst > 0.005, `the retargeted capture skates (${before.worst} m shown)`);
  assert.ok(after.worst < 0.2 * before.worst, `foot-skate removal lowers the skate shown (${after.worst} against ${before.worst} m)`);
  assert.match(after.text, /was/, 'the panel shows the skate before and after');
  // The bone map table lists the 22 bones, each side mapped.
  const rows = await page.$$eval('#bone-map tr', (r) => r.length);
  assert.equal(rows, 23);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the mocap page walks Kinema\'s procedural walk on CesiumMan with a guessed bone map, its exports downloadable', async () => {
  const { page, problems } = await open('mocap.html?model=CesiumMan&autoplay=0');
  await page.waitForFunction(() => window.__studio.loaded().motion && window.__studio.loaded().meshes > 0, null, { timeout: 30000 });
  const info = await page.evaluate(async () => {
    const s = window.__studio;
    s.state.time = 1.3;
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    return { loaded: s.loaded(), bones: s.studio.bonesRetargeted(), error: document.getElementById('error').textContent, skate: s.studio.skateBefore() };
  });
  assert.equal(info.loaded.character, 'CesiumMan');
  assert.equal(info.error, '');
  assert.ok(info.bones >= 17, `${info.bones} bones retargeted onto CesiumMan`);
  // The export buttons download a .glb and a .bvh.
  for (const [label, name] of [['character + motion (.glb)', /CesiumMan-retargeted\.glb$/], ['motion (.bvh)', /CesiumMan-retargeted\.bvh$/]]) {
    const [download] = await Promise.all([page.waitForEvent('download'), page.getByText(label, { exact: true }).click()]);
    assert.match(download.suggestedFilename(), name);
    const size = fs.statSync(await download.path()).size;
    assert.ok(size > 1000, `${download.suggestedFilename()} holds ${size} bytes`);
  }
  await page.screenshot({ path: path.join(shots, 'mocap-cesium.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

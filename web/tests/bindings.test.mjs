// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The embind bindings, in node, on the very .wasm the studio ships.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { loadKinema } from './load-kinema.mjs';

const kinema = await loadKinema();
const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const lecture = [100, 260, 160, 85, 255, 345, 404, 260];

function near(actual, expected, tol, what) {
  assert.ok(Math.abs(actual - expected) <= tol, `${what}: ${actual} is not within ${tol} of ${expected}`);
}

test('the lecture Bezier example through the bindings', () => {
  const p = kinema.bezierPoint(lecture, 0.2);
  near(p[0], 140.352, 1e-12, 'x');
  near(p[1], 200.96, 1e-12, 'y');
  assert.deepEqual(kinema.bezierPoint(lecture, 0), [100, 260]);
  assert.deepEqual(kinema.bezierPoint(lecture, 1), [404, 260]);
});

test('the module computes the same bits as the native build', () => {
  const native = path.join(root, 'build/release/tests/kinema_sample_hash');
  assert.ok(fs.existsSync(native), `${native} is missing: build the native preset first`);
  const nativeHash = execFileSync(native, { encoding: 'utf8' }).trim();
  assert.match(nativeHash, /^[0-9a-f]{16}$/);
  assert.equal(kinema.sampleHash(), nativeHash);
});

test('Curve2 samples, basis functions and joints for every type', () => {
  const zig = [0, 0, 1, 2, 3, 2.5, 4, 0.5, 6, 1, 7, 3, 8, 0];
  for (const type of ['bezier', 'bezier-spline', 'hermite', 'catmull-rom', 'bspline']) {
    const c = new kinema.Curve2();
    try {
      c.setType(type);
      c.setPoints(type === 'hermite' ? zig.slice(0, 6) : zig);
      c.setTangents([1, 0, 1, 1, 1, -1]);
      c.setContinuity(2);
      assert.equal(c.build(), '', `${type} builds`);
      const pts = c.sample(33);
      assert.equal(pts.length, 66);
      assert.ok(pts.every(Number.isFinite));
      const n = c.basisCount();
      const table = c.basisTable(17);
      assert.equal(table.length, 17 * n);
      for (let i = 0; i < 17; i++) {
        let sum = 0;
        for (let j = 0; j < n; j++) sum += table[i * n + j];
        near(sum, 1, 1e-12, `${type}: basis sums to 1 at row ${i}`);
      }
      // The curve is the basis-weighted sum of the polygon it reports.
      const poly = Array.from(c.polygon());
      const u = (c.domainBegin() + c.domainEnd()) * 0.37;
      const w = Array.from(c.basis(u));
      const pt = Array.from(c.pointAndTangent(u));
      let x = 0, y = 0;
      w.forEach((wj, j) => { x += wj * poly[2 * j]; y += wj * poly[2 * j + 1]; });
      near(x, pt[0], 1e-9, `${type}: basis reproduces x`);
      near(y, pt[1], 1e-9, `${type}: basis reproduces y`);
      // Constant-speed samples are evenly spaced along the curve (chords this short are within
      // 1% of their arcs even at the sharpest bend of these curves).
      const steps = 1000;
      const even = Array.from(c.sampleArcLength(steps + 1));
      const len = c.length();
      for (let i = 1; i <= steps; i++) {
        const d = Math.hypot(even[2 * i] - even[2 * i - 2], even[2 * i + 1] - even[2 * i - 1]);
        near(d, len / steps, 0.01 * len / steps, `${type}: arc-length step ${i}`);
      }
      const joints = c.joints();
      assert.equal(joints.length % 7, 0);
    } finally {
      c.delete();
    }
  }
});

test('continuity claimed equals continuity measured, through the bindings', () => {
  const polygon = [0, 0, 1, 2, 2, 2, 3, 0, 5, 1, 5, 3, 6, 4];
  for (const level of [0, 1, 2]) {
    const c = new kinema.Curve2();
    c.setType('bezier-spline');
    c.setPoints(polygon);
    c.setContinuity(level);
    assert.equal(c.build(), '');
    assert.equal(c.claimedContinuity(), level);
    const j = c.joints();
    assert.ok(j.length >= 7);
    for (let k = 0; k < j.length; k += 7) assert.equal(j[k + 5], level, `joint ${k / 7} at C${level}`);
    c.delete();
  }
});

test('bad input comes back as a message, and the old curve stays', () => {
  const c = new kinema.Curve2();
  c.setType('bspline');
  c.setPoints([0, 0, 1, 1, 2, 0, 3, 1]);
  assert.equal(c.build(), '');
  c.setPoints([0, 0, 1, 1]);
  assert.match(c.build(), /at least 4 control points/);
  assert.equal(c.basisCount(), 4);
  c.delete();
});

// A binary little-endian PLY of kinema run's fluid frames: the header, then n records of 8 floats
// (x y z vx vy vz density pressure).
function readFluidPly(file) {
  const bytes = fs.readFileSync(file);
  const end = bytes.indexOf('end_header\n') + 'end_header\n'.length;
  const header = bytes.subarray(0, end).toString('latin1');
  const n = Number(/element vertex (\d+)/.exec(header)[1]);
  const floats = new Float32Array(bytes.buffer.slice(bytes.byteOffset + end, bytes.byteOffset + end + n * 32));
  return { n, floats };
}

test('a fluid world in wasm runs a scene to the same bits as kinema run natively', () => {
  const native = path.join(root, 'build/release/apps/kinema/kinema');
  assert.ok(fs.existsSync(native), `${native} is missing: build the native preset first`);
  const scene = JSON.parse(fs.readFileSync(path.join(root, 'scenes/fluid-dam-break.json'), 'utf8'));
  scene.fluid.particleRadius = 0.005;  // 1000 particles
  scene.fluid.threads = 1;
  const dir = fs.mkdtempSync(path.join(fs.realpathSync('/tmp'), 'kinema-fluid-'));
  const file = path.join(dir, 'scene.json');
  fs.writeFileSync(file, JSON.stringify(scene));
  execFileSync(native, ['run', file, '--frames', '12', '--out', path.join(dir, 'out')], { stdio: 'ignore' });
  const { n, floats } = readFluidPly(path.join(dir, 'out/frame_00011.ply'));

  const world = new kinema.FluidWorld();
  assert.equal(world.load(JSON.stringify(scene)), '');
  for (let f = 0; f < 12; f++) assert.equal(world.frame(), '', `frame ${f}`);
  assert.equal(world.size(), n);
  const columns = ['position_x', 'position_y', 'position_z', 'velocity_x', 'velocity_y', 'velocity_z', 'density', 'pressure'].map((c) => world.column(c));
  let differing = 0;
  for (let i = 0; i < n; i++) {
    for (let c = 0; c < 8; c++) if (!Object.is(columns[c][i], floats[8 * i + c])) differing++;
  }
  assert.equal(differing, 0, 'values that differ between wasm and native');
  const stats = JSON.parse(world.stats());
  assert.ok(Math.abs(stats.time - 12 / 60) < 1e-6, `t = ${stats.time}`);
  assert.ok(stats.steps > 12 && stats.maxSpeed > 0.5, `${stats.steps} steps, ${stats.maxSpeed} m/s`);
  assert.equal(world.time(), stats.time);  // the getters say what the JSON says
  assert.equal(Math.fround(world.dt()), Math.fround(stats.dt));

  // The scene's "surface": kinema run meshed the frame too; the module's mesh of the same particles
  // is the same, vertex for vertex and bit for bit.
  const surface = readSurfacePly(path.join(dir, 'out/surface_00011.ply'));
  const triangles = world.surface(0, 0, 'zhu-bridson', 0);
  assert.ok(triangles > 100, `${triangles} triangles`);
  assert.equal(triangles, surface.triangles.length / 3);
  const positions = world.surfacePositions(), normals = world.surfaceNormals(), indices = world.surfaceIndices();
  assert.equal(positions.length, surface.vertices.length / 2);
  let off = 0;
  for (let v = 0; v < positions.length / 3; v++) {
    for (let c = 0; c < 3; c++) {
      if (!Object.is(positions[3 * v + c], surface.vertices[6 * v + c])) off++;
      if (!Object.is(normals[3 * v + c], surface.vertices[6 * v + 3 + c])) off++;
    }
  }
  assert.equal(off, 0, 'surface values that differ between wasm and native');
  assert.deepEqual(Array.from(indices), Array.from(surface.triangles));
  // Yu and Turk's anisotropic kernels: kinema mesh natively on the same frame gives the same mesh.
  execFileSync(native, ['mesh', path.join(dir, 'out/frame_00011.ply'), '--radius', '0.005', '--field', 'anisotropic',
                        '--out', path.join(dir, 'aniso.ply')], { stdio: 'ignore' });
  const aniso = readSurfacePly(path.join(dir, 'aniso.ply'));
  const anisoTriangles = world.surface(0, 0, 'anisotropic', 0);
  assert.ok(anisoTriangles > 100, `${anisoTriangles} anisotropic triangles`);
  assert.equal(anisoTriangles, aniso.triangles.length / 3);
  const ap = world.surfacePositions();
  let anisoOff = 0;
  for (let v = 0; v < ap.length / 3; v++) {
    for (let c = 0; c < 3; c++) if (!Object.is(ap[3 * v + c], aniso.vertices[6 * v + c])) anisoOff++;
  }
  assert.equal(anisoOff, 0, 'anisotropic surface positions that differ between wasm and native');
  assert.deepEqual(Array.from(world.surfaceIndices()), Array.from(aniso.triangles));
  assert.equal(world.surface(0, 0, 'smooth', 0), -1);
  assert.match(world.surfaceError(), /field: expected zhu-bridson, colour or anisotropic/);
  world.delete();
  fs.rmSync(dir, { recursive: true, force: true });
});

// A surface PLY as kinema run writes it: x y z nx ny nz floats per vertex, then uchar 3 and three ints
// per face.
function readSurfacePly(file) {
  const bytes = fs.readFileSync(file);
  const end = bytes.indexOf('end_header\n') + 'end_header\n'.length;
  const header = bytes.subarray(0, end).toString();
  const nv = Number(/element vertex (\d+)/.exec(header)[1]), nf = Number(/element face (\d+)/.exec(header)[1]);
  const view = new DataView(bytes.buffer, bytes.byteOffset + end);
  const vertices = new Float32Array(nv * 6);
  for (let i = 0; i < nv * 6; i++) vertices[i] = view.getFloat32(4 * i, true);
  const triangles = new Uint32Array(nf * 3);
  for (let f = 0, at = nv * 24; f < nf; f++, at += 13) {
    assert.equal(view.getUint8(at), 3);
    for (let k = 0; k < 3; k++) triangles[3 * f + k] = view.getInt32(at + 1 + 4 * k, true);
  }
  return { vertices, triangles };
}

test('fluid scenes with bad input come back as a message naming the field; a PLY mesh comes back inline', () => {
  const world = new kinema.FluidWorld();
  assert.equal(world.load('{"format": "kinema-fluid", "version": 1, "fluid": {"solver": "sph"}}'),
    'fluid.solver: expected "dfsph", "becker2007" or "mueller2003", found "sph"');
  assert.equal(world.size(), 0, 'nothing loaded');
  assert.equal(world.step(), 'no scene');
  const ply = fs.readFileSync(path.join(root, 'scenes/meshes/icosphere.ply'));
  const mesh = JSON.parse(kinema.plyMeshJson(new Uint8Array(ply), 'icosphere.ply'));
  // An icosphere of subdivision 2: 162 vertices, 320 triangles, all on the unit sphere.
  assert.equal(mesh.vertices.length, 162);
  assert.equal(mesh.triangles.length, 320);
  for (const v of mesh.vertices) near(Math.hypot(...v), 1, 1e-6, 'vertex radius');
  assert.match(JSON.parse(kinema.plyMeshJson(new Uint8Array([1, 2, 3]), 'bad.ply')).error, /bad\.ply/);
  world.delete();
});

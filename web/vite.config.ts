// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
import { resolve } from 'node:path';
import { defineConfig } from 'vite';

// Cross-origin isolation: performance.now() then ticks in microseconds rather than 100 us steps,
// so the engine's time per frame can be read; it also allows wasm threads later. Every resource of
// the studio is same-origin, so nothing is blocked.
const isolation = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

// Every studio page is an HTML entry; the home page lists them (src/pages.ts).
export default defineConfig({
  base: './',
  build: {
    target: 'es2022',
    // three.js alone is about 560 kB minified; the studio ships it whole.
    chunkSizeWarningLimit: 800,
    rollupOptions: {
      input: {
        index: resolve(import.meta.dirname, 'index.html'),
        curves: resolve(import.meta.dirname, 'curves.html'),
        animation: resolve(import.meta.dirname, 'animation.html'),
        particles: resolve(import.meta.dirname, 'particles.html'),
        integrators: resolve(import.meta.dirname, 'integrators.html'),
        fluid: resolve(import.meta.dirname, 'fluid.html'),
        bench: resolve(import.meta.dirname, 'bench.html'),
      },
    },
  },
  // The example clips live in ../scenes/clips (the same files the CLI and tests read).
  server: { host: '127.0.0.1', port: 8080, strictPort: true, headers: isolation, fs: { allow: ['..'] } },
  preview: { host: '127.0.0.1', port: 8080, strictPort: true, headers: isolation },
});

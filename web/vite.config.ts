// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
import { resolve } from 'node:path';
import { defineConfig } from 'vite';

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
      },
    },
  },
  server: { host: '127.0.0.1', port: 8080, strictPort: true },
  preview: { host: '127.0.0.1', port: 8080, strictPort: true },
});

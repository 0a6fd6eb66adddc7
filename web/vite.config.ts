// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
import fs from 'node:fs';
import { extname, resolve, sep } from 'node:path';
import { defineConfig, type Plugin, type PreviewServer, type ViteDevServer } from 'vite';

// Cross-origin isolation: performance.now() then ticks in microseconds rather than 100 us steps,
// so the engine's time per frame can be read; it also allows wasm threads later. Every resource of
// the studio is same-origin, so nothing is blocked.
const isolation = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

// The glTF samples beside the checkout (../shared/data/gltf: CesiumMan, RiggedFigure, ...) served
// where they are under models/, never copied into the project or the build; models/index.json lists
// the folders there (none when the samples are absent, so the IK page asks for a file instead).
const sharedGltf = resolve(import.meta.dirname, '../../shared/data/gltf');
function sharedModels(): Plugin {
  const types: Record<string, string> = { '.gltf': 'model/gltf+json', '.bin': 'application/octet-stream', '.json': 'application/json' };
  const serve = (server: ViteDevServer | PreviewServer) => {
    server.middlewares.use('/models', (req, res, next) => {
      const url = decodeURIComponent((req.url ?? '/').split('?')[0]);
      if (url === '/index.json') {
        const names = fs.existsSync(sharedGltf) ? fs.readdirSync(sharedGltf).filter((n) => fs.existsSync(resolve(sharedGltf, n, `${n}.gltf`))) : [];
        res.setHeader('Content-Type', types['.json']);
        res.end(JSON.stringify(names));
        return;
      }
      const file = resolve(sharedGltf, `.${url}`);
      if (!file.startsWith(sharedGltf + sep) || !fs.existsSync(file) || !fs.statSync(file).isFile()) return next();
      res.setHeader('Content-Type', types[extname(file)] ?? 'application/octet-stream');
      fs.createReadStream(file).pipe(res);
    });
  };
  return { name: 'kinema-shared-models', configureServer: serve, configurePreviewServer: serve };
}

// Every studio page is an HTML entry; the home page lists them (src/pages.ts).
export default defineConfig({
  base: './',
  plugins: [sharedModels()],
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
        ik: resolve(import.meta.dirname, 'ik.html'),
        mocap: resolve(import.meta.dirname, 'mocap.html'),
        bench: resolve(import.meta.dirname, 'bench.html'),
      },
    },
  },
  // The example clips live in ../scenes/clips (the same files the CLI and tests read).
  server: { host: '127.0.0.1', port: 8080, strictPort: true, headers: isolation, fs: { allow: ['..'] } },
  preview: { host: '127.0.0.1', port: 8080, strictPort: true, headers: isolation },
});

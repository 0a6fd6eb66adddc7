// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// What three.js's GLTFLoader needs to parse in node, for the node tests: the browser's
// ProgressEvent (its FileLoader reports progress on the inlined buffers with it), and a .gltf with
// its buffers inlined as data URIs and its images dropped.
import fs from 'node:fs';
import path from 'node:path';

globalThis.ProgressEvent ??= class ProgressEvent extends Event {
  constructor(type, init = {}) {
    super(type);
    Object.assign(this, init);
  }
};

/** A .gltf with its buffers inlined and its images dropped, as three.js's GLTFLoader.parse takes it in node. */
export function inlineGltf(file) {
  const j = JSON.parse(fs.readFileSync(file, 'utf8'));
  for (const b of j.buffers) b.uri = `data:application/octet-stream;base64,${fs.readFileSync(path.join(path.dirname(file), b.uri)).toString('base64')}`;
  delete j.images;
  delete j.textures;
  delete j.samplers;
  for (const m of j.materials ?? []) delete m.pbrMetallicRoughness?.baseColorTexture;
  return JSON.stringify(j);
}

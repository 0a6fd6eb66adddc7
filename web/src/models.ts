// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The glTF characters the studio's skeleton pages use: the samples beside the checkout
// (../shared/data/gltf), which vite.config.ts serves under models/, and three.js's skinned meshes
// drawn from the engine's skinning matrices.
import * as THREE from 'three';
import { GLTFLoader, type GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';

/** The models served under models/ (none when the samples are not beside the checkout). */
export async function servedModels(): Promise<string[]> {
  try {
    const r = await fetch('models/index.json');
    return r.ok ? ((await r.json()) as string[]) : [];
  } catch {
    return [];
  }
}

export interface ServedModel {
  /** `<name>.gltf`, for the engine's errors. */
  file: string;
  /** The .gltf's bytes, for the engine. */
  bytes: Uint8Array;
  /** Its buffers (.bin files) by their URI, for the engine. */
  buffers: [string, Uint8Array][];
  /** three.js's model, drawn without textures (the samples here have none). */
  gltf: GLTF;
}

/** models/<name>/<name>.gltf and its buffers. */
export async function fetchModel(name: string): Promise<ServedModel> {
  const base = `models/${name}/`;
  const text = await (await fetch(`${base}${name}.gltf`)).text();
  const json = JSON.parse(text) as { buffers: { uri: string }[]; images?: unknown; textures?: unknown; samplers?: unknown;
    materials?: { pbrMetallicRoughness?: { baseColorTexture?: unknown } }[] };
  const buffers: [string, Uint8Array][] = [];
  for (const b of json.buffers) buffers.push([b.uri, new Uint8Array(await (await fetch(base + b.uri)).arrayBuffer())]);
  delete json.images;
  delete json.textures;
  delete json.samplers;
  for (const m of json.materials ?? []) delete m.pbrMetallicRoughness?.baseColorTexture;
  const gltf = await new GLTFLoader().parseAsync(JSON.stringify(json), base);
  return { file: `${name}.gltf`, bytes: new TextEncoder().encode(text), buffers, gltf };
}

/**
 * Every skinned mesh of a loaded model, each skinned on the GPU from the engine's matrices for its
 * glTF skin (`matrices(skin)`, 16 floats per joint in the skin's order, what three.js's
 * Skeleton.boneMatrices holds): three.js's skeleton update copies them, one view per frame.
 */
export function skinFromEngine(gltf: GLTF, matrices: (skin: number) => Float32Array | null): THREE.SkinnedMesh[] {
  const nodes = gltf.parser.json.nodes as { skin?: number }[];
  const meshes: THREE.SkinnedMesh[] = [];
  gltf.scene.traverse((o) => {
    const s = o as THREE.SkinnedMesh;
    if (!s.isSkinnedMesh) return;
    s.frustumCulled = false;
    meshes.push(s);
    // The glTF skin of the node that draws this mesh (three.js keeps the node index in its associations).
    const node = gltf.parser.associations.get(s)?.nodes ?? (s.parent ? gltf.parser.associations.get(s.parent)?.nodes : undefined);
    const skin = node !== undefined ? (nodes[node]?.skin ?? 0) : 0;
    const skeleton = s.skeleton;
    skeleton.update = () => {
      const m = matrices(skin);
      if (!m) return;
      skeleton.boneMatrices?.set(m);
      if (skeleton.boneTexture) skeleton.boneTexture.needsUpdate = true;
    };
  });
  return meshes;
}

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Sprite textures for particles, drawn once on a canvas (no image files to load): a soft disc, a
// spark with a hot core, a six-armed snowflake, a smoke puff and a lit ball. White on transparent,
// so the particle's colour tints them.
import * as THREE from 'three';

export type SpriteKind = 'soft' | 'spark' | 'flake' | 'smoke' | 'ball';

export function spriteTexture(kind: SpriteKind, size = 64): THREE.CanvasTexture {
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = size;
  const g = canvas.getContext('2d')!;
  const c = size / 2;
  const radial = (stops: [number, string][], r = c) => {
    const grad = g.createRadialGradient(c, c, 0, c, c, r);
    for (const [at, colour] of stops) grad.addColorStop(at, colour);
    g.fillStyle = grad;
    g.fillRect(0, 0, size, size);
  };
  switch (kind) {
    case 'soft':
      radial([[0, 'rgba(255,255,255,1)'], [0.5, 'rgba(255,255,255,0.6)'], [1, 'rgba(255,255,255,0)']]);
      break;
    case 'spark':
      radial([[0, 'rgba(255,255,255,1)'], [0.15, 'rgba(255,255,255,0.9)'], [0.4, 'rgba(255,255,255,0.25)'], [1, 'rgba(255,255,255,0)']]);
      break;
    case 'smoke': {
      // A lumpy puff: a few overlapping soft discs from a fixed pattern (the same texture every load).
      const lumps = [[0.5, 0.5, 0.42], [0.36, 0.42, 0.25], [0.62, 0.38, 0.24], [0.58, 0.63, 0.26], [0.38, 0.62, 0.22]];
      for (const [x, y, r] of lumps) {
        const grad = g.createRadialGradient(x * size, y * size, 0, x * size, y * size, r * size);
        grad.addColorStop(0, 'rgba(255,255,255,0.35)');
        grad.addColorStop(1, 'rgba(255,255,255,0)');
        g.fillStyle = grad;
        g.fillRect(0, 0, size, size);
      }
      break;
    }
    case 'flake': {
      g.strokeStyle = 'rgba(255,255,255,1)';
      g.lineCap = 'round';
      g.lineWidth = size / 16;
      g.translate(c, c);
      for (let arm = 0; arm < 6; arm++) {
        g.rotate(Math.PI / 3);
        g.beginPath();
        g.moveTo(0, 0);
        g.lineTo(0, -c * 0.9);
        for (const at of [0.45, 0.7]) {
          g.moveTo(0, -c * at);
          g.lineTo(c * 0.18, -c * (at + 0.15));
          g.moveTo(0, -c * at);
          g.lineTo(-c * 0.18, -c * (at + 0.15));
        }
        g.stroke();
      }
      break;
    }
    case 'ball': {
      const grad = g.createRadialGradient(c * 0.7, c * 0.7, 0, c, c, c);
      grad.addColorStop(0, 'rgba(255,255,255,1)');
      grad.addColorStop(0.6, 'rgba(190,190,190,1)');
      grad.addColorStop(0.95, 'rgba(110,110,110,1)');
      grad.addColorStop(1, 'rgba(110,110,110,0)');
      g.fillStyle = grad;
      g.beginPath();
      g.arc(c, c, c, 0, 2 * Math.PI);
      g.fill();
      break;
    }
  }
  const texture = new THREE.CanvasTexture(canvas);
  texture.colorSpace = THREE.SRGBColorSpace;
  return texture;
}

/**
 * A sprite sheet of columns x rows tiles (left to right, top to bottom) for `frames` frames of the
 * sprite `kind`: frame k is the sprite turned by k/frames of a turn and spread a little wider, so a
 * particle's frame column animates it (the engine's spriteSheet over life).
 */
export function spriteSheetTexture(kind: SpriteKind, columns: number, rows: number, frames: number, tile = 64): THREE.CanvasTexture {
  const canvas = document.createElement('canvas');
  canvas.width = columns * tile;
  canvas.height = rows * tile;
  const g = canvas.getContext('2d')!;
  const one = spriteTexture(kind, tile).image as HTMLCanvasElement;
  for (let k = 0; k < frames; k++) {
    const x = (k % columns) * tile;
    const y = Math.floor(k / columns) * tile;
    const spread = 0.8 + (0.2 * k) / Math.max(1, frames - 1);
    g.save();
    g.translate(x + tile / 2, y + tile / 2);
    g.rotate((2 * Math.PI * k) / frames);
    g.scale(spread, spread);
    g.globalAlpha = 1 - (0.4 * k) / Math.max(1, frames - 1);
    g.drawImage(one, -tile / 2, -tile / 2);
    g.restore();
  }
  const texture = new THREE.CanvasTexture(canvas);
  texture.colorSpace = THREE.SRGBColorSpace;
  return texture;
}

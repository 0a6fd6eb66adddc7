// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The frame-time display every studio page shows: the time between frames and the engine's own
// time per frame (the time spent in wasm calls), as medians over the last 60 frames.
export class FrameHud {
  private readonly el: HTMLElement;
  private readonly frames: number[] = [];
  private readonly engine: number[] = [];
  private last = 0;
  private engineThisFrame = 0;

  constructor(parent: HTMLElement = document.body) {
    this.el = document.createElement('div');
    this.el.className = 'hud';
    this.el.id = 'hud';
    this.el.textContent = 'frame - ms · engine - ms';
    parent.appendChild(this.el);
  }

  /** Runs fn and counts its time as engine time of this frame. */
  engineCall<T>(fn: () => T): T {
    const t0 = performance.now();
    try {
      return fn();
    } finally {
      this.engineThisFrame += performance.now() - t0;
    }
  }

  /** Call once per frame, at its start. */
  frame(now: number): void {
    if (this.last > 0) {
      push(this.frames, now - this.last);
      push(this.engine, this.engineThisFrame);
    }
    this.last = now;
    this.engineThisFrame = 0;
    if (this.frames.length % 10 === 0 && this.frames.length > 0) {
      const f = median(this.frames);
      this.el.textContent = `frame ${f.toFixed(1)} ms (${(1000 / f).toFixed(0)} fps) · engine ${median(this.engine).toFixed(3)} ms`;
    }
  }
}

function push(a: number[], x: number): void {
  a.push(x);
  if (a.length > 60) a.shift();
}

function median(a: number[]): number {
  const s = [...a].sort((x, y) => x - y);
  return s[Math.floor(s.length / 2)] ?? 0;
}

// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Types of particle-rows.mjs for the bench page (src/bench.ts).
export type Rate = (step: () => number) => number;
export interface BenchEngine {
  benchGravitySetup(n: number): void;
  benchGravityStep(steps: number): number;
  benchFountainSetup(json: string, scale: number): number;
  benchFountainStep(steps: number): number;
}
export interface KinemaRows {
  gravity: number;
  fountain: number;
  live: number;
  fountainLarge: number;
  liveLarge: number;
}
export function rateTimer(runs: number): Rate;
export function kinemaRows(k: BenchEngine, fountainJson: string, rate: Rate): KinemaRows;

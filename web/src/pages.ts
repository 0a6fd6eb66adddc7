// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Every page of the studio. Each capability adds its page here and in vite.config.ts.
export interface StudioPage {
  href: string;
  title: string;
  summary: string;
}

export const pages: StudioPage[] = [
  {
    href: 'curves.html',
    title: 'Curves and splines',
    summary:
      'Drag the control points of a Bezier, Hermite, Catmull-Rom or B-spline curve; see its control polygon, tangents, basis functions, the continuity at each joint, and a ball travelling at parameter or constant speed.',
  },
  {
    href: 'animation.html',
    title: 'Key-frame animation',
    summary:
      'A graph editor and dope sheet over a clip: drag keys and Bezier handles, switch each segment between step, linear, Bezier, Hermite, Catmull-Rom and cubic spline, pick an easing, and watch an object animated in position, rotation, scale, colour and alpha; open a glTF file and play its animations; save and load clips as JSON, export glTF.',
  },
  {
    href: 'particles.html',
    title: 'Particle systems',
    summary:
      'A fountain of point masses under gravity and drag, bouncing off the floor: pick the integrator (the lecture\'s explicit Euler, semi-implicit Euler, Verlet, RK4) and the time step, and change the emitter and forces live. The particles are drawn straight from the engine\'s memory.',
  },
];

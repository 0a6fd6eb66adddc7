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
      'A fountain, fire, smoke with a sprite sheet, fireworks with sub-emitters, snow blown by wind and curl-noise turbulence onto a box and a ball, a rope and a cloth on springs (drag their pinned points): pick the integrator and the time step and change every number of the scene live. Sprites are drawn straight from the engine\'s memory, additive or sorted back to front.',
  },
  {
    href: 'integrators.html',
    title: 'Integrators side by side',
    summary:
      'The lecture\'s projectile (0.1 kg, v0 = (1, 2) m/s, F = (0, -10) N, dt = 0.1 s) with explicit Euler, semi-implicit Euler, Verlet and RK4 against the exact path, the first steps in a table and the error against dt on log axes, with and without drag.',
  },
  {
    href: 'fluid.html',
    title: 'SPH fluids',
    summary:
      'A dam break, a double dam break, a drop into a pool and water poured over a sphere, simulated by DFSPH (or the weakly compressible solvers of Becker and Teschner and of Mueller) with walls of boundary particles: spheres coloured by speed, density or pressure; push the water with the mouse; switch solver, kernel and neighbour structure and change every parameter live.',
  },
  {
    href: 'ik.html',
    title: 'Skeletons and inverse kinematics',
    summary:
      'Forward kinematics joint by joint, then drag a target and watch a chain follow by CCD, FABRIK, Jacobian transpose, damped or selectively damped least squares or two-bone IK, within hinge and cone limits, with iterations, error and microseconds per solve; a Y tree with two targets; a glTF character walking on rippled ground with its feet planted, its head following the mouse, skinned by three.js from Kinema\'s matrices beside Kinema\'s own dual quaternion skinning.',
  },
  {
    href: 'mocap.html',
    title: 'Motion capture',
    summary:
      'Open a BVH capture (the page starts on Kinema\'s own procedural walk) and watch it on a stick figure and, beside it, retargeted onto RiggedFigure or CesiumMan: each foot\'s contacts drawn on the floor and its skate measured live, with foot-skate removal and a low-pass filter to toggle, the bone maps as an editable table, scrub, speed and loop, and the result exported as glTF or BVH.',
  },
];

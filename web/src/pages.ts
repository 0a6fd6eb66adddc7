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
];

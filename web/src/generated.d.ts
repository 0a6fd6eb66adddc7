// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
declare module '*/generated/kinema_web.mjs' {
  import type { KinemaModule } from './kinema';
  const createKinema: (options?: Record<string, unknown>) => Promise<KinemaModule>;
  export default createKinema;
}

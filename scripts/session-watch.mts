/**
 * What the steering scripts watch on a DriveSession, tick by tick: the heading's step (unwrapped,
 * tasks.ts headingStep) and the falls (each new onset of DriveSession.downNow).
 */
import type { DriveSession } from '../src/evolve/drive/drive-session.js';
import { headingStep } from '../src/evolve/episode/tasks.js';

export class SessionWatch {
  falls = 0;
  private last: number;
  private down = false;

  constructor(private readonly session: DriveSession) {
    this.last = session.heading();
  }

  /** Call after each session.tick(): that tick's heading change (rad, + left). */
  step(): number {
    const h = this.session.heading();
    const d = headingStep(this.last, h);
    this.last = h;
    const dn = this.session.downNow();
    if (dn && !this.down) this.falls++;
    this.down = dn;
    return d;
  }
}

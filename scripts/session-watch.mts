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

/**
 * The steering scripts' run: from a reset with `seed`, the walker ("walk") walks 5 s, then `turn`
 * runs 30 s; the turn rate over those 30 s (rad/s, + left), the mean speed and the falls.
 */
export function turnRun(session: DriveSession, seed: number, turn: string): { rate: number; speed: number; falls: number } {
  const world = session.world;
  const hz = world.params.controlHz;
  session.reset(seed, 'walk');
  while (!world.inControl) session.tick();
  const watch = new SessionWatch(session);
  let turned = 0, speed = 0;
  for (let t = 0; t < 35 * hz; t++) {
    if (t === 5 * hz) session.use(turn);
    session.tick();
    const d = watch.step();
    if (t >= 5 * hz) { turned += d; speed += session.speed(); }
  }
  return { rate: turned / 30, speed: speed / (30 * hz), falls: watch.falls };
}

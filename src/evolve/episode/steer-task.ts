/**
 * Walk and steer (task `walk_steer`, a walker): the walker is driven the way a steered turn drives
 * it on the page (drive/steering.ts): its heading frame turns at STEER_RATE rad/s while a turn is
 * commanded (ControlLoop's `steer`), and it is rewarded for following.
 *
 * The commands are a schedule drawn from the episode seed (a stream of its own, 'STER'): first
 * straight for 0-3 s (a person presses W before A or D, or D at once), then segments of 2-5 whole seconds,
 * each left or right (0.4 each) or straight (0.2). Segments are whole seconds, so every 1 s credit
 * window has one command:
 *   straight  forward progress along the heading at the window's start (capped, as walk's), less
 *             the heading change (rad): walk straight when no turn is asked;
 *   turning   STEER_TURN_WEIGHT x the heading change in the commanded direction (capped at
 *             TURN_WINDOW_CAP rad, a turn the wrong way counts against), plus half the forward
 *             progress: turning while walking on is what a person sees on the page.
 * A window with a leap (LeapWatch) earns nothing positive; survival earns SURVIVAL_CREDIT per second.
 * Why a task of its own: a walker that merely holds its heading follows a turning frame at 0.2-0.3
 * rad/s (measured on the handover walker), below the 0.5 rad/s a turn should reach.
 */
import { Rng, deriveSeed } from '../../core/rng.js';
import { cos, sin } from '../../core/det-math.js';
import { makeFitness, type Fitness } from './fitness.js';
import { LeapWatch, SURVIVAL_CREDIT, TURN_WINDOW_CAP, WALK_WINDOW_CAP, type TaskTracker, type TickView } from './tasks.js';

/** Commanded turn rate (rad/s) of the schedule's turns: the rate a set should steer this walker at. */
export const STEER_RATE = 1;
/** Credit per radian turned the commanded way (a unit of walking is worth 1). */
export const STEER_TURN_WEIGHT = 2;

/** Per whole second of the candidate's part, the command: +1 left, -1 right, 0 straight. */
export function steerSchedule(seed: number, seconds: number): Int8Array {
  const n = Math.ceil(seconds);
  const out = new Int8Array(n);
  const rng = new Rng(deriveSeed(seed, 0x53544552)); // 'STER'
  let k = Math.floor(rng.uniform(0, 4)); // straight first for 0-3 s (a D from standing turns at once)
  while (k < n) {
    const len = 2 + Math.floor(rng.uniform(0, 4)); // 2-5 s
    const u = rng.uniform(0, 1);
    const c = u < 0.4 ? 1 : u < 0.8 ? -1 : 0;
    for (let i = k; i < Math.min(n, k + len); i++) out[i] = c;
    k += len;
  }
  return out;
}

export class SteerTracker implements TaskTracker {
  private ticks = 0;
  private credit = 0;
  private turned = 0; private straightTurn = 0; private forward = 0;
  private lastHeading = 0;
  private x0 = 0; private z0 = 0; private h0 = 0; private turn0 = 0;
  private lastX = 0; private lastZ = 0;
  private readonly leap: LeapWatch;
  private readonly commands: Int8Array;

  constructor(private readonly hz: number, seed: number, seconds: number, leapRule: boolean, leapFloor: number) {
    this.leap = new LeapWatch(leapRule, leapFloor);
    this.commands = steerSchedule(seed, seconds);
  }

  /** The commanded steering (rad/s, + left) for candidate control tick `t`. */
  steerAt(t: number): number {
    return STEER_RATE * (this.commands[Math.floor(t / this.hz)] ?? 0);
  }

  tick(v: TickView): void {
    this.leap.tick(v.y);
    if (this.ticks > 0) {
      let d = v.heading - this.lastHeading;
      if (d > Math.PI) d -= 2 * Math.PI;
      else if (d < -Math.PI) d += 2 * Math.PI;
      this.turned += d;
    } else this.openWindow(v.x, v.z, v.heading);
    this.lastHeading = v.heading;
    this.lastX = v.x; this.lastZ = v.z;
    this.ticks++;
    if (this.ticks % this.hz === 0) this.closeWindow();
  }

  private openWindow(x: number, z: number, heading: number): void {
    this.x0 = x; this.z0 = z; this.h0 = heading; this.turn0 = this.turned;
  }

  private closeWindow(): void {
    const c = this.commands[Math.floor((this.ticks - 1) / this.hz)] ?? 0;
    const fwd = (this.lastX - this.x0) * sin(this.h0) + (this.lastZ - this.z0) * cos(this.h0);
    const step = Math.max(-WALK_WINDOW_CAP, Math.min(WALK_WINDOW_CAP, fwd));
    const dh = this.turned - this.turn0;
    let w: number;
    if (c === 0) {
      w = step - Math.abs(dh);
      this.straightTurn += Math.abs(dh);
    } else w = STEER_TURN_WEIGHT * Math.max(-TURN_WINDOW_CAP, Math.min(TURN_WINDOW_CAP, c * dh)) + 0.5 * step;
    this.forward += step;
    this.credit += this.leap.closeWindow() ? Math.min(0, w) : w;
    this.openWindow(this.lastX, this.lastZ, this.lastHeading);
  }

  finish(alive: number, seconds: number): Fitness {
    if (this.ticks === 0) return makeFitness(0, { progress: 0, forward: 0, turned: 0, straightTurn: 0, lifespan: 0, leaps: 0 });
    if (this.ticks % this.hz !== 0) this.closeWindow();
    const value = Math.max(0, this.credit) + SURVIVAL_CREDIT * alive;
    return makeFitness(value, {
      progress: this.credit, forward: this.forward, turned: this.turned, straightTurn: this.straightTurn,
      lifespan: alive, leaps: this.leap.leaps, scheduled: seconds,
    });
  }
}

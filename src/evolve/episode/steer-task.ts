/**
 * Walk and steer (task `walk_steer`, a walker): the walker is driven the way a steered turn drives
 * it on the page (drive/steering.ts): its heading frame turns at STEER_RATE rad/s while a turn is
 * commanded (ControlLoop's `steer`; a set should steer it at that rate), and it is rewarded for following.
 *
 * The commands are a schedule drawn from the episode seed (a stream of its own, 'STER'): first
 * straight for 0-3 s (a person presses W before A or D, or D at once), then segments of 2-5 whole
 * seconds, each straight (0.2) or a turn, the turns alternating left and right (the first either
 * way), so that an episode asks for both. Segments are whole seconds, so every 1 s credit window
 * has one command:
 *   straight  forward progress along the heading at the window's start (capped, as walk's), less
 *             the heading change (rad): walk straight when no turn is asked;
 *   turning   the heading change in the commanded direction (capped at TURN_WINDOW_CAP rad, a turn
 *             the wrong way counts against), plus half the forward progress: turning while
 *             walking on is what a person sees on the page.
 * The turns are credited at the worse direction's rate: STEER_TURN_WEIGHT x (turning windows) x
 * min(left turn per window, right turn per window), so a walker is as good as its worse turn (one
 * that turns one way only earns little; measured: the handover walker follows left at 0.24-0.31
 * rad/s and right at 0.18-0.24, and a first run crediting the sum learnt left only).
 * A window with a leap (LeapWatch) earns nothing positive; survival earns SURVIVAL_CREDIT per second.
 * Why a task of its own: a walker that merely holds its heading follows a turning frame at 0.2-0.3
 * rad/s (measured on the handover walker), below the 0.5 rad/s a turn should reach.
 */
import { Rng, deriveSeed } from '../../core/rng.js';
import { cos, sin } from '../../core/det-math.js';
import { makeFitness, type Fitness } from './fitness.js';
import { LeapWatch, SURVIVAL_CREDIT, TURN_WINDOW_CAP, WALK_WINDOW_CAP, headingStep, type TaskTracker, type TickView } from './tasks.js';

/**
 * Commanded turn rate (rad/s) of the schedule's turns: the rate a set should steer this walker at.
 * 3, not 1: the frame starts afresh at each change of command, and at 1 rad/s the commanded heading
 * needs 1.6 s to reach the input's saturation, so most of a 2-5 s turn was ramp, which the page's
 * walker hardly follows (a first run at 1 rad/s, training/walk-steer-s1, did not turn faster in 35
 * generations; its champion's median draw turned 0.03 and 0.13 rad per window).
 */
export const STEER_RATE = 3;
/**
 * Rules 5: a commanded turn holds the heading input at this lead (rad, + left) instead, beyond the
 * +-HEADING_RANGE (pi/2) a real heading error shows, so a turn command is distinct from being off
 * course. Measured before training it (scripts/steer-check.mts --lead): the page's walker turned
 * left 0.36-0.45 rad/s at lead 3 without a fall, right 0.23-0.30 at lead 1.5 and fell at 2.5-3.
 */
export const STEER_LEAD = 3;
/** Credit per radian turned the commanded way (a unit of walking is worth 1): turning, not walking, is what this task adds. */
export const STEER_TURN_WEIGHT = 4;

/** Per whole second of the candidate's part, the command: +1 left, -1 right, 0 straight. */
export function steerSchedule(seed: number, seconds: number): Int8Array {
  const n = Math.ceil(seconds);
  const out = new Int8Array(n);
  const rng = new Rng(deriveSeed(seed, 0x53544552)); // 'STER'
  let k = Math.floor(rng.uniform(0, 4)); // straight first for 0-3 s (a D from standing turns at once)
  let turn = rng.uniform(0, 1) < 0.5 ? 1 : -1;
  while (k < n) {
    const len = 2 + Math.floor(rng.uniform(0, 4)); // 2-5 s
    const straight = rng.uniform(0, 1) < 0.2;
    const c = straight ? 0 : turn;
    if (!straight) turn = -turn;
    for (let i = k; i < Math.min(n, k + len); i++) out[i] = c;
    k += len;
  }
  return out;
}

export class SteerTracker implements TaskTracker {
  private ticks = 0;
  private credit = 0;
  /** Per direction (left, right): turning windows and their summed turn credit (rad). */
  private readonly turnWindows = [0, 0];
  private readonly turnCredit = [0, 0];
  private turned = 0; private straightTurn = 0; private forward = 0;
  private lastHeading = 0;
  private x0 = 0; private z0 = 0; private h0 = 0; private turn0 = 0;
  private lastX = 0; private lastZ = 0;
  private readonly leap: LeapWatch;
  private readonly commands: Int8Array;

  constructor(private readonly hz: number, seed: number, seconds: number, leapRule: boolean, leapFloor: number, private readonly heldLead = false) {
    this.leap = new LeapWatch(leapRule, leapFloor);
    this.commands = steerSchedule(seed, seconds);
  }

  /** The commanded steering (rad/s, + left) for candidate control tick `t`. */
  steerAt(t: number): number {
    return this.heldLead ? 0 : STEER_RATE * (this.commands[Math.floor(t / this.hz)] ?? 0);
  }

  /** Rules 5: the held heading input (rad, + left) for candidate control tick `t`; 0 when going straight. */
  leadAt(t: number): number {
    return this.heldLead ? STEER_LEAD * (this.commands[Math.floor(t / this.hz)] ?? 0) : 0;
  }

  tick(v: TickView): void {
    this.leap.tick(v.y);
    if (this.ticks > 0) this.turned += headingStep(this.lastHeading, v.heading);
    else this.openWindow(v.x, v.z, v.heading);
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
    } else w = 0.5 * step;
    this.forward += step;
    const leapt = this.leap.closeWindow();
    this.credit += leapt ? Math.min(0, w) : w;
    if (c !== 0) {
      const turn = Math.max(-TURN_WINDOW_CAP, Math.min(TURN_WINDOW_CAP, c * dh));
      const d = c > 0 ? 0 : 1;
      this.turnWindows[d]++;
      this.turnCredit[d] += leapt ? Math.min(0, turn) : turn;
    }
    this.openWindow(this.lastX, this.lastZ, this.lastHeading);
  }

  finish(alive: number, seconds: number): Fitness {
    if (this.ticks === 0) return makeFitness(0, { progress: 0, forward: 0, turned: 0, straightTurn: 0, turnLeft: 0, turnRight: 0, lifespan: 0, leaps: 0 });
    if (this.ticks % this.hz !== 0) this.closeWindow();
    const [wl, wr] = this.turnWindows;
    const rates = [wl ? this.turnCredit[0] / wl : null, wr ? this.turnCredit[1] / wr : null].filter((r): r is number => r !== null);
    const worse = rates.length ? Math.min(...rates) : 0;
    const progress = this.credit + STEER_TURN_WEIGHT * (wl + wr) * worse;
    const value = Math.max(0, progress) + SURVIVAL_CREDIT * alive;
    return makeFitness(value, {
      progress, forward: this.forward, turned: this.turned, straightTurn: this.straightTurn,
      turnLeft: wl ? this.turnCredit[0] / wl : 0, turnRight: wr ? this.turnCredit[1] / wr : 0,
      lifespan: alive, leaps: this.leap.leaps, scheduled: seconds,
    });
  }
}

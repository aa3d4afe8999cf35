/**
 * Tasks: what a controller is rewarded for. Each task watches the episode tick
 * by tick (after physics) and turns what it saw into a Fitness at the end.
 *
 * Walk. The paper names the exploit: throwing itself forward from the start
 * pose wins 4-5 units, then dominates. So progress is counted per 1 s window
 * and each window's credit is capped (WALK_WINDOW_CAP units), and the episode
 * stops at a fall: only sustained walking adds up. Lateral drift is subtracted,
 * and each second survived earns a little (SURVIVAL_CREDIT). A window in which
 * the sternum rose above LEAP_FACTOR times its starting height earns nothing:
 * with strong motors evolution otherwise finds leaping and cartwheeling long
 * before walking (measured: the session-1 walkers threw the sternum to 10 units).
 *
 * Stand. Rewarded for surviving (lifespan), staying where it started (drift of
 * the sternum), keeping still (path length of the sternum) and balanced
 * (sternum up-axis against world up) at standing height.
 *
 * Turn left / right. Heading change in the commanded direction per window
 * (capped the same way, leaps earning nothing), while upright; translation is
 * not penalised.
 *
 * Stand after walk / walk after stand (the tandem of the paper's section 3.3).
 * Evaluated after a lead-in by the other controller (EvalRequest.lead), from
 * wherever it left the spider. The stand (walk) fitness, plus a response
 * credit for each of the paper's thresholds after a switch: speed below 1 and
 * below 0.1 (above 0.5 and above 1.5). A threshold reached t s after the
 * handover earns RESPONSE_CREDIT / (1 + t / paper's time), so matching the
 * paper earns half; never reached earns 0; the sum is scaled by the fraction of
 * the episode survived, so falling over to stop is not a fast stop. Speed is
 * measured as `arachne switch` measures it (SpeedMeter), over the candidate's
 * own ticks only: no response counts before a whole window (1/6 s) is seen.
 * Starting to walk counts forward speed only (+z), so lunging backward or
 * sideways earns no response credit; stopping counts any horizontal motion.
 *
 * Stop after walk (session 23): a stander scored mostly on how soon it brings the walker to a stop,
 * the drive test's stop time (speed below 0.1 over the meter's window): STOP_CREDIT x (1 - t /
 * STOP_HORIZON) for a stop t s after the handover (0 at STOP_HORIZON or never), scaled by the
 * fraction survived, plus the stand fitness, which pays for keeping still afterwards. Why: in
 * stand_after_walk a stop 0.5 s sooner is worth about 0.1 against stand scores of 3-4, so the
 * evolved standers slid less but stopped later than the rest pose (session 22), and issue 9 asks
 * for the stop within 1 s at the 95th percentile.
 *
 * Walk and steer: a walker following a commanded heading that turns (steer-task.ts).
 *
 * The task names and the rules versions are in task-registry.ts (re-exported here).
 */
import { TASK_RULES, isTaskRules, TASK_RULES_VERSIONS, type TaskName, type TaskRules } from './task-registry.js';
export * from './task-registry.js';
import type { Fitness } from './fitness.js';
import { makeFitness } from './fitness.js';
import { cos, hypot2, hypot3, sin } from '../../core/det-math.js';
import { PAPER_RESPONSE_TIMES, RESPONSE_THRESHOLDS, STOP_BELOW, SpeedMeter, crossed, thresholdLabel } from './response-times.js';
import { SteerTracker } from './steer-task.js';

/** Units of forward credit a 1 s window can earn at most (a lunge cannot earn more than this once). */
export const WALK_WINDOW_CAP = 2;
/**
 * Credit per second survived. Random controllers mostly fall or drift backward,
 * so without it a whole early population scores 0 and selection is blind; at
 * 0.1 a full 10 s upright is worth 1 unit of walking, so walking still wins.
 */
export const SURVIVAL_CREDIT = 0.1;
/** A window whose sternum height exceeded this times the starting height is a leap, not a step: no credit. */
export const LEAP_FACTOR = 2;
/** Rules 3: a sternum below this height (units) is never a leap; the session-1 leapers reached 10, clamped ones 1.5. */
export const LEAP_HEIGHT = 2.5;

/** Radians of heading credit a 1 s window can earn at most. */
export const TURN_WINDOW_CAP = 1.5;
/** Credit per response threshold reached at once (half of it at the paper's time). */
export const RESPONSE_CREDIT = 1;
/** stop_after_walk: the credit of a stop at once, falling linearly to 0 at STOP_HORIZON seconds. */
export const STOP_CREDIT = 8;
export const STOP_HORIZON = 2;

/** What a task sees each control tick. */
export interface TickView {
  /** Sternum centre of mass (engine frame: +x left, +y up, +z forward). */
  x: number; y: number; z: number;
  /** Sternum velocity. */
  vx: number; vy: number; vz: number;
  /** Sternum heading (yaw, rad) and its local up axis' world y component (1 = level). */
  heading: number;
  upright: number;
}

export interface TaskTracker {
  /** Called once per control tick after physics. */
  tick(v: TickView): void;
  /** Fitness at the end; `alive` seconds survived of `seconds` scheduled. */
  finish(alive: number, seconds: number): Fitness;
  /** A task that steers (steer-task.ts): the commanded steering (rad/s, + left) at candidate control tick t. */
  steerAt?(t: number): number;
  /** A task that commands a held heading (steer-task.ts, rules 5): the heading input's value (rad, + left; 0: none) at candidate control tick t. */
  leadAt?(t: number): number;
}

/** `seed` and `seconds` (the episode's) draw walk_steer's commands; the other tasks ignore them. */
export function createTracker(task: TaskName, hz: number, rules: TaskRules = TASK_RULES, seed = 0, seconds = 10): TaskTracker {
  if (!isTaskRules(rules)) throw new RangeError(`unknown task rules version ${String(rules)} (known: ${TASK_RULES_VERSIONS.join(', ')})`);
  const leapRule = rules >= 2;
  const leapFloor = rules >= 3 ? LEAP_HEIGHT : 0;
  const ownFrame = rules >= 4;
  switch (task) {
    case 'walk': return new WalkTracker(hz, leapRule, leapFloor, ownFrame);
    case 'stand': return new StandTracker(hz);
    case 'turn_left': return new TurnTracker(hz, +1, leapRule, leapFloor);
    case 'turn_right': return new TurnTracker(hz, -1, leapRule, leapFloor);
    case 'stand_after_walk': return new ResponseTracker(new StandTracker(hz), hz, 'walk->stand', false);
    case 'walk_after_stand': return new ResponseTracker(new WalkTracker(hz, leapRule, leapFloor, ownFrame), hz, 'stand->walk', ownFrame);
    case 'walk_steer': return new SteerTracker(hz, seed, seconds, leapRule, leapFloor, rules >= 5);
    case 'stop_after_walk': return new StopTracker(new StandTracker(hz), hz);
  }
}

/** Term name of a response time: 'below 0.1' -> 'toBelow0_1'. Seconds after the handover, -1 when not reached. */
export function responseTerm(label: string): string {
  const [kind, value] = label.split(' ');
  return `to${kind[0].toUpperCase()}${kind.slice(1)}${value.replace('.', '_')}`;
}

/**
 * The frame a walk is measured in: forward is the world's +z, or with `own` (rules 4) the heading
 * of the first tick it sees. forward() and side() are a position's coordinates in it (with +z
 * forward they are v.z and v.x, to the bit).
 */
class WalkingFrame {
  private fx = 0; private fz = 1;
  private seen = false;
  constructor(private readonly own: boolean) {}
  /** Call once per tick before reading coordinates; the first call fixes the frame. */
  see(v: TickView): void {
    if (!this.seen && this.own) { this.fx = sin(v.heading); this.fz = cos(v.heading); }
    this.seen = true;
  }
  forward(v: TickView): number { return this.own ? v.x * this.fx + v.z * this.fz : v.z; }
  side(v: TickView): number { return this.own ? v.x * this.fz - v.z * this.fx : v.x; }
}

/** Wraps a task's tracker with the response credit (see the header). */
class ResponseTracker implements TaskTracker {
  private readonly meter = new SpeedMeter();
  private readonly thresholds: { below?: number; above?: number }[];
  private readonly labels: string[];
  private readonly times: (number | null)[];
  private ticks = 0;
  private readonly frame: WalkingFrame;
  constructor(private readonly inner: TaskTracker, private readonly hz: number, private readonly key: 'walk->stand' | 'stand->walk', ownFrame: boolean) {
    this.frame = new WalkingFrame(ownFrame);
    this.thresholds = RESPONSE_THRESHOLDS[key];
    this.labels = this.thresholds.map(thresholdLabel);
    this.times = this.thresholds.map(() => null);
  }
  tick(v: TickView): void {
    this.inner.tick(v);
    this.frame.see(v);
    this.ticks++;
    // Forward speed is measured along the walking frame's forward.
    this.meter.push(this.frame.side(v), this.frame.forward(v));
    if (!this.meter.full) return;
    const speed = this.key === 'stand->walk' ? this.meter.forwardSpeed(this.hz) : this.meter.speed(this.hz);
    for (let i = 0; i < this.thresholds.length; i++) {
      // Counted like switchResponses: the first tick after the handover is 0 s.
      if (this.times[i] === null && crossed(this.thresholds[i], speed)) this.times[i] = (this.ticks - 1) / this.hz;
    }
  }
  finish(alive: number, seconds: number): Fitness {
    const base = this.inner.finish(alive, seconds);
    const survived = seconds > 0 ? Math.min(1, alive / seconds) : 0;
    const terms: Record<string, number> = { ...base.terms, base: base.value };
    let credit = 0;
    for (let i = 0; i < this.labels.length; i++) {
      const t = this.times[i];
      if (t !== null) credit += RESPONSE_CREDIT / (1 + t / PAPER_RESPONSE_TIMES[`${this.key} ${this.labels[i]}`]);
      terms[responseTerm(this.labels[i])] = t ?? -1;
    }
    terms.response = credit * survived;
    return makeFitness(base.value + credit * survived, terms);
  }
}

/** stop_after_walk (see the header): the stand fitness plus the stop credit. */
class StopTracker implements TaskTracker {
  private readonly meter = new SpeedMeter();
  private ticks = 0;
  private stopAt: number | null = null;
  constructor(private readonly inner: TaskTracker, private readonly hz: number) {}
  tick(v: TickView): void {
    this.inner.tick(v);
    this.ticks++;
    this.meter.push(v.x, v.z);
    // As ResponseTracker counts: the first tick after the handover is 0 s, and only a whole window counts.
    if (this.stopAt === null && this.meter.full && this.meter.speed(this.hz) < STOP_BELOW) this.stopAt = (this.ticks - 1) / this.hz;
  }
  finish(alive: number, seconds: number): Fitness {
    const base = this.inner.finish(alive, seconds);
    const survived = seconds > 0 ? Math.min(1, alive / seconds) : 0;
    const credit = this.stopAt === null ? 0 : STOP_CREDIT * Math.max(0, 1 - this.stopAt / STOP_HORIZON);
    return makeFitness(base.value + credit * survived, { ...base.terms, base: base.value, toBelow0_1: this.stopAt ?? -1, stop: credit * survived });
  }
}

class WalkTracker implements TaskTracker {
  private ticks = 0;
  private x0 = NaN; private z0 = NaN;
  private windowStart = NaN;
  private credit = 0;
  private lastZ = 0; private lastX = 0;
  private maxLateral = 0;
  private readonly leap: LeapWatch;
  private readonly frame: WalkingFrame;
  /** `ownFrame` (rules 4): forward is the sternum's heading at the first tick, not the world's +z. */
  constructor(private readonly hz: number, leapRule: boolean, leapFloor: number, ownFrame: boolean) {
    this.leap = new LeapWatch(leapRule, leapFloor);
    this.frame = new WalkingFrame(ownFrame);
  }
  tick(v: TickView): void {
    this.frame.see(v);
    const z = this.frame.forward(v);
    const x = this.frame.side(v);
    if (this.ticks === 0) { this.x0 = x; this.z0 = z; this.windowStart = z; }
    this.leap.tick(v.y);
    this.ticks++;
    this.lastZ = z; this.lastX = x;
    this.maxLateral = Math.max(this.maxLateral, Math.abs(x - this.x0));
    if (this.ticks % this.hz === 0) this.closeWindow();
  }
  private closeWindow(): void {
    const step = Math.max(-WALK_WINDOW_CAP, Math.min(WALK_WINDOW_CAP, this.lastZ - this.windowStart));
    this.credit += this.leap.closeWindow() ? Math.min(0, step) : step;
    this.windowStart = this.lastZ;
  }
  finish(alive: number, seconds: number): Fitness {
    if (this.ticks === 0) return makeFitness(0, { distance: 0, progress: 0, lateral: 0, lifespan: 0, leaps: 0 });
    if (this.ticks % this.hz !== 0) this.closeWindow();
    const distance = this.lastZ - this.z0;
    const value = Math.max(0, this.credit - this.maxLateral) + SURVIVAL_CREDIT * alive;
    return makeFitness(value, { distance, progress: this.credit, lateral: this.maxLateral, lifespan: alive, leaps: this.leap.leaps, scheduled: seconds });
  }
}

class StandTracker implements TaskTracker {
  private ticks = 0;
  private x0 = 0; private z0 = 0; private y0 = 0;
  private path = 0;
  private px = 0; private py = 0; private pz = 0;
  private uprightSum = 0;
  private heightSum = 0;
  private drift = 0;
  constructor(private readonly hz: number) {}
  tick(v: TickView): void {
    if (this.ticks === 0) { this.x0 = v.x; this.y0 = v.y; this.z0 = v.z; this.px = v.x; this.py = v.y; this.pz = v.z; }
    this.ticks++;
    this.path += hypot3(v.x - this.px, v.y - this.py, v.z - this.pz);
    this.px = v.x; this.py = v.y; this.pz = v.z;
    this.uprightSum += Math.max(0, v.upright);
    this.heightSum += Math.min(1, Math.max(0, v.y / Math.max(this.y0, 1e-6)));
    this.drift = hypot2(v.x - this.x0, v.z - this.z0);
  }
  finish(alive: number, seconds: number): Fitness {
    if (this.ticks === 0) return makeFitness(0, { lifespan: 0, drift: 0, path: 0, upright: 0, height: 0 });
    const upright = this.uprightSum / this.ticks;
    const height = this.heightSum / this.ticks;
    const stillness = 1 / (1 + this.drift + 0.5 * this.path);
    const value = alive * stillness * upright * height;
    return makeFitness(value, { lifespan: alive, drift: this.drift, path: this.path, upright, height, stillness, scheduled: seconds });
  }
}

class TurnTracker implements TaskTracker {
  private ticks = 0;
  private lastHeading = 0;
  private turned = 0; // unwrapped heading change, signed by direction
  private windowStart = 0;
  private credit = 0;
  private uprightSum = 0;
  private readonly leap: LeapWatch;
  constructor(private readonly hz: number, private readonly direction: 1 | -1, leapRule: boolean, leapFloor: number) { this.leap = new LeapWatch(leapRule, leapFloor); }
  tick(v: TickView): void {
    this.leap.tick(v.y);
    if (this.ticks > 0) this.turned += this.direction * headingStep(this.lastHeading, v.heading);
    this.lastHeading = v.heading;
    this.ticks++;
    this.uprightSum += Math.max(0, v.upright);
    if (this.ticks % this.hz === 0) this.closeWindow();
  }
  private closeWindow(): void {
    const turn = Math.max(-TURN_WINDOW_CAP, Math.min(TURN_WINDOW_CAP, this.turned - this.windowStart));
    this.credit += this.leap.closeWindow() ? Math.min(0, turn) : turn;
    this.windowStart = this.turned;
  }
  finish(alive: number, seconds: number): Fitness {
    if (this.ticks === 0) return makeFitness(0, { turned: 0, progress: 0, upright: 0, lifespan: 0, leaps: 0 });
    if (this.ticks % this.hz !== 0) this.closeWindow();
    const upright = this.uprightSum / this.ticks;
    const value = Math.max(0, this.credit) * upright + SURVIVAL_CREDIT * alive;
    return makeFitness(value, { turned: this.turned, progress: this.credit, upright, lifespan: alive, leaps: this.leap.leaps, scheduled: seconds });
  }
}

/** The heading change from one tick to the next (rad), unwrapped across +-pi. */
export function headingStep(from: number, to: number): number {
  let d = to - from;
  if (d > Math.PI) d -= 2 * Math.PI;
  else if (d < -Math.PI) d += 2 * Math.PI;
  return d;
}

/**
 * Watches for a leap: the sternum above LEAP_FACTOR x its first height during the open credit
 * window (1 s). Disabled (rules 1), it still counts leaps but never withholds credit.
 */
export class LeapWatch {
  private y0 = NaN;
  private high = false;
  leaps = 0;
  /** `floor`: heights up to this are never a leap (rules 3; 0 before). */
  constructor(private readonly enforced: boolean, private readonly floor: number) {}
  tick(y: number): void {
    if (Number.isNaN(this.y0)) this.y0 = y;
    if (y > Math.max(LEAP_FACTOR * this.y0, this.floor)) this.high = true;
  }
  /** Ends a window: true if it contained a leap (then counted). */
  closeWindow(): boolean {
    const leapt = this.high;
    this.high = false;
    if (leapt) this.leaps++;
    return leapt && this.enforced;
  }
}

/**
 * One episode: preparation, an optional lead-in, then `seconds` of control at
 * 60 Hz (ControlLoop ticks), the task tracker watching the sternum after
 * physics. A fall ends the episode (unless the caller asks to keep going, as
 * the switching experiment does).
 *
 * Lead-in. Another controller drives first for `lead.seconds` (after a chain
 * of earlier ones, `lead.before`, when given), then the candidate takes over
 * with nothing reset (previous outputs and the oscillator clock carry on,
 * exactly as SpiderDriver switches). The tracker, the distance
 * and `fellAt` cover the candidate's part only; `seconds` is the candidate's.
 * A lead that falls is not the candidate's fault: the episode is run again
 * from the reset with the lead-in cut to LEAD_FALL_MARGIN s before the lead's
 * fall (physics is deterministic, so the rerun is the same trajectory, stopped
 * while still up); the terms record `leadFell` 1 and the `leadSeconds` used.
 *
 * Stall stop (`stallSeconds`, off by default). Long episodes are how a walker
 * learns to keep walking: evolution finds gaits that run down soon after the
 * training episode ends (measured: trained on 10 s, one stops dead at 9 s; on
 * 20 s, at 23 s). But most of a long episode's simulation is then spent on
 * spiders standing still. With the stall stop, an episode ends once the sternum
 * has moved less than STALL_DISTANCE horizontally over the last `stallSeconds`
 * (checked at whole seconds): the rest would earn no progress, and a stalled
 * spider earns no more survival credit either. The terms record `stalledAt`.
 * Under task rules 3, a stall also when the motor outputs go flat: every joint
 * output within FLAT_OUTPUT_RANGE over each of the last `stallSeconds` whole seconds.
 *
 * Disturbances (`kicks`, off by default): robust training jolts the spider
 * during its episode. The build binds no impulse API, so a kick is what the
 * diagnosis found restarts a stopped gait and what a shove does to the legs:
 * every joint target offset by a uniform draw in +-strength for KICK_TICKS
 * ticks, at times drawn uniformly in [1 s, seconds - 1 s) from the episode
 * seed (a stream of its own, so kicks never change the start's noise).
 *
 * Handoff (`handoff`, off by default; handoff.ts): after the candidate's part a follower drives
 * for its seconds, without a reset, and scales the candidate's fitness by how far it got. The
 * result's fall, distance and ticks stay the candidate's; the hash is the world's at the end.
 * With `handoff.at` the candidate's part ends at that time instead (a person's key held for a
 * while, not the whole episode): it is scored as an episode of `at` seconds, scaled by seconds / at,
 * so that draws of different lengths score on one scale (what a tracker accumulates, per second).
 */
import { eulerAngles, type Oscillator } from '../../sim/sensors.js';
import { POSE_FLOATS, VELOCITY_FLOATS, upAxisY, type SpiderWorld } from '../../sim/world.js';
import { ACTUATED_JOINTS } from '../../sim/model.js';
import { TASK_RULES, createTracker, type TaskName, type TaskRules, type TickView } from './tasks.js';
import { makeFitness, type Fitness } from './fitness.js';
import { ControlLoop, type Phenome } from './control-loop.js';
import { Rng, deriveSeed } from '../../core/rng.js';
import { hypot2 } from '../../core/det-math.js';
import { JOINT_SLOT } from '../../sim/sensors.js';
import { MIN_HANDOFF_AT, handoffScore } from './handoff.js';

export type { Phenome } from './control-loop.js';

/** Seconds before a lead's fall at which a rerun hands over to the candidate. */
export const LEAD_FALL_MARGIN = 0.5;
/** Units the sternum must move horizontally per `stallSeconds` not to count as stalled. */
export const STALL_DISTANCE = 0.1;
/** A second whose joint outputs each stayed within this range counts as flat (rad-free units of half range). */
export const FLAT_OUTPUT_RANGE = 0.01;
/** Ticks a kick lasts (1/12 s). */
export const KICK_TICKS = 5;

/** Disturbances during an episode (see the header). */
export interface Kicks {
  count: number;
  /** Joint-target offset bound, in units of the joint's half range. */
  strength: number;
}

export interface ControllerIO {
  oscillator: Oscillator;
}

/** A controller that drives before the candidate. */
export interface LeadSegment {
  phenome: Phenome;
  oscillator: Oscillator;
  /** How long it drives (s); rounded to control ticks. */
  seconds: number;
}

/** The controller that takes over after the candidate (handoff.ts), with its score's weight and speed. */
export interface HandoffSegment extends LeadSegment {
  weight: number;
  speed: number;
  /** Seconds into the candidate's part at which the follower takes over (<= the episode's seconds); absent: at its end. */
  at?: number;
}

/** The controller that drives before the candidate, after an optional chain of earlier ones. */
export interface LeadIn extends LeadSegment {
  /** Controllers that drive first, in order, each handing over without a reset; absent: none. */
  before?: LeadSegment[];
}

export interface EpisodeOptions {
  task: TaskName;
  /** Task rules version (tasks.ts); default the current one. */
  rules?: TaskRules;
  seconds: number;
  seed: number;
  io: ControllerIO;
  lead?: LeadIn;
  /** A follower after the candidate's part, scoring the handover (see the header); absent: none. */
  handoff?: HandoffSegment;
  /** End the episode once the sternum moved < STALL_DISTANCE over this many whole seconds (0 or absent: never). */
  stallSeconds?: number;
  /** Jolts during the candidate's part (see the header); absent: none. */
  kicks?: Kicks;
  /** Keep stepping after a fall (the tracker stops counting at the fall either way). */
  continueAfterFall?: boolean;
  /** Called after every control tick of the candidate (for recording traces). */
  onTick?: (world: SpiderWorld, outputs: Float64Array) => void;
}

export interface EpisodeResult {
  fitness: Fitness;
  fell: boolean;
  /** Seconds into the candidate's control phase at which it fell, or null. */
  fellAt: number | null;
  /** Seconds into the candidate's control phase of the first vital-part contact (whatever the fall rule), or null. */
  touchedAt: number | null;
  /** Sternum displacement along the forward axis (z) over the candidate's control phase. */
  distance: number;
  /** Physics produced a non-finite state: the episode is void (fitness 0). */
  nan: boolean;
  /** The candidate's control ticks. */
  ticks: number;
  hash: string;
}

/** Re-usable per-episode buffers and the sternum view, so the tick loop allocates nothing. */
export class EpisodeRunner {
  private readonly loop = new ControlLoop();
  private readonly euler = new Float64Array(3);
  /** The stall stop's ring of sternum (x, z) at whole seconds; grown when a longer stop asks for it. */
  private stallRing = new Float64Array(0);
  private readonly outMin = new Float64Array(ACTUATED_JOINTS);
  private readonly outMax = new Float64Array(ACTUATED_JOINTS);

  /** Kick start ticks (sorted) and their 40 offsets each, from the episode seed's own stream. */
  private planKicks(k: Kicks, seed: number, total: number, hz: number): { at: number[]; offsets: Float64Array[] } {
    if (!(Number.isInteger(k.count) && k.count >= 0 && k.count <= 1000) || !(k.strength >= 0 && k.strength <= 2)) {
      throw new RangeError(`kicks: count must be a whole number in [0, 1000] and strength in [0, 2] (got ${k.count}, ${k.strength})`);
    }
    const rng = new Rng(deriveSeed(seed, 0x4b49434b)); // 'KICK'
    const lo = hz;
    const hi = Math.max(lo + 1, total - hz);
    const at = Array.from({ length: k.count }, () => lo + Math.floor(rng.uniform(0, hi - lo))).sort((a, b) => a - b);
    const offsets = at.map(() => Float64Array.from({ length: ACTUATED_JOINTS }, () => rng.uniform(-k.strength, k.strength)));
    return { at, offsets };
  }

  run(world: SpiderWorld, phenome: Phenome, opts: EpisodeOptions): EpisodeResult {
    const hz = world.params.controlHz;
    // The chain, then the lead: each segment's ticks, computed once for the run and its rerun.
    const segments = opts.lead ? [...(opts.lead.before ?? []), opts.lead].map((g) => ({ g, ticks: Math.max(0, Math.round(g.seconds * hz)) })) : [];
    let leadTicks = segments.reduce((n, x) => n + x.ticks, 0);
    let leadFell = 0;
    const leadFallTick = this.start(world, opts, segments, leadTicks);
    if (leadFallTick >= 0) {
      leadFell = 1;
      leadTicks = Math.max(0, leadFallTick - Math.round(LEAD_FALL_MARGIN * hz));
      this.start(world, opts, segments, leadTicks);
    }
    // A handoff at a drawn time ends the candidate's part there (handoff.ts); its score is then a rate.
    const own = opts.handoff?.at ?? opts.seconds;
    if (!(own >= MIN_HANDOFF_AT || own === opts.seconds) || own > opts.seconds) throw new RangeError(`handoff at must be in [${MIN_HANDOFF_AT}, ${opts.seconds}] s (got ${own})`);
    const tracker = createTracker(opts.task, hz, opts.rules, opts.seed, own);
    const total = Math.round(own * hz);
    const s = world.model.sternum * POSE_FLOATS;
    const view: TickView = { x: 0, y: 0, z: 0, vx: 0, vy: 0, vz: 0, heading: 0, upright: 1 };
    const z0 = world.poses[s + 2];
    let aliveTicks = 0;
    let zAtStop = z0;
    const stall = opts.stallSeconds ?? 0;
    if (!(Number.isInteger(stall) && stall >= 0)) throw new RangeError(`stallSeconds must be a whole number of seconds >= 0 (got ${stall})`);
    // Sternum (x, z) at the last stall + 1 whole seconds, a ring; second 0 is the start.
    if (stall > 0 && this.stallRing.length < 2 * (stall + 1)) this.stallRing = new Float64Array(2 * (stall + 1));
    const ring = stall > 0 ? this.stallRing : null;
    if (ring) { ring[0] = world.poses[s]; ring[1] = z0; }
    let stalledAt = -1;
    const kicks = opts.kicks && opts.kicks.count > 0 ? this.planKicks(opts.kicks, opts.seed, total, hz) : null;
    let kickIndex = 0;
    // Per joint output, its range over the current whole second, and the count of flat seconds in a row.
    this.outMin.fill(Infinity); this.outMax.fill(-Infinity);
    let flatSeconds = 0;
    const flatStall = (opts.rules ?? TASK_RULES) >= 3;
    for (let t = 0; t < total && !world.nan; t++) {
      let kick: Float64Array | null = null;
      if (kicks) {
        while (kickIndex < kicks.at.length && t >= kicks.at[kickIndex] + KICK_TICKS) kickIndex++;
        if (kickIndex < kicks.at.length && t >= kicks.at[kickIndex]) kick = kicks.offsets[kickIndex];
      }
      this.loop.tick(world, phenome, opts.io.oscillator, kick, tracker.steerAt ? tracker.steerAt(t) : 0, tracker.leadAt ? tracker.leadAt(t) : 0);
      if (world.nan) break;
      if (ring) {
        const o = this.loop.outputs;
        for (let j = 0; j < ACTUATED_JOINTS; j++) {
          const v = o[JOINT_SLOT + j];
          if (v < this.outMin[j]) this.outMin[j] = v;
          if (v > this.outMax[j]) this.outMax[j] = v;
        }
      }
      opts.onTick?.(world, this.loop.outputs);
      if (world.fell && aliveTicks === t) {
        // The tracker saw up to the fall; the episode stops unless asked to go on.
        if (!opts.continueAfterFall) break;
        continue;
      }
      if (world.fell) continue;
      aliveTicks = t + 1;
      this.fillView(world, view, s);
      zAtStop = view.z;
      tracker.tick(view);
      if (ring && (t + 1) % hz === 0) {
        const k = (t + 1) / hz;
        const now = 2 * (k % (stall + 1));
        ring[now] = view.x; ring[now + 1] = view.z;
        const then = 2 * ((k + 1) % (stall + 1)); // second k - stall
        if (k >= stall && hypot2(view.x - ring[then], view.z - ring[then + 1]) < STALL_DISTANCE) { stalledAt = k; break; }
        let flat = flatStall;
        for (let j = 0; j < ACTUATED_JOINTS && flat; j++) flat = this.outMax[j] - this.outMin[j] < FLAT_OUTPUT_RANGE;
        flatSeconds = flat ? flatSeconds + 1 : 0;
        this.outMin.fill(Infinity); this.outMax.fill(-Infinity);
        if (flatSeconds >= stall) { stalledAt = k; break; }
      }
    }
    const alive = aliveTicks / hz;
    let fitness = world.nan ? tracker.finish(0, own) : tracker.finish(alive, own);
    if (own !== opts.seconds) fitness = makeFitness(fitness.value * (opts.seconds / own), { ...fitness.terms, handoffAt: own });
    if (opts.lead) fitness = makeFitness(fitness.value, { ...fitness.terms, leadSeconds: leadTicks / hz, leadFell });
    if (ring) fitness = makeFitness(fitness.value, { ...fitness.terms, stalledAt });
    // The candidate's own outcome, before a follower moves the world on.
    const fell = world.fell;
    const fellAt = fell ? (world.fellAtTick - leadTicks) / hz : null;
    const touchedAt = world.touchedAtTick >= leadTicks ? (world.touchedAtTick - leadTicks) / hz : null;
    const ticks = world.controlTicks - leadTicks;
    if (opts.handoff && !world.nan) fitness = this.handoff(world, opts.handoff, fitness, fell, s);
    return {
      fitness: world.nan ? { value: 0, terms: { ...fitness.terms, nan: 1 } } : fitness,
      fell, fellAt, touchedAt,
      distance: zAtStop - z0,
      nan: world.nan,
      ticks,
      hash: world.nan ? 'nan' : world.hash(),
    };
  }

  /** Runs the follower (unless the candidate fell) and scales `fitness` by its score (handoff.ts). */
  private handoff(world: SpiderWorld, h: HandoffSegment, fitness: Fitness, fell: boolean, s: number): Fitness {
    let distance = 0;
    let followerFell = 0;
    if (!fell) {
      const x0 = world.poses[s], z0 = world.poses[s + 2];
      const n = Math.round(h.seconds * world.params.controlHz);
      for (let t = 0; t < n && !world.nan && !world.fell; t++) this.loop.tick(world, h.phenome, h.oscillator);
      followerFell = world.fell ? 1 : 0;
      // A follower that breaks the physics voids the episode (fitness 0, as any NaN); its terms stay finite.
      distance = world.nan ? 0 : hypot2(world.poses[s] - x0, world.poses[s + 2] - z0);
    }
    const score = handoffScore(distance, h.seconds, h.speed, fell || followerFell === 1);
    return makeFitness(fitness.value * (1 - h.weight + h.weight * score), { ...fitness.terms, handoffSeconds: h.seconds, handoffDistance: distance, handoffFell: followerFell, handoffScore: score });
  }

  /**
   * Reset, preparation and `leadTicks` ticks of the lead-in (its chain, then the
   * lead). Returns the fall tick (control ticks at the fall) if it fell, else -1.
   */
  private start(world: SpiderWorld, opts: EpisodeOptions, segments: readonly { g: LeadSegment; ticks: number }[], leadTicks: number): number {
    world.reset(opts.seed);
    world.prepare();
    this.loop.reset();
    // Each segment for its own ticks, all within `leadTicks` (a rerun after a fall cuts it short).
    let left = leadTicks;
    for (const { g, ticks } of segments) {
      const n = Math.min(left, ticks);
      left -= n;
      for (let t = 0; t < n; t++) {
        this.loop.tick(world, g.phenome, g.oscillator);
        if (world.nan) return -1; // void: the candidate's part is skipped and the episode scores 0
        if (world.fell) return world.fellAtTick;
      }
    }
    return -1;
  }

  private fillView(world: SpiderWorld, v: TickView, s: number): void {
    const p = world.poses;
    const vel = world.velocities;
    const b = world.model.sternum * VELOCITY_FLOATS;
    v.x = p[s]; v.y = p[s + 1]; v.z = p[s + 2];
    v.vx = vel[b]; v.vy = vel[b + 1]; v.vz = vel[b + 2];
    const qx = p[s + 3], qy = p[s + 4], qz = p[s + 5], qw = p[s + 6];
    eulerAngles(qx, qy, qz, qw, this.euler);
    v.heading = this.euler[2];
    v.upright = upAxisY(qx, qy, qz, qw);
  }
}

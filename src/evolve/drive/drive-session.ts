/**
 * Driving the spider as the page does, shared by the page's live worker
 * (src/workers/live-worker.ts) and `arachne drive`, so both run the same
 * controllers in the same physics with the same switching:
 *
 * - the controllers are the genome files by name plus the built-in "rest" (every joint held at
 *   its rest angle), through one SpiderDriver: a switch resets nothing (driver.ts);
 * - the physics is the first file's recorded parameters, or the training physics (the defaults
 *   plus JSON_ORDER_TRAINING_SIM_PARAMS, the page's default);
 * - a key selects its controller; one already running (or already on its way), or not loaded,
 *   changes nothing; releasing a key changes nothing (a switch holds until the next key); a fall
 *   never stops the world;
 * - a bridged switch (transitions.ts) runs its `via` controller first, for whole control ticks;
 * - a steered turn (steering.ts) runs the walker with a turning commanded heading instead of a turner;
 *   one that steers only while walking does so when the walker runs (or a bridge is on its way to
 *   it) and runs the slot's turner otherwise; one that steers while moving runs the turner only
 *   from a stand or the rest pose. A steered walker switches as the walker does: its bridges are
 *   the walker's, and it runs under steeredName(slot) but shows as its slot.
 */
import { Rng, deriveSeed } from '../../core/rng.js';
import { JSON_ORDER_TRAINING_SIM_PARAMS, validateSimParams, type SimParams } from '../../sim/params.js';
import { eulerAngles } from '../../sim/sensors.js';
import { POSE_FLOATS, upAxisY, type SpiderWorld } from '../../sim/world.js';
import type { SpiderModel } from '../../sim/model.js';
import { buildPhenome } from '../hyperneat/controller.js';
import { SpiderDriver, type DriverController } from '../episode/driver.js';
import { restController } from '../episode/rest-phenome.js';
import { controllerSpecOf, type GenomeFile } from '../files/genome-file.js';
import { KEY_CONTROLLER, type Hold } from './drive-schedule.js';
import type { DriveTrace } from './drive-metrics.js';
import { findTransition, type Transition } from './transitions.js';
import { sharesTurner, steeredControllers, steeredName, type Steering } from './steering.js';

export const REST = 'rest';
/** The controllers under which the spider stands: a "moving" slot's key runs its turner only then (steering.ts). */
const STANDING: ReadonlySet<string> = new Set(['stand', REST]);

export interface NamedGenome {
  name: string;
  file: GenomeFile;
}

/** 'training': the defaults plus JSON_ORDER_TRAINING_SIM_PARAMS; 'file': the first genome file's recorded parameters. */
export type DrivePhysics = 'training' | 'file';

/**
 * The one physics for all the controllers (one spider runs them all). Every file's parameters are
 * checked, so a bad file is refused whichever physics is chosen. No controllers: the defaults.
 */
export function drivePhysics(list: readonly NamedGenome[], physics: DrivePhysics): SimParams {
  let sim: Partial<SimParams> | null = null;
  for (const c of list) {
    const checked = validateSimParams(c.file.params.sim);
    if (!checked.ok) throw new Error(`${c.name}: ${checked.errors.join('; ')}`);
    sim ??= physics === 'training' ? { ...JSON_ORDER_TRAINING_SIM_PARAMS } : checked.params;
  }
  const wanted = validateSimParams(sim ?? {});
  if (!wanted.ok) throw new Error(wanted.errors.join('; '));
  return wanted.params;
}

/** Decodes every file into a controller, by name ("rest" is reserved for the built-in one). */
export function driveControllers(list: readonly NamedGenome[]): Map<string, DriverController> {
  const out = new Map<string, DriverController>();
  for (const c of list) {
    if (c.name === REST) throw new Error('"rest" is the built-in rest pose; name the controller otherwise');
    const f = c.file;
    out.set(c.name, { phenome: buildPhenome(controllerSpecOf({ genome: f.cppn.genome, substrate: f.substrate, controller: f.controller })), oscillator: f.controller.oscillator });
  }
  return out;
}

/**
 * `controllers` with each of `slots` holding the built-in rest pose (a set's `"stand": "rest"`,
 * controller-set.ts): the key runs the same controller as a bridge's "rest", under the slot's name.
 */
export function withRestSlots(controllers: ReadonlyMap<string, DriverController>, slots: readonly string[], model: SpiderModel): Map<string, DriverController> {
  const out = new Map(controllers);
  for (const slot of slots) {
    if (out.has(slot)) throw new Error(`${slot}: both a genome file and the rest pose`);
    out.set(slot, restController(model));
  }
  return out;
}

export class DriveSession {
  private readonly driver: SpiderDriver;
  private readonly euler = [0, 0, 0];
  /** A bridge under way: `to` takes over after `ticksLeft` more control ticks. */
  private bridge: { to: string; ticksLeft: number; phase: number | undefined } | null = null;
  /** Slots that share their key with a turner ("walking", "moving"), by slot name. */
  private readonly withTurner = new Map<string, Steering>();
  /** Run names of steered walkers of such slots -> [their slot, the controller they steer]. */
  private readonly steeredRuns = new Map<string, [string, string]>();

  constructor(readonly world: SpiderWorld, controllers: ReadonlyMap<string, DriverController>, readonly transitions: readonly Transition[] = [],
    readonly steering: readonly Steering[] = []) {
    const all = new Map(controllers);
    for (const [name, c] of steeredControllers(steering, controllers)) all.set(name, c);
    for (const s of steering) {
      if (!sharesTurner(s) || !all.has(steeredName(s.slot))) continue;
      this.steeredRuns.set(steeredName(s.slot), [s.slot, s.controller]);
      if (controllers.has(s.slot)) this.withTurner.set(s.slot, s);
    }
    all.set(REST, restController(world.model));
    this.driver = new SpiderDriver(world, all);
  }

  /** What runs now under its own name (a steered walker of a slot that shares its turner: steeredName(slot)). */
  get running(): string { return this.driver.current ?? REST; }
  /** The controller running now (during a bridge: its `via`), a steered walker shown as its slot. */
  get active(): string { return this.shown(this.running); }
  /** The controller the last key asked for: `active`, or the one a bridge is on its way to. */
  get requested(): string { return this.shown(this.requestedRun); }
  /** `requested` under its own name (see running). */
  get requestedRun(): string { return this.bridge?.to ?? this.running; }
  private shown(name: string): string { return this.steeredRuns.get(name)?.[0] ?? name; }
  /** The controller `name` is for switching: a steered walker is its walker. */
  private asSwitched(name: string): string { return this.steeredRuns.get(name)?.[1] ?? name; }
  /** The loaded controllers, "rest" and the steered walkers of shared slots (shown as their slots) left out. */
  get names(): string[] { return this.driver.names.filter((n) => n !== REST && !this.steeredRuns.has(n)); }

  /** A fresh world (its preparation runs through tick()), with `active` selected (directly, no bridge). */
  reset(seed: number, active = this.running): void {
    this.driver.reset(seed);
    this.driver.use(active);
    this.bridge = null;
  }

  /**
   * The page's key press: false (nothing happens) if `name` is already requested or not loaded.
   * A bridge from the running controller to `name` whose `via` is loaded runs `via` first; a key
   * pressed during a bridge is a new request from the controller running then (pressing the
   * bridge's own `via` just keeps it).
   */
  use(name: string): boolean {
    const shared = this.withTurner.get(name);
    if (shared && this.steersNow(shared)) return this.steer(shared);
    // (A steered walker's run name is no key: it is reached through its slot.)
    if (name === this.requested || !(name === REST || this.names.includes(name))) return false;
    this.switchTo(name, this.asSwitched(this.running), name);
    return true;
  }

  /** Whether a shared slot's key steers the walker now (else it runs the slot's turner). */
  private steersNow(s: Steering): boolean {
    if (this.requestedRun === s.slot) return false; // its own turner already runs (or is on its way)
    if (this.asSwitched(this.requestedRun) === s.controller) return true;
    return s.when === 'moving' && !STANDING.has(this.asSwitched(this.running));
  }

  /**
   * A shared slot's key, steering: from the walker (or a bridge on its way to it) the walker goes
   * on, steered; from another controller (the other turner) the switch is the walker's, bridge and all.
   */
  private steer(s: Steering): boolean {
    const run = steeredName(s.slot);
    if (this.requestedRun === run) return false;
    if (this.asSwitched(this.requestedRun) !== s.controller) this.switchTo(run, this.asSwitched(this.running), s.controller);
    else if (this.bridge) this.bridge.to = run;
    else this.driver.use(run);
    return true;
  }

  /** Runs `run`, through the set's bridge from `from` to `to` when there is one (and its via is loaded). */
  private switchTo(run: string, from: string, to: string): void {
    this.bridge = null;
    const t = findTransition(this.transitions, from, to);
    if (t && this.driver.names.includes(t.via)) {
      this.driver.use(t.via);
      this.bridge = { to: run, ticksLeft: Math.max(1, Math.round(t.seconds * this.world.params.controlHz)), phase: t.phase };
    } else this.driver.use(run);
  }

  tick(): void {
    const controlled = this.world.inControl;
    this.driver.tick();
    if (this.bridge && controlled && --this.bridge.ticksLeft <= 0) {
      this.driver.use(this.bridge.to);
      if (this.bridge.phase !== undefined) this.driver.alignClock(this.bridge.phase);
      this.bridge = null;
    }
  }

  /** Horizontal sternum speed over the driver's window (what the page plots and times). */
  speed(): number { return this.driver.speed(); }

  /** Sternum heading (yaw, rad; grows turning left). */
  heading(): number { return sternumHeading(this.world, this.euler); }

  /** The world's fall condition at this tick (vital contact, or tipped past fallUpright); unlike world.fell it does not latch. */
  downNow(): boolean {
    const w = this.world;
    const p = w.poses;
    const s = w.model.sternum * POSE_FLOATS;
    return w.inControl && (w.vitalContact || upAxisY(p[s + 3], p[s + 4], p[s + 5], p[s + 6]) < w.params.fallUpright);
  }
}

/** The world's sternum heading (yaw, rad; grows turning left); `euler` is scratch space, so a caller per tick allocates nothing. */
export function sternumHeading(world: SpiderWorld, euler: number[] = [0, 0, 0]): number {
  const p = world.poses;
  const s = world.model.sternum * POSE_FLOATS;
  eulerAngles(p[s + 3], p[s + 4], p[s + 5], p[s + 6], euler);
  return euler[2];
}

export interface PlayResult {
  trace: DriveTrace;
  /** Whether SpiderWorld reported a fall (world.fell) at any time in the session. */
  fell: boolean;
  /** Seconds into the schedule of the first fall, or null. */
  fellAt: number | null;
  /** Non-finite physics restarted the world (as the page does: same seed, same controller). */
  nanRestarts: number;
}

/**
 * Plays a key schedule from a fresh world: reset(seed) holding the rest pose (the page starts so),
 * the preparation, then each hold's key at its first tick. Hold boundaries are rounded to whole
 * control ticks on the running total, so the schedule's length is kept exactly.
 */
export function playSchedule(session: DriveSession, holds: readonly Hold[], seed: number): PlayResult {
  const w = session.world;
  session.reset(seed, REST);
  while (!w.inControl) session.tick();
  const hz = w.params.controlHz;
  const running: string[] = [];
  const trace: DriveTrace = { hz, initial: session.requested, heading0: session.heading(), active: [], running, speed: [], heading: [], down: [] };
  let fellAt: number | null = null;
  let nanRestarts = 0;
  let elapsed = 0;
  let tick = 0;
  for (const h of holds) {
    if (h.key !== 'none') session.use(KEY_CONTROLLER[h.key]);
    elapsed += h.seconds;
    for (const end = Math.round(elapsed * hz); tick < end; tick++) {
      const wasFell = w.fell;
      const ran = session.running; // (a bridge's last tick hands over after it runs)
      session.tick();
      if (w.nan) {
        session.reset(seed, session.requestedRun);
        nanRestarts++;
      }
      // A fall as SpiderWorld reports it; once fallen, every later return of its condition.
      const newFall = w.fell && !wasFell;
      if (newFall && fellAt === null) fellAt = (tick + 1) / hz;
      // Periods follow the keys (what the person asked for); a bridge's `via` shows in `running`.
      trace.active.push(session.requested);
      running.push(ran);
      trace.speed.push(session.speed());
      trace.heading.push(session.heading());
      trace.down.push(newFall || (w.fell && session.downNow()));
    }
  }
  return { trace, fell: fellAt !== null, fellAt, nanRestarts };
}

/** The seeds of session `index` of a run with seed `seed`: the world's reset and the random schedule's. */
export function sessionSeeds(seed: number, index: number): { reset: number; schedule: Rng } {
  return { reset: deriveSeed(seed, index, 1), schedule: new Rng(deriveSeed(seed, index, 2)) };
}

/**
 * The live simulation worker: one SpiderWorld stepped in real time (or faster),
 * so the page's main thread only renders and handles input. Frames leave as
 * transferred Float32Arrays, together with every tick's sternum speed since the
 * previous frame (the drive plot and response times need each tick, not only
 * the ticks that happened to be rendered).
 *
 * Pacing: the loop wakes every few ms, runs the ticks that wall time x speed
 * asks for (bounded by a time slice so commands are never starved), and posts
 * a frame only when the page has taken the previous one (back-pressure: a slow
 * page never builds a queue of stale frames).
 */
import * as Comlink from 'comlink';
import { instantiateAmmo } from '../sim/ammo.js';
import type { AmmoModule } from '../sim/ammo-types.js';
import { SpiderWorld, VELOCITY_FLOATS } from '../sim/world.js';
import { JSON_ORDER_TRAINING_SIM_PARAMS, validateSimParams } from '../sim/params.js';
import type { DriverController } from '../evolve/driver.js';
import { DriveSession, REST, driveControllers, drivePhysics } from '../evolve/drive-session.js';
import { recordedEvaluation, validateGenomeFile, type GenomeFile } from '../evolve/genome-file.js';
import { decode } from '../evolve/decoder.js';
import { EvalContext, type EvalResult } from '../evolve/evaluate.js';
import { TASK_RULES, type TaskName } from '../evolve/tasks.js';
import { MATH_RULE } from '../core/det-math.js';
import { liveArg } from './live-args.js';

export interface LiveFrame {
  poses: Float32Array;
  /** Per control tick since the previous frame: sim time (s), sternum speed and forward velocity (m/s). */
  times: Float32Array;
  speeds: Float32Array;
  forward: Float32Array;
  /** Controller switches that took effect since the previous frame. */
  switches: { time: number; to: string }[];
  time: number;
  /** Increments whenever the world restarts (reset, new controllers): earlier samples belong to another run. */
  epoch: number;
  fell: boolean;
  /**
   * A vital part touches the ground in a world whose fall rule is 'never' (the paper's walker is
   * scored that way): the HUD says "touching", not "fallen".
   */
  touching: boolean;
  active: string;
  /** Measured stepping rate over the last second of wall time (control ticks per second). */
  ticksPerSecond: number;
  /** The world's control rate (ticks per simulated second): ticksPerSecond / controlHz is the speed-up over real time. */
  controlHz: number;
}

export interface LiveStatus {
  controllers: string[];
  active: string;
  task: string | null;
  auto: boolean;
  /** The world's run counter; frames of an older epoch belong to the world before a reset or reload. */
  epoch: number;
}

/** A named controller for the live world: a genome file, validated again here (worker boundary). */
export interface LiveController {
  name: string;
  file: GenomeFile;
}

/**
 * One world and its named controllers, driven as `arachne drive` drives them (DriveSession):
 * switching keeps the previous tick's 56 outputs and the oscillator clock (as the paper's
 * switching experiment did); a fall does not stop the world.
 */
class LiveSim {
  private world: SpiderWorld;
  private session!: DriveSession;
  private tasks = new Map<string, string>();

  constructor(private readonly ammo: AmmoModule, public seed: number) {
    this.world = new SpiderWorld(ammo, {});
    this.install(new Map());
  }

  get controlHz(): number { return this.world.params.controlHz; }
  get time(): number { return this.world.time; }
  get fell(): boolean { return this.world.fell; }
  get touching(): boolean { return this.world.params.fallRule === 'never' && this.world.vitalContact; }
  /** The physics produced a non-finite state; the run is void and must restart. */
  get nan(): boolean { return this.world.nan; }
  get active(): string { return this.session.active; }
  get task(): string | null { return this.tasks.get(this.active) ?? null; }
  get controllerNames(): string[] { return this.session.names; }
  /** Horizontal sternum speed, windowed (the driver's measure, as `arachne switch` reports it). */
  get speed(): number { return this.session.speed(); }
  /** Sternum velocity along the world forward axis (+z, m/s). */
  get forwardVelocity(): number { return this.world.velocities[this.world.model.sternum * VELOCITY_FLOATS + 2]; }

  reset(seed: number): void {
    this.seed = seed;
    this.session.reset(seed);
  }

  /** Builds every controller before replacing any: a bad file leaves the running ones as they were. */
  load(list: LiveController[], first?: string, defaultPhysics = false): void {
    const checked = list.map((c) => ({ name: c.name, file: validateGenomeFile(c.file) }));
    const next = driveControllers(checked);
    const wanted = drivePhysics(checked, defaultPhysics ? 'training' : 'file');
    if (JSON.stringify(wanted) !== JSON.stringify(this.world.params)) {
      this.world.dispose();
      this.world = new SpiderWorld(this.ammo, wanted);
    }
    this.tasks = new Map(checked.map((c) => [c.name, c.file.task]));
    this.install(next, first && (next.has(first) || first === REST) ? first : next.keys().next().value ?? REST);
  }

  use(name: string): boolean { return this.session.use(name); }
  tick(): void { this.session.tick(); }
  frame(): Float32Array { return this.world.frame(); }
  dispose(): void { this.world.dispose(); }

  private install(controllers: Map<string, DriverController>, first = REST): void {
    this.session = new DriveSession(this.world, controllers);
    this.session.reset(this.seed, first);
  }
}

const SLICE_MS = 12;
const WAKE_MS = 4;
/** At most this many ticks are caught up after a stall, so a hidden tab does not fast-forward. */
const MAX_BACKLOG_TICKS = 30;

let ammo: AmmoModule | null = null;
let sim: LiveSim | null = null;
let listener: ((f: LiveFrame) => Promise<void>) | null = null;
let inFlight = false;
let speed = 1;
let paused = false;
let carry = 0;
let last = performance.now();
let rateWindow = { start: performance.now(), ticks: 0, rate: 0 };
const pending = { times: [] as number[], speeds: [] as number[], forward: [] as number[], switches: [] as { time: number; to: string }[] };

function requireSim(): LiveSim {
  if (!sim) throw new Error('live worker: call init() first');
  return sim;
}

function loop(): void {
  const now = performance.now();
  const s = sim;
  if (s && !paused) {
    const hz = s.controlHz;
    const end = now + SLICE_MS;
    if (Number.isFinite(speed)) {
      carry = Math.min(carry + ((now - last) / 1000) * hz * speed, MAX_BACKLOG_TICKS * Math.max(1, speed));
      while (carry >= 1 && performance.now() < end) { tickOnce(s); carry -= 1; }
    } else {
      while (performance.now() < end) tickOnce(s);
    }
  }
  last = now;
  if (now - rateWindow.start >= 1000) {
    rateWindow = { start: now, ticks: 0, rate: (rateWindow.ticks * 1000) / (now - rateWindow.start) };
  }
  if (s) postFrame(s);
  setTimeout(loop, WAKE_MS);
}

/** The paper's experiment: controllers in a loop, switched on simulation time (not wall time). */
let epoch = 0;
let auto: { names: string[]; period: number; next: number; index: number } | null = null;

function switchTo(s: LiveSim, name: string): void {
  if (s.use(name)) pending.switches.push({ time: s.time, to: name });
}

function tickOnce(s: LiveSim): void {
  if (auto && s.time >= auto.next) {
    switchTo(s, auto.names[auto.index % auto.names.length]);
    auto.index++;
    auto.next += auto.period;
  }
  s.tick();
  if (s.nan) {
    // A blown-up world cannot be drawn or measured: start the run again rather than show NaNs.
    console.warn('live world produced a non-finite state; restarting it');
    s.reset(s.seed);
    restarted(s);
    return;
  }
  rateWindow.ticks++;
  pending.times.push(s.time);
  pending.speeds.push(s.speed);
  pending.forward.push(s.forwardVelocity);
}

function postFrame(s: LiveSim): void {
  if (!listener || inFlight) return;
  const frame: LiveFrame = {
    poses: s.frame(),
    times: Float32Array.from(pending.times),
    speeds: Float32Array.from(pending.speeds),
    forward: Float32Array.from(pending.forward),
    switches: pending.switches.splice(0),
    time: s.time,
    epoch,
    fell: s.fell,
    touching: s.touching,
    active: s.active,
    ticksPerSecond: rateWindow.rate,
    controlHz: s.controlHz,
  };
  pending.times.length = 0;
  pending.speeds.length = 0;
  pending.forward.length = 0;
  inFlight = true;
  const buffers = [frame.poses.buffer, frame.times.buffer, frame.speeds.buffer, frame.forward.buffer] as ArrayBuffer[];
  listener(Comlink.transfer(frame, buffers)).finally(() => { inFlight = false; });
}

/** A new run: drop samples of the old one, stop the automatic experiment, and mark the start. */
function restarted(s: LiveSim): void {
  pending.times.length = pending.speeds.length = pending.forward.length = 0;
  pending.switches.length = 0;
  pending.switches.push({ time: s.time, to: s.active });
  auto = null;
  epoch++;
}

function status(s: LiveSim): LiveStatus {
  return { controllers: s.controllerNames, active: s.active, task: s.task, auto: auto !== null, epoch };
}

/**
 * Every argument is checked first (live-args.ts): a bad one throws, naming it, and nothing changes.
 */
const api = {
  /** Instantiates Bullet from a module the page compiled once, and starts standing at the rest pose. */
  async init(wasmModule: WebAssembly.Module, seed = 1): Promise<LiveStatus> {
    liveArg('init', 'wasmModule', 'wasmModule', wasmModule);
    liveArg('init', 'seed', 'seed', seed);
    ammo ??= await instantiateAmmo({ wasmModule });
    sim?.dispose();
    sim = new LiveSim(ammo, seed);
    last = performance.now();
    return status(sim);
  },
  subscribe(cb: (f: LiveFrame) => Promise<void>): void {
    if (typeof cb !== 'function') throw new Error('live worker subscribe(cb): expected a callback (a Comlink proxy)');
    listener = cb;
  },
  /** Ticks per second of wall time = controlHz (60) x speed; Infinity steps as fast as the worker can. */
  setSpeed(x: number): void {
    speed = liveArg('setSpeed', 'x', 'speed', x);
    carry = 0;
  },
  setPaused(p: boolean): void {
    paused = liveArg('setPaused', 'p', 'flag', p);
    carry = 0;
  },
  /** Advances exactly n ticks while paused (single-stepping, and tests that must not depend on timers). */
  step(n: number): void {
    liveArg('step', 'n', 'ticks', n);
    const s = requireSim();
    for (let i = 0; i < n; i++) tickOnce(s);
  },
  reset(seed: number): LiveStatus {
    liveArg('reset', 'seed', 'seed', seed);
    const s = requireSim();
    s.reset(seed);
    restarted(s);
    return status(s);
  },
  /** Replaces the controllers (genome files by name). Throws, changing nothing, if one does not decode. */
  load(specs: LiveController[], first?: string, defaultPhysics = false): LiveStatus {
    liveArg('load', 'specs', 'specs', specs);
    liveArg('load', 'first', 'optionalName', first);
    liveArg('load', 'defaultPhysics', 'flag', defaultPhysics);
    const s = requireSim();
    s.load(specs, first, defaultPhysics);
    restarted(s);
    return status(s);
  },
  use(name: string): LiveStatus {
    liveArg('use', 'name', 'name', name);
    const s = requireSim();
    auto = null;
    switchTo(s, name);
    return status(s);
  },
  /** Alternates the named controllers every `period` s of sim time, starting now; an empty list stops. */
  setAuto(names: string[], period = 5): LiveStatus {
    liveArg('setAuto', 'names', 'names', names);
    liveArg('setAuto', 'period', 'period', period);
    const s = requireSim();
    auto = names.length ? { names, period, next: s.time, index: 0 } : null;
    return status(s);
  },
  /** The substrate network a genome file decodes to (for drawing); decoding is kept off the page's thread. */
  network(raw: GenomeFile): { sources: Int32Array; targets: Int32Array; weights: Float64Array } {
    const file = validateGenomeFile(raw);
    const net = decode(file.cppn.genome, file.substrate);
    const links = net.linkArrays();
    return Comlink.transfer(links, [links.sources.buffer, links.targets.buffer, links.weights.buffer] as ArrayBuffer[]);
  },
  /**
   * Scores a genome file on its task as training would (fresh world, `seconds` of control, the given
   * seed), for the Insight tab's fitness terms. Runs here, between live ticks, never on the page.
   */
  evaluate(raw: GenomeFile, seconds: number, seed: number, defaultPhysics: boolean): EvalResult {
    liveArg('evaluate', 'seconds', 'seconds', seconds);
    liveArg('evaluate', 'seed', 'seed', seed);
    liveArg('evaluate', 'defaultPhysics', 'flag', defaultPhysics);
    if (!ammo) throw new Error('live worker: call init() first');
    const file = validateGenomeFile(raw);
    const simParams = validateSimParams(defaultPhysics ? { ...JSON_ORDER_TRAINING_SIM_PARAMS } : file.params.sim);
    if (!simParams.ok) throw new Error(simParams.errors.join('; '));
    const recorded = recordedEvaluation(file);
    const ctx = new EvalContext(ammo);
    try {
      return ctx.evaluate({
        index: 0, genome: file.cppn.genome, substrate: file.substrate, oscillator: file.controller.oscillator,
        task: file.task as TaskName, sim: simParams.params, seconds, seed,
        // The file's own physics scores under its own rules (reproducing its record); training physics under today's.
        rules: defaultPhysics ? TASK_RULES : recorded.rules,
        // Likewise the math rule: the file's own (its record, 'native' before the field) or today's.
        math: defaultPhysics ? MATH_RULE : recorded.math,
        ...(recorded.stallSeconds ? { stallSeconds: recorded.stallSeconds } : {}),
      });
    } finally {
      ctx.dispose();
    }
  },
  status(): LiveStatus {
    return status(requireSim());
  },
};

export type LiveApi = typeof api;
Comlink.expose(api);
loop();

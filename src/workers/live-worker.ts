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
import { SpiderWorld, POSE_FLOATS } from '../sim/world.js';
import { restPoseActions } from '../sim/rest-pose.js';
import { validateSimParams, type SimParams } from '../sim/params.js';
import { GRID_SIZE, JOINT_SLOT, observe, type Oscillator } from '../sim/sensors.js';
import { validateGenomeFile, type GenomeFile } from '../evolve/genome-file.js';
import { buildPhenome } from '../evolve/controller.js';
import type { Phenome } from '../evolve/episode.js';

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
  active: string;
  /** Measured stepping rate over the last second of wall time (control ticks per second). */
  ticksPerSecond: number;
}

export interface LiveStatus {
  controllers: string[];
  active: string;
  task: string | null;
  auto: boolean;
}

/** A named controller for the live world: a genome file, validated again here (worker boundary). */
export interface LiveController {
  name: string;
  file: GenomeFile;
}

interface Brain { phenome: Phenome; oscillator: Oscillator; task: string }

/**
 * One world and its named controllers. Switching keeps the previous tick's 56
 * outputs (they are the next tick's feedback inputs), as the paper's switching
 * experiment did; a fall does not stop the world.
 */
class LiveSim {
  private world: SpiderWorld;
  private brains = new Map<string, Brain>();
  private current = 'rest';
  private readonly inputs = new Float64Array(GRID_SIZE);
  private readonly outputs = new Float64Array(GRID_SIZE);
  private readonly actions = new Float64Array(40);
  private readonly rest: Float64Array;

  constructor(private readonly ammo: AmmoModule, private seed: number, sim: Partial<SimParams> = {}) {
    this.world = new SpiderWorld(ammo, sim);
    this.rest = restPoseActions(this.world.model);
    this.reset(seed);
  }

  get controlHz(): number { return this.world.params.controlHz; }
  get time(): number { return this.world.time; }
  get fell(): boolean { return this.world.fell; }
  get active(): string { return this.current; }
  get task(): string | null { return this.brains.get(this.current)?.task ?? null; }
  get controllerNames(): string[] { return [...this.brains.keys()]; }
  /** Sternum linear speed (m/s). */
  get speed(): number {
    const v = this.world.velocities;
    const b = this.world.model.sternum * 6;
    return Math.hypot(v[b], v[b + 1], v[b + 2]);
  }
  /** Sternum velocity along the world forward axis (+z, m/s). */
  get forwardVelocity(): number { return this.world.velocities[this.world.model.sternum * 6 + 2]; }
  get sternumZ(): number { return this.world.poses[this.world.model.sternum * POSE_FLOATS + 2]; }

  reset(seed: number): void {
    this.seed = seed;
    this.world.reset(seed);
    this.world.prepare();
    this.outputs.fill(0);
  }

  load(list: LiveController[], first?: string, defaultPhysics = false): void {
    // Build everything before replacing anything: a bad file leaves the running controllers as they were.
    const next = new Map<string, Brain>();
    let sim: Partial<SimParams> | null = null;
    for (const c of list) {
      const file = validateGenomeFile(c.file);
      const checked = validateSimParams(file.params.sim);
      if (!checked.ok) throw new Error(`${c.name}: ${checked.errors.join('; ')}`);
      sim ??= defaultPhysics ? {} : checked.params;
      const phenome = buildPhenome({ genome: file.cppn.genome, substrate: file.substrate, oscillator: file.controller.oscillator });
      next.set(c.name, { phenome, oscillator: file.controller.oscillator, task: file.task });
    }
    const wanted = validateSimParams(sim ?? {});
    if (wanted.ok && JSON.stringify(wanted.params) !== JSON.stringify(this.world.params)) {
      this.world.dispose();
      this.world = new SpiderWorld(this.ammo, wanted.params);
    }
    this.brains = next;
    this.current = first && (next.has(first) || first === 'rest') ? first : next.keys().next().value ?? 'rest';
    this.reset(this.seed);
  }

  use(name: string): boolean {
    if (name === this.current || (!this.brains.has(name) && name !== 'rest')) return false;
    this.current = name;
    return true;
  }

  tick(): void {
    const brain = this.brains.get(this.current);
    if (!brain) { this.world.step(this.rest); return; }
    observe(this.world, this.inputs, { oscillator: brain.oscillator, previousOutputs: this.outputs });
    brain.phenome.tick(this.inputs, this.outputs);
    for (let j = 0; j < 40; j++) {
      const o = this.outputs[JOINT_SLOT + j];
      this.actions[j] = Number.isFinite(o) ? o : 0;
    }
    this.world.step(this.actions);
  }

  frame(): Float32Array { return this.world.frame(); }
  dispose(): void { this.world.dispose(); }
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
    active: s.active,
    ticksPerSecond: rateWindow.rate,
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
  return { controllers: s.controllerNames, active: s.active, task: s.task, auto: auto !== null };
}

const api = {
  /** Instantiates Bullet from a module the page compiled once, and starts standing at the rest pose. */
  async init(wasmModule: WebAssembly.Module, seed = 1): Promise<LiveStatus> {
    ammo ??= await instantiateAmmo({ wasmModule });
    sim?.dispose();
    sim = new LiveSim(ammo, seed);
    last = performance.now();
    return status(sim);
  },
  subscribe(cb: (f: LiveFrame) => Promise<void>): void {
    listener = cb;
  },
  /** Ticks per second of wall time = 60 x speed; Infinity steps as fast as the worker can. */
  setSpeed(x: number): void {
    speed = x > 0 ? x : 1;
    carry = 0;
  },
  setPaused(p: boolean): void {
    paused = p;
    carry = 0;
  },
  /** Advances exactly n ticks while paused (single-stepping, and tests that must not depend on timers). */
  step(n: number): void {
    const s = requireSim();
    for (let i = 0; i < n; i++) tickOnce(s);
  },
  reset(seed: number): LiveStatus {
    const s = requireSim();
    s.reset(seed);
    restarted(s);
    return status(s);
  },
  /** Replaces the controllers (genome files by name). Throws, changing nothing, if one does not decode. */
  load(specs: LiveController[], first?: string, defaultPhysics = false): LiveStatus {
    const s = requireSim();
    s.load(specs, first, defaultPhysics);
    restarted(s);
    return status(s);
  },
  use(name: string): LiveStatus {
    const s = requireSim();
    auto = null;
    switchTo(s, name);
    return status(s);
  },
  /** Alternates the named controllers every `period` s of sim time, starting now; an empty list stops. */
  setAuto(names: string[], period = 5): LiveStatus {
    const s = requireSim();
    auto = names.length ? { names, period, next: s.time, index: 0 } : null;
    return status(s);
  },
  status(): LiveStatus {
    return status(requireSim());
  },
};

export type LiveApi = typeof api;
Comlink.expose(api);
loop();

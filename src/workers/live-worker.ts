/**
 * The live simulation worker: one SpiderWorld stepped in real time (or faster), so the page's
 * main thread only renders and handles input. This file is the Comlink entry: it checks every
 * argument (live-args.ts) and wires the parts in live/: the world and its controllers
 * (live-sim.ts), real-time pacing (pacer.ts), frames with back-pressure (frame-outbox.ts), the
 * automatic switching experiment (auto-switch.ts) and the Insight tab's decode and score
 * (insight.ts).
 */
import * as Comlink from 'comlink';
import { instantiateAmmo } from '../sim/ammo.js';
import type { AmmoModule } from '../sim/ammo-types.js';
import type { GenomeFile } from '../evolve/files/genome-file.js';
import type { EvalResult } from '../evolve/train/eval-context.js';
import { liveArg } from './live-args.js';
import { LiveSim } from './live/live-sim.js';
import { Pacer, wakeForever } from './live/pacer.js';
import { FrameOutbox } from './live/frame-outbox.js';
import { AutoSwitch } from './live/auto-switch.js';
import { evaluateFile, substrateLinks, type SubstrateLinks } from './live/insight.js';
import type { LiveController, LiveFrame, LiveStatus } from './live/types.js';
import type { Transition } from '../evolve/drive/transitions.js';
import type { Steering } from '../evolve/drive/steering.js';

export type { LiveController, LiveFrame, LiveStatus } from './live/types.js';

let ammo: AmmoModule | null = null;
let sim: LiveSim | null = null;
const pacer = new Pacer();
const outbox = new FrameOutbox();
const auto = new AutoSwitch();

function requireSim(): LiveSim {
  if (!sim) throw new Error('live worker: call init() first');
  return sim;
}

function switchTo(s: LiveSim, name: string): void {
  if (s.use(name)) outbox.switched(s.time, name);
}

function tickOnce(s: LiveSim): void {
  const due = auto.due(s.time);
  if (due !== null) switchTo(s, due);
  s.tick();
  if (s.nan) {
    // A blown-up world cannot be drawn or measured: start the run again rather than show NaNs.
    console.warn('live world produced a non-finite state; restarting it');
    s.reset(s.seed);
    restarted(s);
    return;
  }
  pacer.counted();
  outbox.sample(s.time, s.speed, s.forwardVelocity);
}

/** A new run: drop samples of the old one, stop the automatic experiment, and mark the start. */
function restarted(s: LiveSim): void {
  outbox.restart(s.time, s.active);
  auto.stop();
}

function status(s: LiveSim): LiveStatus {
  return { controllers: s.controllerNames, active: s.active, requested: s.requested, task: s.task, auto: auto.running, epoch: outbox.epoch };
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
    pacer.restartClock();
    return status(sim);
  },
  subscribe(cb: (f: LiveFrame) => Promise<void>): void {
    if (typeof cb !== 'function') throw new Error('live worker subscribe(cb): expected a callback (a Comlink proxy)');
    outbox.subscribe(cb);
  },
  /** Ticks per second of wall time = controlHz (60) x speed; Infinity steps as fast as the worker can. */
  setSpeed(x: number): void {
    pacer.setSpeed(liveArg('setSpeed', 'x', 'speed', x));
  },
  setPaused(p: boolean): void {
    pacer.setPaused(liveArg('setPaused', 'p', 'flag', p));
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
  /** Replaces the controllers (genome files by name, and names that hold the rest pose). Throws, changing nothing, if one does not decode. */
  load(specs: LiveController[], first?: string, defaultPhysics = false, transitions: Transition[] = [], steering: Steering[] = [], rest: string[] = []): LiveStatus {
    liveArg('load', 'specs', 'specs', specs);
    liveArg('load', 'first', 'optionalName', first);
    liveArg('load', 'defaultPhysics', 'flag', defaultPhysics);
    const bridges = liveArg('load', 'transitions', 'transitions', transitions);
    const steered = liveArg('load', 'steering', 'steering', steering);
    const held = liveArg('load', 'rest', 'restSlots', rest);
    const s = requireSim();
    s.load(specs, first, defaultPhysics, bridges, steered, held);
    restarted(s);
    return status(s);
  },
  use(name: string): LiveStatus {
    liveArg('use', 'name', 'name', name);
    const s = requireSim();
    auto.stop();
    switchTo(s, name);
    return status(s);
  },
  /** Alternates the named controllers every `period` s of sim time, starting now; an empty list stops. */
  setAuto(names: string[], period = 5): LiveStatus {
    liveArg('setAuto', 'names', 'names', names);
    liveArg('setAuto', 'period', 'period', period);
    const s = requireSim();
    auto.start(names, period, s.time);
    return status(s);
  },
  /** The substrate network a genome file decodes to (for drawing); decoding is kept off the page's thread. */
  network(raw: GenomeFile): SubstrateLinks {
    return substrateLinks(raw);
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
    return evaluateFile(ammo, raw, seconds, seed, defaultPhysics);
  },
  status(): LiveStatus {
    return status(requireSim());
  },
};

export type LiveApi = typeof api;
Comlink.expose(api);
wakeForever(() => {
  const s = sim;
  pacer.wake(s ? s.controlHz : null, () => tickOnce(s!));
  if (s) outbox.post(s, pacer.rate);
});

/**
 * The measurements of `arachne bench`'s physics rows: the engines loaded (native Bullet skipped with
 * what to install when it cannot be built), their interleaved single-thread rounds, and Arachne on
 * 1..W worker threads started together.
 */
import type { Worker } from 'node:worker_threads';
import { loadAmmoNode } from '../sim/load-ammo-node.js';
import { SpiderWorld, POSE_FLOATS } from '../sim/world.js';
import { restPoseActions } from '../sim/rest-pose.js';
import type { AmmoModule } from '../sim/ammo-types.js';
import { startTsWorker } from '../workers/node-pool.js';

const WORKER_ENTRY = new URL('../../bench/parallel-worker.ts', import.meta.url);

/** What to install for the native row. */
export const NATIVE_INSTALL = 'apt-get install g++ pkg-config libbullet-dev (Debian/Ubuntu: Bullet 3.24)';

type Log = (s: string) => void;

export interface Engines {
  ammo: AmmoModule;
  native: typeof import('../../bench/native/native-bench.js') | null;
  /** Why there is no native row (null: there is). */
  nativeSkipped: string | null;
  stock: typeof import('../../bench/stock-ammo.js') | null;
}

/** One engine's rounds: the best and median rates, the best per CPU-second, and the last round's pose. */
export interface Series { rates: number[]; best: number; median: number; cpuBest: number; height: number; fell: boolean }

export interface EngineSeries { ours: Series; native: Series | null; stock: Series | null }

/** Per worker count (as a string key): the best round's figures. */
export interface ParallelScaling {
  total: Record<string, number>;
  /** Per worker, ticks per CPU-second of its own thread (flat = no contention inside the process). */
  perCpu: Record<string, number | null>;
  /** CPU time the workers got during the run / wall time: the cores actually obtained from the machine. */
  cores: Record<string, number | null>;
}

/** Every engine loaded before anything is timed. */
export async function loadEngines(opts: { noNative: boolean; noStock: boolean }, log: Log): Promise<Engines> {
  let native = opts.noNative ? null : await import('../../bench/native/native-bench.js');
  let nativeSkipped: string | null = opts.noNative ? '--no-native' : null;
  if (native) {
    log('building the native harness (g++ -O3, pkg-config bullet) ...');
    try {
      native.buildNative();
    } catch (err) {
      nativeSkipped = (err as Error).message.split('\n')[0];
      log(`native Bullet row skipped: ${nativeSkipped}\n  to include it: ${NATIVE_INSTALL}; or pass --no-native`);
      native = null;
    }
  }
  const stock = opts.noStock ? null : await import('../../bench/stock-ammo.js');
  if (stock) await stock.loadStockAmmo();
  const ammo = await loadAmmoNode();
  return { ammo, native, nativeSkipped, stock };
}

/** Untimed: JIT tiers, caches, the native binary's pages. */
export async function warmUp({ ammo, native, stock }: Engines): Promise<void> {
  timeOurs(ammo, 240);
  if (native) native.runNative(120, 1);
  if (stock) await stock.runStockAmmo(120, 1);
}

/** `rounds` rounds of each engine, interleaved (native, ours, stock, native, ...) so that outside load falls on all alike. */
export async function timeEngines({ ammo, native, stock }: Engines, ticks: number, rounds: number, log: Log): Promise<EngineSeries> {
  const ours = new Rounds();
  const nat = new Rounds();
  const stk = new Rounds();
  for (let r = 0; r < rounds; r++) {
    if (native) {
      const n = native.runNative(ticks, 1);
      nat.add(n.ticks_per_s, n.cpu_rates[0], n.sternum_height, n.fell);
    }
    const o = timeOurs(ammo, ticks);
    ours.add(o.rate, o.cpuRate, o.height, o.fell);
    if (stock) {
      const s = await stock.runStockAmmo(ticks, 1);
      stk.add(s.ticks_per_s, s.cpu_rates[0], s.sternum_height, s.fell);
    }
    log(`round ${r + 1}/${rounds}: ours ${ours.rates[r].toFixed(0)}` + (native ? `, native ${nat.rates[r].toFixed(0)}` : '') + (stock ? `, stock ammo ${stk.rates[r].toFixed(0)}` : '') + ' ticks/s');
  }
  return { ours: ours.series(), native: native ? nat.series() : null, stock: stock ? stk.series() : null };
}

/** Parallel scaling: 1..maxWorkers workers, each round started together; the best of `rounds` per count. */
export async function timeParallel(maxWorkers: number, rounds: number, ticks: number, log: Log): Promise<ParallelScaling> {
  const out: ParallelScaling = { total: {}, perCpu: {}, cores: {} };
  for (let w = 1; w <= maxWorkers; w++) {
    let best: WorkersResult | null = null;
    for (let r = 0; r < rounds; r++) {
      const res = await timeWorkers(w, ticks);
      if (!best || res.total > best.total) best = res;
    }
    out.total[String(w)] = round1(best!.total);
    out.perCpu[String(w)] = best!.perCpuSecond === null ? null : round1(best!.perCpuSecond);
    out.cores[String(w)] = best!.coresObtained === null ? null : round3(best!.coresObtained);
    log(`${w} worker(s): ${best!.total.toFixed(0)} ticks/s total` +
      (best!.coresObtained === null ? '' : ` on ${best!.coresObtained.toFixed(2)} cores' worth of CPU time, ${best!.perCpuSecond!.toFixed(0)} ticks per CPU-second per worker`));
  }
  return out;
}

/** One engine's rates round by round, and the pose its last round ended in. */
class Rounds {
  readonly rates: number[] = [];
  private readonly cpuRates: number[] = [];
  private height = 0;
  private fell = false;

  add(rate: number, cpuRate: number, height: number, fell: boolean): void {
    this.rates.push(rate);
    this.cpuRates.push(cpuRate);
    this.height = height;
    this.fell = fell;
  }

  series(): Series {
    const sorted = [...this.rates].sort((a, b) => a - b);
    return { rates: this.rates, best: sorted[sorted.length - 1], median: sorted[Math.floor(sorted.length / 2)], cpuBest: Math.max(...this.cpuRates), height: this.height, fell: this.fell };
  }
}

/** One fresh episode of our SpiderWorld on this thread: preparation untimed, then `ticks` timed ticks. */
function timeOurs(ammo: AmmoModule, ticks: number): { rate: number; cpuRate: number; height: number; fell: boolean } {
  const world = new SpiderWorld(ammo);
  try {
    world.reset(0);
    world.prepare();
    const actions = restPoseActions(world.model);
    const c0 = process.cpuUsage();
    const t0 = performance.now();
    for (let t = 0; t < ticks; t++) world.step(actions);
    const rate = ticks / ((performance.now() - t0) / 1000);
    const c = process.cpuUsage(c0);
    return { rate, cpuRate: ticks / ((c.user + c.system) / 1e6), height: world.poses[world.model.sternum * POSE_FLOATS + 1], fell: world.fell };
  } finally {
    world.dispose();
  }
}

interface WorkersResult {
  /** Total ticks over the wall time from the first start to the last end. */
  total: number;
  /** Mean over workers of ticks per CPU-second of the worker's own thread. */
  perCpuSecond: number | null;
  /** Sum of the workers' CPU time over the wall time. */
  coresObtained: number | null;
}

/** `n` workers, each warmed up and prepared, then released together. */
async function timeWorkers(n: number, ticks: number): Promise<WorkersResult> {
  const workers = Array.from({ length: n }, () => startTsWorker(WORKER_ENTRY, { ticks }));
  try {
    const ready = workers.map((w) => waitFor(w, 'ready'));
    await Promise.all(ready);
    const done = workers.map((w) => waitFor(w, 'done'));
    for (const w of workers) w.postMessage({ type: 'go' });
    const results = (await Promise.all(done)) as { start: number; end: number; cpuNs: number | null; fell: boolean }[];
    const start = Math.min(...results.map((r) => r.start));
    const end = Math.max(...results.map((r) => r.end));
    const wall = (end - start) / 1000;
    const cpu = results.every((r) => r.cpuNs !== null && r.cpuNs > 0) ? results.map((r) => r.cpuNs! / 1e9) : null;
    return {
      total: (n * ticks) / wall,
      perCpuSecond: cpu ? cpu.reduce((acc, c) => acc + ticks / c, 0) / n : null,
      coresObtained: cpu ? cpu.reduce((a, b) => a + b, 0) / wall : null,
    };
  } finally {
    await Promise.all(workers.map((w) => w.terminate()));
  }
}

function waitFor(w: Worker, type: string): Promise<unknown> {
  return new Promise((resolve, reject) => {
    const onMessage = (m: { type: string }): void => {
      if (m.type === type) { cleanup(); resolve(m); }
    };
    const onError = (e: Error): void => { cleanup(); reject(e); };
    const onExit = (code: number): void => { cleanup(); reject(new Error(`bench worker exited with code ${code} before '${type}'`)); };
    const cleanup = (): void => { w.off('message', onMessage); w.off('error', onError); w.off('exit', onExit); };
    w.on('message', onMessage);
    w.on('error', onError);
    w.on('exit', onExit);
  });
}

export const round1 = (v: number): number => Math.round(v * 10) / 10;
export const round3 = (v: number): number => Math.round(v * 1000) / 1000;

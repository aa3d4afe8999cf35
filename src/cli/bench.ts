/**
 * `arachne bench [--ticks N] [--rounds R] [--parallel-rounds P] [--max-workers W]
 *   [--no-native] [--no-stock] [--json]`: control ticks per second
 * (one tick = observe + act + two substeps of 1/120 s) of the arachnoid holding
 * its rest pose, measured in one run for
 *   - ours: SpiderWorld on the project's Bullet 3.24 wasm build, one thread;
 *   - native: the same scene in Debian's libbullet-dev 3.24 (bench/native,
 *     built here with g++ -O3 on first use);
 *   - stock ammo: the same scene in the npm ammo.js build (ammojs-typed),
 *     read through its bindings (bench/stock-ammo.ts);
 *   - ours with 1..N worker_threads (N = os.availableParallelism()), each with
 *     its own ammo instance and world, started together: total ticks/s.
 * Each engine runs R rounds, interleaved (native, ours, stock, native, ...) so
 * that load from other processes falls on all of them alike; each round is a
 * fresh episode (build, the 61 preparation ticks untimed, then N timed ticks).
 * The ratios use the best round of each engine (the least disturbed window);
 * medians are printed too, and rates per CPU-second of the process (steadier
 * when other processes share the cores; the targets are about wall time).
 * The load average is printed with the figures.
 *
 * Without g++, pkg-config or Debian's libbullet-dev the native row is skipped with what to
 * install, and the other rows still run.
 *
 * `arachne bench --evolve [--json]` runs bench/evolve-bench.ts (a script that reads its options
 * from process.argv); `arachne bench --neat ...` runs bench/neat-bench.ts; `arachne bench --redis URL` runs
 * bench/queue-bench.ts (the queue against the local pool).
 */
import { availableParallelism, loadavg, cpus } from 'node:os';
import { parseArgs } from 'node:util';
import type { Worker } from 'node:worker_threads';
import { loadAmmoNode } from '../sim/load-ammo-node.js';
import { SpiderWorld, POSE_FLOATS } from '../sim/world.js';
import { restPoseActions } from '../sim/rest-pose.js';
import { WASM_BUILD_ID } from '../sim/ammo.js';
import { startTsWorker } from '../workers/node-pool.js';
import { printHelp } from './args.js';

const WORKER_ENTRY = new URL('../../bench/parallel-worker.ts', import.meta.url);

const HELP = `usage: arachne bench [--ticks N] [--rounds R] [--parallel-rounds P] [--max-workers W]
                     [--no-native] [--no-stock] [--json]
       arachne bench --evolve [--json]
       arachne bench --neat [--json] [--task xor|pole|both] [--xor-runs N] [--pole-runs N] [--generations G]
       arachne bench --redis URL [--json] [--evals N] [--seconds T] [--rounds R] [--max-workers W]
       arachne bench --profile [--json] [--genome FILE] [--recipe NAME|FILE] [--stage K] [--rounds R]
                     [--genomes N] [--checkpoint FILE] [--workers W] [--no-pool]
       arachne bench --time-to-walker [--seeds N] [--workers N] [--json] [--recipe NAME|FILE] [--max-minutes M]
                     [--distance D] [--starts K] [--check-seconds T] [--noise X] [--falls F]

Control ticks per second (one tick: read the state, set the motors, two 1/120 s substeps) of the
spider holding its rest pose, for Arachne's Bullet 3.24 wasm build on one thread, native Bullet 3.24
(Debian's libbullet-dev, built here with g++ -O3 on first use), stock ammo.js (npm ammojs-typed), and
Arachne with 1..W worker threads started together. The engines' rounds are interleaved; the ratios
use each engine's best round. The native row needs g++, pkg-config and libbullet-dev
(apt-get install g++ pkg-config libbullet-dev); without them it is skipped and says so.

options:
  --ticks N            timed control ticks per round, 1-1000000 (default 1200)
  --rounds R           rounds per engine, 1-100 (default 5)
  --parallel-rounds P  rounds per worker count (the best is kept), 1-100 (default 3)
  --max-workers W      up to W workers, 1-256 (default: the cores, ${availableParallelism()} here)
  --no-native          leave out native Bullet
  --no-stock           leave out stock ammo.js
  --json               after the tables, one line of JSON with every figure
  --evolve             instead: HyperNEAT decode and network-tick times, against PyPI MultiNEAT
                       when python3 with multineat and numpy is installed
  --neat               instead: NEAT on XOR (100 seeds) and double-pole balancing with velocities
                       (120 seeds), evaluations, failures and hidden nodes next to the paper's
                       (bench/neat-bench.ts)
  --redis URL          instead: evaluations/s through the BullMQ queue on that Redis (1..W \`arachne
                       worker\` processes started here) against the local pool (1..W threads), the
                       same walk evaluations (--evals 24 of --seconds 10, --rounds 3) (bench/queue-bench.ts)
  --profile            instead: where a robust evaluation's time goes (decode, world reset, preparation,
                       physics, network ticks, the rest, hash, GC, worker protocol) for --genome
                       (default public/genomes/arachne-walker-rhythm.json) on --recipe's --stage
                       (default walker, 3), then robust evaluations/s per core with and without the
                       phenome cache over --genomes N (default 16) raced genomes, --rounds R
                       (default 2) interleaved; --checkpoint FILE: the genomes of a training
                       checkpoint; --workers W: also through a W-worker pool; --no-pool: skip the
                       one-worker round trip (bench/profile-bench.ts)
  --time-to-walker     instead: run --recipe (default walker) from NEAT's minimal seed for run seeds
                       1..--seeds (default 3) until the champion first passes the walker criterion,
                       at most --max-minutes (default 30) per seed; prints per seed wall seconds and
                       generations, the success rate and evals/s (--json: seconds, generations and
                       success per seed, success_rate, evals_per_s). The criterion (the project's
                       walker target, >= 15 units in 10 s without falling, from perturbed starts):
                       after each generation the stage's champion, if new, is re-evaluated from
                       --starts (8) starts perturbed by --noise (restNoise 0.01; the same starts for
                       every seed), --check-seconds (10) each, no stall stop or kicks, in its stage's
                       physics; it passes with a mean forward distance >= --distance (15) units per
                       10 s and at most --falls (0) falls (bench/time-to-walker.ts)
  -h, --help           this text

example:
  npx arachne bench --rounds 3 --json
`;

/** What to install for the native row. */
export const NATIVE_INSTALL = 'apt-get install g++ pkg-config libbullet-dev (Debian/Ubuntu: Bullet 3.24)';

interface Series { rates: number[]; best: number; median: number; cpuBest: number; height: number; fell: boolean }

export async function run(argv: string[]): Promise<number> {
  if (printHelp(argv, HELP)) return 0;
  if (argv.includes('--evolve')) return runEvolve();
  if (argv.includes('--neat')) return (await import('../../bench/neat-bench.js')).run(argv.filter((a) => a !== '--neat'));
  if (argv.includes('--redis')) return (await import('../../bench/queue-bench.js')).run(argv);
  if (argv.includes('--profile')) return (await import('../../bench/profile-bench.js')).run(argv.filter((a) => a !== '--profile'));
  if (argv.includes('--time-to-walker')) return (await import('../../bench/time-to-walker.js')).run(argv.filter((a) => a !== '--time-to-walker'));
  const { values } = parseArgs({
    args: argv,
    options: {
      ticks: { type: 'string', default: '1200' },
      rounds: { type: 'string', default: '5' },
      'parallel-rounds': { type: 'string', default: '3' },
      'max-workers': { type: 'string' },
      json: { type: 'boolean', default: false },
      'no-native': { type: 'boolean', default: false },
      'no-stock': { type: 'boolean', default: false },
    },
  });
  const ticks = Number(values.ticks);
  const rounds = Number(values.rounds);
  if (!(Number.isInteger(ticks) && ticks > 0 && ticks <= 1e6)) throw new Error('--ticks must be an integer in [1, 1000000]');
  if (!(Number.isInteger(rounds) && rounds > 0 && rounds <= 100)) throw new Error('--rounds must be an integer in [1, 100]');
  const maxWorkers = values['max-workers'] !== undefined ? Number(values['max-workers']) : availableParallelism();
  if (!(Number.isInteger(maxWorkers) && maxWorkers > 0 && maxWorkers <= 256)) throw new Error('--max-workers must be a positive integer');
  const log = (s: string): void => void process.stderr.write(s + '\n');
  const loadBefore = loadavg()[0];

  // Load every engine before timing anything.
  let native = values['no-native'] ? null : await import('../../bench/native/native-bench.js');
  let nativeSkipped: string | null = values['no-native'] ? '--no-native' : null;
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
  const stock = values['no-stock'] ? null : await import('../../bench/stock-ammo.js');
  if (stock) await stock.loadStockAmmo();
  const ammo = await loadAmmoNode();

  // Warm-up (untimed): JIT tiers, caches, the native binary's pages.
  timeOurs(ammo, 240);
  if (native) native.runNative(120, 1);
  if (stock) await stock.runStockAmmo(120, 1);

  const ours: number[] = [];
  const nat: number[] = [];
  const stk: number[] = [];
  const oursCpu: number[] = [];
  const natCpu: number[] = [];
  const stkCpu: number[] = [];
  let oursHeight = 0, oursFell = false, natHeight = 0, natFell = false, stkHeight = 0, stkFell = false;
  for (let r = 0; r < rounds; r++) {
    if (native) {
      const n = native.runNative(ticks, 1);
      nat.push(n.ticks_per_s);
      natCpu.push(n.cpu_rates[0]);
      natHeight = n.sternum_height;
      natFell = n.fell;
    }
    const o = timeOurs(ammo, ticks);
    ours.push(o.rate);
    oursCpu.push(o.cpuRate);
    oursHeight = o.height;
    oursFell = o.fell;
    if (stock) {
      const s = await stock.runStockAmmo(ticks, 1);
      stk.push(s.ticks_per_s);
      stkCpu.push(s.cpu_rates[0]);
      stkHeight = s.sternum_height;
      stkFell = s.fell;
    }
    log(`round ${r + 1}/${rounds}: ours ${ours[r].toFixed(0)}` + (native ? `, native ${nat[r].toFixed(0)}` : '') + (stock ? `, stock ammo ${stk[r].toFixed(0)}` : '') + ' ticks/s');
  }
  const oursS = series(ours, oursCpu, oursHeight, oursFell);
  const natS = native ? series(nat, natCpu, natHeight, natFell) : null;
  const stkS = stock ? series(stk, stkCpu, stkHeight, stkFell) : null;

  // Parallel scaling: 1..maxWorkers workers, each round started together.
  const parallel: Record<string, number> = {};
  const parallelCpu: Record<string, number | null> = {};
  const parallelCores: Record<string, number | null> = {};
  const parallelRounds = Number(values['parallel-rounds']);
  if (!(Number.isInteger(parallelRounds) && parallelRounds > 0 && parallelRounds <= 100)) throw new Error('--parallel-rounds must be an integer in [1, 100]');
  for (let w = 1; w <= maxWorkers; w++) {
    let best: WorkersResult | null = null;
    for (let r = 0; r < parallelRounds; r++) {
      const res = await timeWorkers(w, ticks);
      if (!best || res.total > best.total) best = res;
    }
    parallel[String(w)] = round1(best!.total);
    parallelCpu[String(w)] = best!.perCpuSecond === null ? null : round1(best!.perCpuSecond);
    parallelCores[String(w)] = best!.coresObtained === null ? null : round3(best!.coresObtained);
    log(`${w} worker(s): ${best!.total.toFixed(0)} ticks/s total` +
      (best!.coresObtained === null ? '' : ` on ${best!.coresObtained.toFixed(2)} cores' worth of CPU time, ${best!.perCpuSecond!.toFixed(0)} ticks per CPU-second per worker`));
  }
  const loadAfter = loadavg()[0];

  const ratioNative = natS ? oursS.best / natS.best : null;
  const ratioStock = stkS ? oursS.best / stkS.best : null;
  const ratioNativeCpu = natS ? oursS.cpuBest / natS.cpuBest : null;
  const ratioStockCpu = stkS ? oursS.cpuBest / stkS.cpuBest : null;
  const speedup = (w: number): number | null => (parallel[String(w)] && parallel['1'] ? parallel[String(w)] / parallel['1'] : null);
  const out = {
    ticks,
    rounds,
    ticks_per_s: round1(oursS.best),
    ticks_per_s_median: round1(oursS.median),
    native_ticks_per_s: natS ? round1(natS.best) : null,
    /** Why there is no native row (null: there is). */
    native_skipped: nativeSkipped,
    native_ticks_per_s_median: natS ? round1(natS.median) : null,
    stock_ammo_ticks_per_s: stkS ? round1(stkS.best) : null,
    stock_ammo_ticks_per_s_median: stkS ? round1(stkS.median) : null,
    ratio_vs_native: ratioNative === null ? null : round3(ratioNative),
    ratio_vs_stock_ammo: ratioStock === null ? null : round3(ratioStock),
    stock_ammo_vs_native: natS && stkS ? round3(stkS.best / natS.best) : null,
    cpu_ticks_per_s: round1(oursS.cpuBest),
    native_cpu_ticks_per_s: natS ? round1(natS.cpuBest) : null,
    stock_ammo_cpu_ticks_per_s: stkS ? round1(stkS.cpuBest) : null,
    ratio_vs_native_cpu: ratioNativeCpu === null ? null : round3(ratioNativeCpu),
    ratio_vs_stock_ammo_cpu: ratioStockCpu === null ? null : round3(ratioStockCpu),
    parallel,
    /** Per worker, ticks per CPU-second of its own thread (flat = no contention inside the process). */
    parallel_cpu_ticks_per_s: parallelCpu,
    /** CPU time the workers got during the run / wall time: the cores actually obtained from the machine. */
    parallel_cores_obtained: parallelCores,
    parallel_speedup: Object.fromEntries(Object.keys(parallel).map((w) => [w, round3(speedup(Number(w)) ?? 0)])),
    sternum_height: { ours: round4(oursS.height), native: natS ? round4(natS.height) : null, stock_ammo: stkS ? round4(stkS.height) : null },
    fell: { ours: oursS.fell, native: natS?.fell ?? null, stock_ammo: stkS?.fell ?? null },
    cores: availableParallelism(),
    cpu: cpus()[0]?.model ?? 'unknown',
    load_avg_1min: [round3(loadBefore), round3(loadAfter)],
    wasm_build: WASM_BUILD_ID,
    node: process.version,
  };

  const fmt = (v: number | null | undefined): string => (v === null || v === undefined ? '-' : v.toFixed(0));
  const rows: string[][] = [
    ['engine', 'best ticks/s', 'median', 'x native', 'per CPU-s', 'x native', 'sternum y', 'fell'],
    ['ours (wasm, 1 thread)', fmt(oursS.best), fmt(oursS.median), ratio(oursS.best, natS?.best), fmt(oursS.cpuBest), ratio(oursS.cpuBest, natS?.cpuBest), oursS.height.toFixed(4), String(oursS.fell)],
  ];
  if (natS) rows.push(['native Bullet 3.24 (g++ -O3)', fmt(natS.best), fmt(natS.median), '1.000', fmt(natS.cpuBest), '1.000', natS.height.toFixed(4), String(natS.fell)]);
  if (stkS) rows.push(['stock ammo.js (ammojs-typed)', fmt(stkS.best), fmt(stkS.median), ratio(stkS.best, natS?.best), fmt(stkS.cpuBest), ratio(stkS.cpuBest, natS?.cpuBest), stkS.height.toFixed(4), String(stkS.fell)]);
  const table = [formatTable(rows), '',
    formatTable([['workers', 'total ticks/s', 'speedup', 'per worker', 'cores obtained', 'per CPU-s per worker'],
      ...Object.entries(parallel).map(([w, v]) => [w, v.toFixed(0), (speedup(Number(w)) ?? 0).toFixed(2), (v / Number(w)).toFixed(0),
        parallelCores[w] === null ? '-' : parallelCores[w]!.toFixed(2), parallelCpu[w] === null ? '-' : parallelCpu[w]!.toFixed(0)])]),
    '',
    `ours vs native: ${ratio(oursS.best, natS?.best)} wall, ${ratio(oursS.cpuBest, natS?.cpuBest)} per CPU-second (target >= 0.8); ` +
      `ours vs stock ammo: ${ratio(oursS.best, stkS?.best)} wall, ${ratio(oursS.cpuBest, stkS?.cpuBest)} per CPU-second; ` +
      `${maxWorkers} workers: ${(speedup(maxWorkers) ?? 0).toFixed(2)} x (target >= 1.8 on 2 cores)`,
    `${ticks} timed ticks per round, ${rounds} rounds interleaved; ${availableParallelism()} cores (${out.cpu}); 1-min load ${loadBefore.toFixed(2)} -> ${loadAfter.toFixed(2)}`,
  ].join('\n');
  process.stdout.write(table + '\n');
  if (values.json) process.stdout.write(JSON.stringify(out) + '\n');
  return 0;
}

/** One fresh episode of our SpiderWorld on this thread: preparation untimed, then `ticks` timed ticks. */
function timeOurs(ammo: Awaited<ReturnType<typeof loadAmmoNode>>, ticks: number): { rate: number; cpuRate: number; height: number; fell: boolean } {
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

/** bench/evolve-bench.ts is a script: importing it runs it (it reads --json from process.argv, which still holds ours). */
async function runEvolve(): Promise<number> {
  await import('../../bench/evolve-bench.js');
  return typeof process.exitCode === 'number' ? process.exitCode : 0;
}

function series(rates: number[], cpuRates: number[], height: number, fell: boolean): Series {
  const sorted = [...rates].sort((a, b) => a - b);
  return { rates, best: sorted[sorted.length - 1], median: sorted[Math.floor(sorted.length / 2)], cpuBest: Math.max(...cpuRates), height, fell };
}

function ratio(a: number, b: number | undefined): string {
  return b ? (a / b).toFixed(3) : '-';
}

function formatTable(rows: string[][]): string {
  const widths = rows[0].map((_, c) => Math.max(...rows.map((r) => r[c].length)));
  return rows.map((r, i) => {
    const line = r.map((cell, c) => (c === 0 ? cell.padEnd(widths[c]) : cell.padStart(widths[c]))).join('  ');
    return i === 0 ? `${line}\n${widths.map((w) => '-'.repeat(w)).join('  ')}` : line;
  }).join('\n');
}

const round1 = (v: number): number => Math.round(v * 10) / 10;
const round3 = (v: number): number => Math.round(v * 1000) / 1000;
const round4 = (v: number): number => Math.round(v * 1e4) / 1e4;

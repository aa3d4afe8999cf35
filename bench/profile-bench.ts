/**
 * `arachne bench --profile [--json] [--genome FILE] [--recipe NAME|FILE] [--stage K] [--rounds R]
 *   [--genomes N] [--checkpoint FILE] [--workers W] [--no-pool]`: where a robust evaluation's time
 * goes, and robust evaluations per second per core with and without the phenome cache.
 *
 * Part 1, one evaluation taken apart. The genome (default public/genomes/arachne-walker-rhythm.json)
 * is evaluated on the recipe stage's settings (default: the walker recipe's stage 3, 'robust': 30 s,
 * stall stop 3 s, restNoise 0.02, 2 kicks of 0.3, its 8 draws' seeds), in this thread, the way
 * EvalContext does it (one SpiderWorld reused, reset per episode), with clocks around each part:
 * decode (CPPN -> substrate network + rhythm), world reset (a new Bullet world, bodies and hinges),
 * preparation (the 61 posing ticks), control physics (SpiderWorld.step), network ticks
 * (phenome.tick), the rest of the control tick (sensors, tracker, kicks, loop) and the final hash.
 * Each result is checked against EvalContext.evaluate (same hash, same fitness) so the taken-apart
 * path is the real one. GC pauses (PerformanceObserver 'gc') are inside those parts, shown apart.
 * Worker protocol: structured clone + valibot validation of a request and a result, per message;
 * and (unless --no-pool) the same draws through a one-worker WorkerPool, against this thread.
 *
 * Part 2, robust evaluations per second per core, before and after the phenome cache, measured the
 * same way in the same run: N genomes (default 16: the genome plus mutated copies, or the first N of
 * a training checkpoint's population) raced over the stage's draws (src/evolve/robust.ts, as
 * Trainer.runRobustGeneration does), in this thread (one core), the two variants interleaved R
 * times, each with a fresh EvalContext; the scores must be the same to the bit (equal selection).
 * With --workers W the same through a W-worker pool (bench/profile-worker.ts), per core = / W.
 */
import { parseArgs } from 'node:util';
import { readFileSync } from 'node:fs';
import { availableParallelism, cpus, loadavg } from 'node:os';
import { PerformanceObserver } from 'node:perf_hooks';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { formatTable } from '../src/cli/bench-report.js';
import { SpiderWorld } from '../src/sim/world.js';
import type { AmmoModule } from '../src/sim/ammo-types.js';
import { parseGenomeFile } from '../src/evolve/files/genome-file.js';
import { EvalContext, type EvalRequest, type EvalResult } from '../src/evolve/train/eval-context.js';
import type { Evaluator } from '../src/evolve/train/evaluator.js';
import { EpisodeRunner, type Phenome } from '../src/evolve/episode/episode.js';
import { buildPhenome } from '../src/evolve/hyperneat/controller.js';
import { oscillatorForTask } from '../src/evolve/episode/controller-kinds.js';
import { stageConfig } from '../src/evolve/train/recipe.js';
import { recipeForRun } from '../src/evolve/train/recipe-loop.js';
import type { TrainConfig } from '../src/evolve/train/trainer.js';
import { checkpointGenomes } from './checkpoint-genomes.js';
import { sampledShares } from './profile-sampled.js';
import { Population } from '../src/evolve/neat/index.js';
import type { CppnGenome } from '../src/evolve/genome/genome-types.js';
import { race, raceEpisodes, type RobustScoring } from '../src/evolve/train/robust.js';
import { Rng, deriveSeed } from '../src/core/rng.js';
import { MATH_RULE, withMath } from '../src/core/det-math.js';
import { useDenseKernel } from '../src/evolve/hyperneat/dense-kernel.js';
import { PROTOCOL_VERSION, parseFromWorker, parseToWorker } from '../src/workers/protocol.js';
import { createNodePool } from '../src/workers/node-pool.js';
import { readRecipe } from '../src/cli/train-recipe.js';

const DEFAULT_GENOME = 'public/genomes/arachne-walker-rhythm.json';
const WORKER = (cache: boolean, kernel: boolean): URL => new URL(`./profile-worker.ts?cache=${cache ? 1 : 0}&kernel=${kernel ? 1 : 0}`, import.meta.url);

interface Parts {
  decode: number; reset: number; prep: number; physics: number; network: number; rest: number; hash: number; total: number;
}
const PART_NAMES: (keyof Parts)[] = ['decode', 'reset', 'prep', 'physics', 'network', 'rest', 'hash'];
const PART_LABEL: Record<keyof Parts, string> = {
  decode: 'decode (CPPN -> network + rhythm)', reset: 'world reset (new Bullet world)', prep: 'preparation (61 ticks of physics)',
  physics: 'control physics (SpiderWorld.step)', network: 'network ticks (phenome.tick)', rest: 'sensors, tracker, kicks, loop',
  hash: 'final state hash', total: 'total',
};

const now = (): number => performance.now(); // benchmarks may read the clock; src/ may not

export async function run(argv: string[]): Promise<number> {
  const { values } = parseArgs({
    args: argv,
    options: {
      json: { type: 'boolean', default: false },
      genome: { type: 'string', default: DEFAULT_GENOME },
      recipe: { type: 'string', default: 'walker' },
      stage: { type: 'string', default: '3' },
      rounds: { type: 'string', default: '2' },
      genomes: { type: 'string', default: '16' },
      checkpoint: { type: 'string' },
      workers: { type: 'string', default: '0' },
      'no-pool': { type: 'boolean', default: false },
      seed: { type: 'string', default: '1' },
    },
  });
  const int = (name: string, s: string, lo: number, hi: number): number => {
    const n = Number(s);
    if (!Number.isInteger(n) || n < lo || n > hi) throw new Error(`--${name} must be an integer in [${lo}, ${hi}] (got ${s})`);
    return n;
  };
  const log = (s: string): void => void process.stderr.write(s + '\n');
  const rounds = int('rounds', values.rounds, 1, 100);
  const count = int('genomes', values.genomes, 1, 10000);
  const workers = int('workers', values.workers, 0, 256);
  const seed = int('seed', values.seed, 0, 0xffffffff);
  const file = parseGenomeFile(readFileSync(values.genome, 'utf8'));
  const recipe = recipeForRun(readRecipe(values.recipe), count >= 4 ? count : 4);
  const stage = int('stage', values.stage, 1, recipe.stages.length) - 1;
  const config = stageConfig(recipe, stage, seed, 0);
  const robust: RobustScoring = config.robust ?? { draws: 1, aggregate: 'mean', racing: false, keep: 1 };
  const load0 = loadavg()[0];
  const ammo = await loadAmmoNode();
  const request = (genome: CppnGenome, i: number, k: number): EvalRequest => ({
    index: 0, genome, substrate: config.substrate, oscillator: oscillatorForTask(config.task, config.io), task: config.task,
    sim: config.sim, seconds: config.seconds, seed: deriveSeed(seed, 0, i, k),
    ...(config.stallSeconds ? { stallSeconds: config.stallSeconds } : {}), ...(config.kicks ? { kicks: config.kicks } : {}),
  });
  const draws = Array.from({ length: robust.draws }, (_, k) => request(file.cppn.genome, 0, k));
  log(`profile: ${values.genome} on recipe ${recipe.name} stage ${stage + 1} (${recipe.stages[stage].name}): ${config.seconds} s, ` +
    `${robust.draws} draws, sim ${JSON.stringify(config.sim)}${config.kicks ? `, kicks ${config.kicks.count} x ${config.kicks.strength}` : ''}` +
    `${config.stallSeconds ? `, stall stop ${config.stallSeconds} s` : ''}`);

  // Part 1: one evaluation taken apart, before (JS network loops, a decode per request) and after.
  const gc = gcMeter();
  const parts: Record<'before' | 'after', PartResult> = { before: await profileParts(ammo, config, draws, rounds, gc, false), after: await profileParts(ammo, config, draws, rounds, gc, true) };
  const sampled = { before: await sampledShares(ammo, draws, rounds, false), after: await sampledShares(ammo, draws, rounds, true) };
  useDenseKernel(true);
  const mean = parts.after.mean;
  const ticks = parts.after.ticks;
  const proto = protocolCost(draws[0], { ...fakeResult(), ticks: Math.round(ticks) });
  let pool: { inThreadMs: number; poolMs: number; overheadMs: number } | null = null;
  if (!values['no-pool']) pool = await poolRoundTrip(draws, mean.total);

  const pct = (v: number, of: number): string => `${((100 * v) / of).toFixed(1)}%`;
  const B = parts.before.mean;
  const lines = [
    `one evaluation, mean of ${parts.after.count} (${robust.draws} draws x ${rounds} rounds; ${ticks.toFixed(0)} control ticks each, ` +
      `${parts.after.fell} fell; same bits as EvalContext.evaluate: ${parts.before.sameBits && parts.after.sameBits ? 'yes' : 'NO'})`,
    formatTable([['part', 'before ms', 'share', 'after ms', 'share'],
      ...PART_NAMES.map((p) => [PART_LABEL[p], B[p].toFixed(2), pct(B[p], B.total), mean[p].toFixed(2), pct(mean[p], mean.total)]),
      [PART_LABEL.total, B.total.toFixed(2), '100.0%', mean.total.toFixed(2), '100.0%']]),
    '(before: the JS network loops and a decode per request, as before this benchmark; after: the wasm network kernel; the',
    'decode is per request here in both, the phenome cache saves it for a genome\'s later draws: part 2)',
    `after: physics (reset + preparation + control steps) ${pct(mean.reset + mean.prep + mean.physics, mean.total)}; ` +
      `network ticks ${(1000 * mean.network / Math.max(1, ticks - 61)).toFixed(1)} us each (before ${(1000 * B.network / Math.max(1, ticks - 61)).toFixed(1)}); ` +
      `physics ${(ticks / ((mean.prep + mean.physics) / 1000)).toFixed(0)} ticks/s`,
    `the same draws through EvalContext (no clocks inside), V8's sampling profiler: before ${shares(sampled.before)}; after ${shares(sampled.after)}`,
    `GC pauses: ${parts.before.gcMs.toFixed(2)} / ${parts.after.gcMs.toFixed(2)} ms per evaluation before / after (inside the parts above)`,
    `worker protocol per evaluation: request ${proto.requestMs.toFixed(3)} ms (${proto.requestBytes} bytes as JSON), result ${proto.resultMs.toFixed(3)} ms ` +
      `(structured clone + validation), ${pct(proto.requestMs + proto.resultMs, mean.total)} of an evaluation`,
    pool ? `one-worker pool: ${pool.poolMs.toFixed(1)} ms per evaluation against ${pool.inThreadMs.toFixed(1)} ms in this thread (${pool.overheadMs >= 0 ? '+' : ''}${pool.overheadMs.toFixed(1)} ms: messages, scheduling, noise)` : 'one-worker pool: skipped (--no-pool)',
  ];
  process.stdout.write(lines.join('\n') + '\n\n');

  // Part 2: robust evaluations/s per core, before and after, and each change alone.
  const genomes = values.checkpoint ? checkpointGenomes(values.checkpoint, count) : mutatedCopies(file.cppn.genome, config, count, seed);
  const source = values.checkpoint ? `the first ${genomes.length} genomes of ${values.checkpoint}` : `the genome and ${genomes.length - 1} mutated copies`;
  const variants = VARIANTS;
  const runs: Record<string, { evals: number; seconds: number; cpuSeconds: number; decodes: number; scores: number[] }[]> = Object.fromEntries(variants.map((v) => [v.key, []]));
  const poolRuns: Record<string, { evals: number; seconds: number }[]> = { before: [], after: [] };
  const raced = (ev: Evaluator) => race(genomes.length, robust, async (pairs) => {
    const reqs = pairs.map(([i, k], n) => ({ ...request(genomes[i], i, k), index: n }));
    return (await ev.evaluate(reqs)).map((r) => r.fitness);
  });
  for (let r = 0; r < rounds; r++) {
    for (const v of variants) {
      useDenseKernel(v.kernel);
      const ctx = new EvalContext(ammo, { phenomeCache: v.cache ? undefined : 0 });
      const ev = inThread(ctx);
      const c0 = process.cpuUsage();
      const t0 = now();
      const outcome = await raced(ev);
      const seconds = (now() - t0) / 1000;
      const c = process.cpuUsage(c0);
      runs[v.key].push({ evals: ev.count, seconds, cpuSeconds: (c.user + c.system) / 1e6, decodes: ctx.phenomes.misses, scores: outcome.scores });
      ctx.dispose();
      log(`round ${r + 1}/${rounds}, ${v.label}: ${ev.count} episodes in ${seconds.toFixed(1)} s, ${ctx.phenomes.misses} decodes`);
    }
    useDenseKernel(true);
    if (workers > 0) {
      for (const v of variants.filter((x) => x.key === 'before' || x.key === 'after')) {
        const p = createNodePool(workers, {}, WORKER(v.cache, v.kernel));
        try {
          await p.evaluate(draws.slice(0, workers)); // start-up and warm-up, untimed
          let evals = 0;
          const counting: Evaluator = { workers, evaluate: async (reqs) => { evals += reqs.length; return p.evaluate(reqs); }, close: () => p.close() };
          const t0 = now();
          await raced(counting);
          poolRuns[v.key].push({ evals, seconds: (now() - t0) / 1000 });
          log(`round ${r + 1}/${rounds}, ${workers} workers, ${v.label}: ${evals} episodes in ${((now() - t0) / 1000).toFixed(1)} s`);
        } finally {
          await p.close();
        }
      }
    }
  }
  const same = variants.every((v) => runs[v.key].every((x, i) => JSON.stringify(x.scores) === JSON.stringify(runs.before[i].scores)));
  const best = (xs: { evals: number; seconds: number }[]): number => Math.max(...xs.map((x) => x.evals / x.seconds));
  const bestCpu = (xs: { evals: number; cpuSeconds: number }[]): number => Math.max(...xs.map((x) => x.evals / x.cpuSeconds));
  const before = best(runs.before), after = best(runs.after);
  const beforeCpu = bestCpu(runs.before), afterCpu = bestCpu(runs.after);
  const rows = [['', 'episodes', 'decodes', 'best evals/s', 'per CPU-s', 'x before (CPU-s)'],
    ...variants.map((v) => [v.label, String(runs[v.key][0].evals), String(runs[v.key][0].decodes), best(runs[v.key]).toFixed(3), bestCpu(runs[v.key]).toFixed(3), (bestCpu(runs[v.key]) / beforeCpu).toFixed(3)])];
  const poolBefore = poolRuns.before.length ? best(poolRuns.before) / workers : null;
  const poolAfter = poolRuns.after.length ? best(poolRuns.after) / workers : null;
  const load1 = loadavg()[0];
  process.stdout.write([
    `robust evaluations per core: ${source}, ${robust.draws} draws ${robust.racing ? 'raced' : 'each'} (${raceEpisodes(genomes.length, robust)} episodes), in this thread, ${rounds} rounds interleaved`,
    formatTable(rows),
    `after / before: ${(after / before).toFixed(3)} wall, ${(afterCpu / beforeCpu).toFixed(3)} per CPU-second; same scores to the bit in every variant (equal selection): ${same ? 'yes' : 'NO'}`,
    ...(poolBefore !== null && poolAfter !== null ? [`${workers}-worker pool, evals/s per core: before ${poolBefore.toFixed(3)}, after ${poolAfter.toFixed(3)} (x ${(poolAfter / poolBefore).toFixed(3)})`] : []),
    `${availableParallelism()} cores (${cpus()[0]?.model ?? 'unknown'}); 1-min load ${load0.toFixed(2)} -> ${load1.toFixed(2)}`,
  ].join('\n') + '\n');
  if (values.json) {
    const r3 = (v: number): number => Math.round(v * 1000) / 1000;
    const ms = (m: Parts): Record<string, number> => Object.fromEntries(Object.entries(m).map(([k, v]) => [k, r3(v)]));
    process.stdout.write(JSON.stringify({
      genome: values.genome, recipe: recipe.name, stage: stage + 1, seconds: config.seconds, draws: robust.draws,
      evaluation_ms: { before: ms(B), after: ms(mean) },
      sampled_share: { before: rounded(sampled.before), after: rounded(sampled.after) },
      control_ticks: r3(ticks), same_bits: parts.before.sameBits && parts.after.sameBits, gc_ms_per_evaluation: { before: r3(parts.before.gcMs), after: r3(parts.after.gcMs) },
      protocol_ms: { request: proto.requestMs, result: proto.resultMs }, pool_ms: pool,
      robust: {
        genomes: genomes.length, episodes: runs.before[0].evals,
        variants: Object.fromEntries(variants.map((v) => [v.key, { decodes: runs[v.key][0].decodes, evals_per_s: r3(best(runs[v.key])), cpu_evals_per_s: r3(bestCpu(runs[v.key])) }])),
        ratio: r3(after / before), ratio_cpu: r3(afterCpu / beforeCpu), same_scores: same,
        ...(poolBefore !== null && poolAfter !== null ? { workers, pool_evals_per_s_per_core_before: r3(poolBefore), pool_evals_per_s_per_core_after: r3(poolAfter) } : {}),
      },
      cores: availableParallelism(), load_avg_1min: [r3(load0), r3(load1)], node: process.version,
    }) + '\n');
  }
  return parts.before.sameBits && parts.after.sameBits && same ? 0 : 1;
}

const VARIANTS = [
  { key: 'before', label: 'before (decode every request, JS network)', cache: false, kernel: false },
  { key: 'cache', label: 'phenome cache only', cache: true, kernel: false },
  { key: 'kernel', label: 'wasm network kernel only', cache: false, kernel: true },
  { key: 'after', label: 'after (both)', cache: true, kernel: true },
] as const;

const shares = (s: Record<string, number>): string => Object.entries(s).map(([k, v]) => `${k} ${(100 * v).toFixed(1)}%`).join(', ');
const rounded = (s: Record<string, number>): Record<string, number> => Object.fromEntries(Object.entries(s).map(([k, v]) => [k, Math.round(v * 1000) / 1000]));

interface PartResult { mean: Parts; ticks: number; count: number; fell: number; sameBits: boolean; gcMs: number }

/** Part 1 for one variant: every draw `rounds` times through EpisodeProfiler, each checked against EvalContext. */
async function profileParts(ammo: AmmoModule, config: TrainConfig, draws: EvalRequest[], rounds: number, gc: ReturnType<typeof gcMeter>, kernel: boolean): Promise<PartResult> {
  useDenseKernel(kernel);
  const profiler = new EpisodeProfiler(ammo, config.sim);
  const check = new EvalContext(ammo, { phenomeCache: 0 });
  try {
    profiler.profile(draws[0]); // warm-up (JIT)
    const samples: { parts: Parts; ticks: number; fell: boolean }[] = [];
    let sameBits = true;
    let gcMs = 0;
    for (let r = 0; r < rounds; r++) {
      for (const req of draws) {
        await gc.flush();
        const g0 = gc.ms();
        const s = profiler.profile(req);
        await gc.flush();
        gcMs += gc.ms() - g0;
        samples.push(s);
        const ref = check.evaluate(req);
        if (ref.hash !== s.result.hash || ref.fitness !== s.result.fitness) sameBits = false;
      }
    }
    const mean = Object.fromEntries([...PART_NAMES, 'total'].map((p) => [p, samples.reduce((a, s) => a + s.parts[p as keyof Parts], 0) / samples.length])) as unknown as Parts;
    return { mean, ticks: samples.reduce((a, s) => a + s.ticks, 0) / samples.length, count: samples.length, fell: samples.filter((s) => s.fell).length, sameBits, gcMs: gcMs / samples.length };
  } finally {
    check.dispose();
    profiler.dispose();
  }
}

/** EvalContext's evaluation path with a clock around each part (one world, reset per episode, as EvalContext). */
class EpisodeProfiler {
  private readonly world: SpiderWorld;
  private readonly runner = new EpisodeRunner();
  private t = { reset: 0, prep: 0, physics: 0, network: 0, hash: 0 };

  constructor(ammo: AmmoModule, sim: TrainConfig['sim']) {
    this.world = new SpiderWorld(ammo, sim);
    const w = this.world;
    const { reset, step, hash } = { reset: w.reset.bind(w), step: w.step.bind(w), hash: w.hash.bind(w) };
    // Own properties shadow the prototype's, and SpiderWorld calls this.step from prepare() too.
    w.reset = (...a) => { const t0 = now(); reset(...a); this.t.reset += now() - t0; };
    w.step = (actions) => {
      const prep = !w.inControl;
      const t0 = now();
      step(actions);
      this.t[prep ? 'prep' : 'physics'] += now() - t0;
    };
    w.hash = () => { const t0 = now(); const h = hash(); this.t.hash += now() - t0; return h; };
  }

  profile(req: EvalRequest): { parts: Parts; ticks: number; fell: boolean; result: { hash: string; fitness: number } } {
    return withMath(req.math ?? MATH_RULE, () => {
      this.t = { reset: 0, prep: 0, physics: 0, network: 0, hash: 0 };
      const t0 = now();
      const inner = buildPhenome(req);
      const decode = now() - t0;
      const timed: Phenome = { tick: (i, o) => { const s = now(); inner.tick(i, o); this.t.network += now() - s; } };
      const t1 = now();
      const r = this.runner.run(this.world, timed, {
        task: req.task, seconds: req.seconds, seed: req.seed, io: req,
        ...(req.stallSeconds ? { stallSeconds: req.stallSeconds } : {}), ...(req.kicks ? { kicks: req.kicks } : {}),
      });
      const episode = now() - t1;
      const { reset, prep, physics, network, hash } = this.t;
      const parts: Parts = { decode, reset, prep, physics, network, hash, rest: episode - reset - prep - physics - network - hash, total: decode + episode };
      return { parts, ticks: this.world.prepTicks + this.world.controlTicks, fell: r.fell, result: { hash: r.hash, fitness: r.nan ? 0 : r.fitness.value } };
    });
  }

  dispose(): void { this.world.dispose(); }
}

/** Sums GC pause durations (entries arrive asynchronously: flush() before reading). */
function gcMeter(): { ms: () => number; flush: () => Promise<void> } {
  let total = 0;
  const obs = new PerformanceObserver((list) => { for (const e of list.getEntries()) total += e.duration; });
  obs.observe({ entryTypes: ['gc'] });
  return { ms: () => total, flush: () => new Promise((r) => setTimeout(r, 50)) };
}

/** Per message: structured clone (what postMessage does) plus the receiver's validation. */
function protocolCost(req: EvalRequest, result: EvalResult): { requestMs: number; resultMs: number; requestBytes: number } {
  const reps = 300;
  const time = (f: () => void): number => {
    for (let i = 0; i < 20; i++) f();
    const t0 = now();
    for (let i = 0; i < reps; i++) f();
    return (now() - t0) / reps;
  };
  const toWorker = { v: PROTOCOL_VERSION, type: 'evaluate' as const, job: 0, request: req };
  const fromWorker = { v: PROTOCOL_VERSION, type: 'result' as const, job: 0, result };
  return {
    requestMs: Math.round(time(() => parseToWorker(structuredClone(toWorker))) * 1e4) / 1e4,
    resultMs: Math.round(time(() => parseFromWorker(structuredClone(fromWorker))) * 1e4) / 1e4,
    requestBytes: JSON.stringify(toWorker).length,
  };
}

function fakeResult(): EvalResult {
  return { index: 0, fitness: 8.9, terms: { distance: 18.6, progress: 17.1, lateral: 1.2, lifespan: 30, leaps: 0, scheduled: 30, stalledAt: -1 }, fell: false, fellAt: null, distance: 18.6, nan: false, hash: '0123456789abcdef' };
}

/** The draws through a one-worker pool (after an untimed warm-up batch), per evaluation, against this thread's mean. */
async function poolRoundTrip(draws: EvalRequest[], inThreadMs: number): Promise<{ inThreadMs: number; poolMs: number; overheadMs: number }> {
  const pool = createNodePool(1, {}, WORKER(false, true));
  try {
    await pool.evaluate(draws);
    const t0 = now();
    await pool.evaluate(draws);
    const poolMs = (now() - t0) / draws.length;
    const r = (v: number): number => Math.round(v * 100) / 100;
    return { inThreadMs: r(inThreadMs), poolMs: r(poolMs), overheadMs: r(poolMs - inThreadMs) };
  } finally {
    await pool.close();
  }
}

/** An Evaluator over one EvalContext in this thread, counting episodes. */
function inThread(ctx: EvalContext): Evaluator & { count: number } {
  const ev = {
    workers: 1, count: 0,
    evaluate: async (reqs: readonly EvalRequest[]) => { ev.count += reqs.length; return reqs.map((r) => ctx.evaluate(r)); },
    close: async () => undefined,
  };
  return ev;
}

/** The genome plus mutated copies, as `train --init` starts a population (the stage's NEAT parameters). */
function mutatedCopies(genome: CppnGenome, config: TrainConfig, n: number, seed: number): CppnGenome[] {
  const params = { ...config.neat, populationSize: Math.max(n, 4) };
  return Population.create(params, new Rng(deriveSeed(seed, 0x50524f46)), genome).ask().slice(0, n); // 'PROF'
}

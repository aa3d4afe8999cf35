/**
 * `arachne bench --racing [--json] [--checkpoint FILE] [--genomes N] [--recipe NAME|FILE] [--stage K]
 *   [--seed S] [--keep Q,Q...]`: robust evaluations (genomes scored over K draws) per CPU-second, scored every draw
 * against raced and stopped early, and whether the cheaper scoring selects the same genomes.
 *
 * One population (the first N genomes of a training checkpoint, or of NEAT's minimal seed's mutated
 * copies without one) is scored on a recipe stage's settings (default: the walker recipe's stage 3,
 * 30 s, 8 draws, 2 kicks), in this thread (one core), each way with a fresh EvalContext:
 *   before         every draw as robust scoring ran when issue 10 was filed: a decode per request
 *                  (no phenome cache) and the JS network loops (no wasm kernel);
 *   every draw     K draws per genome, to the episode's end or a fall, with the phenome cache and
 *                  the kernel: the truth the others are judged by (before scores the same, to the bit);
 *   raced          successive halving (robust.ts): rungs of 1, 2, 4, ... K draws, the better half on;
 *   raced + stall  the same with the stage's stall stop (an episode ends once the spider stopped);
 *   raced, keep Q  (--keep Q,...) racing that keeps the fraction Q after each rung instead of the stage's.
 * Before and every draw run paired, each episode both ways back to back (which first alternates),
 * with each episode's CPU time kept: this machine's CPU-s per tick drifts by 15-40% between runs
 * minutes apart, so ratios of separate runs are not to be trusted. A raced way is then run on its
 * own (its CPU-s), and its paired CPU-s is what every draw spent on the same episodes: the paired
 * ratio (before's CPU-s over that) is the figure drift does not move.
 * Draw k of genome i has the same seed in every way, so a raced draw is the very episode of the
 * every-draw run (checked: the same fitness to the bit), and racing changes only which draws run.
 *
 * Selection quality, against the every-draw aggregates (the truth): each way's champion (its best
 * score) and its true aggregate and true rank, and how many of the true top tenth are in each way's
 * top tenth. Equal selection = the same champion, or one whose true aggregate is as good.
 */
import { parseArgs } from 'node:util';
import { availableParallelism, cpus, loadavg } from 'node:os';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { formatTable } from '../src/cli/bench-report.js';
import { EvalContext, type EvalRequest } from '../src/evolve/train/eval-context.js';
import { oscillatorForTask } from '../src/evolve/episode/controller-kinds.js';
import { stageConfig } from '../src/evolve/train/recipe.js';
import { recipeForRun } from '../src/evolve/train/recipe-loop.js';
import { checkpointGenomes } from './checkpoint-genomes.js';
import { Population } from '../src/evolve/neat/index.js';
import { aggregate, race, type RobustScoring } from '../src/evolve/train/robust.js';
import { Rng, deriveSeed } from '../src/core/rng.js';
import { readRecipe } from '../src/cli/train-recipe.js';
import { intArg } from '../src/cli/args.js';
import { useDenseKernel } from '../src/evolve/hyperneat/dense-kernel.js';
import type { CppnGenome } from '../src/evolve/genome/genome-types.js';

interface Way { key: string; label: string; racing: boolean; stall: boolean; keep?: number }
const WAYS: readonly Way[] = [
  { key: 'before', label: 'every draw, before (no cache, JS network)', racing: false, stall: false },
  { key: 'every', label: 'every draw', racing: false, stall: false },
  { key: 'raced', label: 'raced', racing: true, stall: false },
  { key: 'stall', label: 'raced + stall stop', racing: true, stall: true },
];

interface WayRun {
  key: string; label: string; episodes: number; ticks: number; cpuSeconds: number; scores: number[]; fitness: number[][];
  /** What the paired pass spent on this way's episodes (null: the stall stop runs episodes of its own). */
  pairedCpu: number | null;
}

export async function run(argv: string[]): Promise<number> {
  const { values } = parseArgs({
    args: argv,
    options: {
      json: { type: 'boolean', default: false },
      checkpoint: { type: 'string' },
      genomes: { type: 'string', default: '64' },
      recipe: { type: 'string', default: 'walker' },
      stage: { type: 'string', default: '3' },
      seed: { type: 'string', default: '1' },
      keep: { type: 'string', default: '' },
    },
  });
  const log = (s: string): void => void process.stderr.write(s + '\n');
  const count = intArg('genomes', values.genomes, 10, 10000);
  const keeps = values.keep ? values.keep.split(',').map(Number) : [];
  for (const q of keeps) if (!(q > 0 && q <= 1)) throw new Error(`--keep: each fraction must be in (0, 1] (got ${values.keep})`);
  const seed = intArg('seed', values.seed, 0, 0xffffffff);
  const recipe = recipeForRun(readRecipe(values.recipe), count);
  const stage = intArg('stage', values.stage, 1, recipe.stages.length) - 1;
  const config = stageConfig(recipe, stage, seed, 0);
  const robust: RobustScoring = config.robust ?? { draws: 1, aggregate: 'mean', racing: false, keep: 1 };
  if (robust.draws < 2) throw new Error(`stage ${stage + 1} scores ${robust.draws} draw: nothing to race`);
  const genomes = values.checkpoint ? checkpointGenomes(values.checkpoint, count) : seedCopies(config.neat, count, seed);
  const source = values.checkpoint ? `the first ${genomes.length} genomes of ${values.checkpoint}` : `${genomes.length} mutated copies of NEAT's seed`;
  const load0 = loadavg()[0];
  const ammo = await loadAmmoNode();
  const request = (i: number, k: number, stall: boolean): EvalRequest => ({
    index: 0, genome: genomes[i], substrate: config.substrate, oscillator: oscillatorForTask(config.task, config.io), task: config.task,
    sim: config.sim, seconds: config.seconds, seed: deriveSeed(seed, 0x52414345, i, k), // 'RACE'
    ...(stall && config.stallSeconds ? { stallSeconds: config.stallSeconds } : {}), ...(config.kicks ? { kicks: config.kicks } : {}),
  });
  log(`racing: ${source}, recipe ${recipe.name} stage ${stage + 1} (${recipe.stages[stage].name}): ${config.seconds} s, ${robust.draws} draws, ` +
    `aggregate ${robust.aggregate}, keep ${robust.keep}, stall stop ${config.stallSeconds ?? 0} s`);

  const ways: Way[] = [...WAYS, ...keeps.map((q) => ({ key: `keep ${q}`, label: `raced, keep ${q}`, racing: true, stall: false, keep: q }))];
  const runs: Record<string, WayRun> = {};
  // Before and every draw, paired: each episode is run both ways back to back (which one first
  // alternates), so that the machine's drift over a run's minutes (CPU-s per tick moved by 15-40%
  // between runs here) falls on both alike. Each episode's cost, CPU-s and physics ticks, is kept.
  const cost: { cpu: number; before: number; ticks: number }[][] = genomes.map(() => []);
  const contexts = { before: new EvalContext(ammo, { phenomeCache: 0 }), every: new EvalContext(ammo, {}) };
  const timed = (way: 'before' | 'every', i: number, k: number): { fitness: number; ticks: number; cpu: number } => {
    useDenseKernel(way === 'every');
    const e0 = process.cpuUsage();
    const r = contexts[way].evaluate(request(i, k, false));
    const e = process.cpuUsage(e0);
    return { fitness: r.fitness, ticks: r.ticks ?? 0, cpu: (e.user + e.system) / 1e6 };
  };
  const paired: Record<'before' | 'every', number[][]> = { before: genomes.map(() => []), every: genomes.map(() => []) };
  for (let i = 0; i < genomes.length; i++) {
    for (let k = 0; k < robust.draws; k++) {
      const got: Partial<Record<'before' | 'every', ReturnType<typeof timed>>> = {};
      for (const way of (i + k) % 2 ? ['before', 'every'] as const : ['every', 'before'] as const) got[way] = timed(way, i, k);
      cost[i][k] = { cpu: got.every!.cpu, before: got.before!.cpu, ticks: got.every!.ticks };
      paired.before[i].push(got.before!.fitness);
      paired.every[i].push(got.every!.fitness);
    }
  }
  contexts.before.dispose();
  contexts.every.dispose();
  const all = cost.flat();
  const totalTicks = all.reduce((a, c) => a + c.ticks, 0);
  for (const key of ['before', 'every'] as const) {
    const cpu = all.reduce((a, c) => a + (key === 'before' ? c.before : c.cpu), 0);
    const scores = paired[key].map((f) => aggregate(f, robust.aggregate));
    runs[key] = { key, label: WAYS.find((w) => w.key === key)!.label, episodes: all.length, ticks: totalTicks, cpuSeconds: cpu, scores, fitness: paired[key], pairedCpu: cpu };
    log(`${runs[key].label} (paired): ${all.length} episodes, ${totalTicks} ticks, ${cpu.toFixed(1)} CPU-s`);
  }
  for (const way of ways.filter((w) => w.racing)) {
    useDenseKernel(true);
    const ctx = new EvalContext(ammo, {});
    let episodes = 0, ticks = 0;
    const ran: [number, number][] = [];
    const c0 = process.cpuUsage();
    const outcome = await race(genomes.length, { ...robust, racing: true, keep: way.keep ?? robust.keep }, async (pairs) => pairs.map(([i, k]) => {
      const r = ctx.evaluate(request(i, k, way.stall));
      episodes++;
      ticks += r.ticks ?? 0;
      ran.push([i, k]);
      return r.fitness;
    }));
    const c = process.cpuUsage(c0);
    ctx.dispose();
    const pairedCpu = way.stall ? null : ran.reduce((a, [i, k]) => a + cost[i][k].cpu, 0);
    runs[way.key] = { key: way.key, label: way.label, episodes, ticks, cpuSeconds: (c.user + c.system) / 1e6, ...outcome, pairedCpu };
    log(`${way.label}: ${episodes} episodes, ${ticks} ticks, ${runs[way.key].cpuSeconds.toFixed(1)} CPU-s`);
  }
  useDenseKernel(true);

  const truth = runs.every.fitness.map((f) => aggregate(f, robust.aggregate));
  const order = (scores: number[]): number[] => scores.map((_, i) => i).sort((a, b) => scores[b] - scores[a] || a - b);
  const trueOrder = order(truth);
  const trueRank = new Map(trueOrder.map((g, r) => [g, r + 1]));
  const tenth = Math.max(1, Math.round(genomes.length / 10));
  const trueTop = new Set(trueOrder.slice(0, tenth));
  // Racing without the stall stop runs a subset of the every-draw episodes: the same fitness, draw by draw.
  const sameDraws = runs.raced.fitness.every((f, i) => f.every((x, k) => Object.is(x, runs.every.fitness[i][k])))
    && runs.before.fitness.every((f, i) => f.every((x, k) => Object.is(x, runs.every.fitness[i][k])));
  const base = genomes.length / runs.before.cpuSeconds;
  const every = genomes.length / runs.every.cpuSeconds;
  const rows = ways.map((w) => runs[w.key]).map((r) => {
    const champ = order(r.scores)[0];
    const top = order(r.scores).slice(0, tenth).filter((g) => trueTop.has(g)).length;
    return {
      way: r.key, label: r.label, episodes: r.episodes, ticks: r.ticks, cpu_seconds: round(r.cpuSeconds),
      genomes_per_cpu_s: round(genomes.length / r.cpuSeconds), ratio: round(genomes.length / r.cpuSeconds / base),
      ratio_every: round(genomes.length / r.cpuSeconds / every),
      ticks_per_cpu_s: Math.round(r.ticks / r.cpuSeconds), champion: champ, champion_true: round(truth[champ]),
      champion_true_rank: trueRank.get(champ)!, top_tenth_kept: top,
      episode_cpu_seconds: r.pairedCpu === null ? null : round(r.pairedCpu),
      ratio_paired: r.pairedCpu === null ? null : round(runs.before.cpuSeconds / r.pairedCpu),
    };
  });
  process.stdout.write([
    `robust evaluations per core: ${source}, ${robust.draws} draws of ${config.seconds} s, in this thread`,
    formatTable([['', 'episodes', 'physics ticks', 'CPU-s', 'genomes / CPU-s', 'x before', 'x every draw', 'paired CPU-s', 'x before, paired', 'champion', 'its true score', 'true rank', `true top ${tenth} kept`],
      ...rows.map((r) => [r.label, String(r.episodes), String(r.ticks), r.cpu_seconds.toFixed(1), r.genomes_per_cpu_s.toFixed(3), r.ratio.toFixed(2), r.ratio_every.toFixed(2),
        r.episode_cpu_seconds === null ? '-' : r.episode_cpu_seconds.toFixed(1), r.ratio_paired === null ? '-' : r.ratio_paired.toFixed(2),
        `#${r.champion}`, r.champion_true.toFixed(3), String(r.champion_true_rank), `${r.top_tenth_kept} of ${tenth}`])]),
    `true best score ${truth[trueOrder[0]].toFixed(3)} (#${trueOrder[0]}); raced and before draws equal the every-draw run's to the bit: ${sameDraws ? 'yes' : 'NO'}`,
    'paired: before and every draw ran each episode back to back; a raced way\'s paired CPU-s is what every draw spent on its episodes,',
    'the figure that the machine\'s drift between runs does not move (CPU-s: the way run on its own, after the paired pass)',
    `${availableParallelism()} cores (${cpus()[0]?.model ?? 'unknown'}); 1-min load ${load0.toFixed(2)} -> ${loadavg()[0].toFixed(2)}`,
  ].join('\n') + '\n');
  if (values.json) {
    process.stdout.write(JSON.stringify({
      source, recipe: recipe.name, stage: stage + 1, seconds: config.seconds, draws: robust.draws, genomes: genomes.length,
      ways: rows, true_best: round(truth[trueOrder[0]]), same_draws: sameDraws, cores: availableParallelism(), node: process.version,
    }) + '\n');
  }
  return sameDraws ? 0 : 1;
}

const round = (v: number): number => Math.round(v * 1000) / 1000;

/** Mutated copies of NEAT's minimal seed, as a recipe's first generation is. */
function seedCopies(neat: Parameters<typeof Population.create>[0], n: number, seed: number): CppnGenome[] {
  return Population.create({ ...neat, populationSize: n }, new Rng(deriveSeed(seed, 0x52414345))).ask().slice(0, n);
}

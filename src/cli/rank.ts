/**
 * `arachne rank (CHECKPOINT.json | FILE.json...) [--seeds 8] [--seed 1] [--seconds T] [--sim k=v,...]
 *   [--stall-stop S] [--workers N] [--top 10] [--out BEST.json] [--json]`
 *
 * Re-evaluates controllers on the same N seeds and ranks them by mean fitness (src/evolve/train/seed-rank.ts).
 * A training checkpoint ranks its run's champion and every genome of its next generation, evaluated
 * as the run evaluates (task, physics, episode, stall stop, lead); `--out` writes the first as a
 * genome file whose recorded fitness is its evaluation on the median seed (so `replay` reproduces it)
 * and whose notes give the mean. Genome files are each evaluated as recorded (their physics, episode
 * length, stall stop and lead). With `--sim restNoise=0.05` every seed starts from a perturbed pose:
 * the way to tell a robust gait from one that only works from the exact rest pose.
 */
import { parseArgs } from 'node:util';
import { readFileSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { validateSimParams } from '../sim/params.js';
import { loadAmmoNode } from '../sim/load-ammo-node.js';
import { SerialEvaluator, type Evaluator } from '../evolve/train/evaluator.js';
import { Trainer, runController, type TrainConfig, type TrainerCheckpoint, CHECKPOINT_FORMAT } from '../evolve/train/trainer.js';
import { leadRequest } from '../evolve/train/lead-config.js';
import { RECIPE_CHECKPOINT_FORMAT } from '../evolve/train/recipe.js';
import { TASK_RULES, isTaskName } from '../evolve/episode/tasks.js';
import { rankRequests, rankResults, rankSeeds, type RankCandidate, type RankEntry } from '../evolve/train/seed-rank.js';
import { championFile } from '../evolve/train/champion-file.js';
import { parseGenomeFile, type GenomeFile } from '../evolve/files/genome-file.js';
import { fileRequest, type FileRequestOverrides } from '../evolve/train/file-request.js';
import type { CppnGenome } from '../evolve/genome/genome-types.js';
import { MATH_RULE } from '../core/det-math.js';
import { createNodePool } from '../workers/node-pool.js';
import { writeGenomeFile } from './genome-io.js';
import { intArg, numArg, printHelp, simOverridesArg } from './args.js';
import { MAX_SOFT_START } from '../evolve/hyperneat/soft-start.js';

/** Index of the lower median of `xs` (ties: the first). */
function medianIndex(xs: readonly number[]): number {
  const order = xs.map((_, i) => i).sort((a, b) => xs[a] - xs[b] || a - b);
  return order[Math.floor((xs.length - 1) / 2)];
}

function readJson(path: string): unknown {
  try {
    return JSON.parse(readFileSync(path, 'utf8'));
  } catch (err) {
    throw new Error(`cannot read ${path}: ${(err as Error).message}`);
  }
}

function checkedSim(sim: Record<string, unknown>, where: string): Record<string, number | string> {
  const r = validateSimParams(sim);
  if (!r.ok) throw new Error(`${where}: ${r.errors.join('; ')}`);
  return sim as Record<string, number | string>;
}

/** What the command line changes for every candidate (absent: each candidate's own). */
interface RankOverrides {
  sim: Record<string, unknown>;
  seconds?: number;
  stallSeconds?: number;
  /** --soft-start S: every candidate run with this soft start (hyperneat/soft-start.ts; 0: none). */
  softStart?: number;
}

/** `r` with the command line's soft start, if it gave one. */
function withSoftStart<R extends { softStart?: number }>(r: R, s: number | undefined): R {
  if (s === undefined) return r;
  const { softStart: _, ...rest } = r;
  return (s > 0 ? { ...rest, softStart: s } : rest) as R;
}

/** The run's champion and next generation, evaluated as the run evaluates (its config). */
function fromCheckpoint(config: TrainConfig, genomes: CppnGenome[], labels: string[], o: RankOverrides): RankCandidate[] {
  const lead = config.lead;
  const stallSeconds = o.stallSeconds ?? config.stallSeconds ?? 0;
  return genomes.map((genome, i) => {
    const sim = checkedSim({ ...config.sim, ...o.sim }, labels[i]);
    return {
      label: labels[i],
      request: (seed) => withSoftStart({
        genome, ...runController(config),
        sim, seconds: o.seconds ?? config.seconds, seed,
        ...(stallSeconds ? { stallSeconds } : {}),
        // The run's own lead for this seed (a handover pool picks one per seed, as training does).
        ...(lead ? { lead: leadRequest(lead, seed) } : {}),
      }, o.softStart),
    };
  });
}

/**
 * A genome file, evaluated as recorded (physics, episode length, stall stop, lead) but, as rank
 * has always done, under today's task and math rules and without its kicks: one measure for
 * files of every session.
 */
function fromFile(path: string, file: GenomeFile, o: RankOverrides): RankCandidate {
  if (!isTaskName(file.task)) throw new Error(`${path}: cannot rank task ${file.task}`);
  const overrides: FileRequestOverrides = { sim: o.sim, seconds: o.seconds, stallSeconds: o.stallSeconds, rules: TASK_RULES, math: MATH_RULE, kicks: null };
  return {
    label: path,
    request: (seed) => {
      try {
        return withSoftStart(fileRequest(file, { ...overrides, seed }), o.softStart);
      } catch (err) {
        throw new Error(`${path}: ${(err as Error).message}`);
      }
    },
  };
}

const HELP = `usage: arachne rank CHECKPOINT.json [--out BEST.json] [options]
       arachne rank FILE.json... [options]

Re-evaluates controllers on the same N seeds and ranks them by mean fitness. A training checkpoint
ranks its run's champion and every genome of its next generation, evaluated as the run evaluates
them (task, physics, episode, stall stop, lead); genome files are each evaluated as recorded.
With --sim restNoise=0.05 every seed starts from a perturbed pose: the way to tell a robust gait
from one that only works from the exact rest pose.

options:
  --seeds N            seeds per candidate, 1-1000 (default 8)
  --seed S             the seeds derive from S, 0-4294967295 (default 1)
  --seconds T          control seconds, (0, 3600] (default: each candidate's recorded episode)
  --sim K=V[,K=V...]   physics overrides on top of each candidate's, e.g. restNoise=0.05
  --stall-stop S       stall stop in whole seconds for all, 0-3600 (0: off; default: as recorded)
  --soft-start S       run every candidate with this soft start, 0-5 s (0: none; default: as
                       recorded): its joint commands blended in from the rest pose over S s
  --workers N          evaluation worker threads, 1-256 (default: cores - 1)
  --top K              print the first K, 1-100000 (default 10)
  --out BEST.json      (checkpoint only) write the first as a genome file; its recorded fitness is
                       its median seed's, so replay reproduces it, and its notes give the mean
  --json               one line of JSON: the seeds and the entries shown
  -h, --help           this text

example:
  npx arachne rank training/walk-noise-s6/checkpoint.json --seeds 6 --sim restNoise=0.05 --out walker.json
`;

export async function run(argv: string[]): Promise<number> {
  if (printHelp(argv, HELP)) return 0;
  const { values, positionals } = parseArgs({
    args: argv,
    allowPositionals: true,
    options: {
      seeds: { type: 'string', default: '8' },
      seed: { type: 'string', default: '1' },
      seconds: { type: 'string' },
      sim: { type: 'string' },
      'stall-stop': { type: 'string' },
      'soft-start': { type: 'string' },
      workers: { type: 'string', default: String(Math.max(1, availableParallelism() - 1)) },
      top: { type: 'string', default: '10' },
      out: { type: 'string' },
      json: { type: 'boolean', default: false },
    },
  });
  if (positionals.length === 0) throw new Error('usage: arachne rank CHECKPOINT.json | FILE.json... [--seeds 8] [--sim restNoise=0.05] [--out BEST.json] [--json]');
  const seeds = rankSeeds(intArg('seed', values.seed, 0, 0xffffffff), intArg('seeds', values.seeds, 1, 1000));
  const workers = intArg('workers', values.workers, 1, 256);
  const top = intArg('top', values.top, 1, 100000);
  const simOverride = values.sim !== undefined ? simOverridesArg(values.sim) : {};
  const seconds = values.seconds !== undefined ? Number(values.seconds) : undefined;
  if (seconds !== undefined && !(seconds > 0 && seconds <= 3600)) throw new Error('--seconds must be in (0, 3600]');
  const stall = values['stall-stop'] !== undefined ? intArg('stall-stop', values['stall-stop'], 0, 3600) : undefined;
  const softStart = values['soft-start'] !== undefined ? numArg('soft-start', values['soft-start'], 0, MAX_SOFT_START) : undefined;
  const overrides: RankOverrides = { sim: simOverride, seconds, stallSeconds: stall, softStart };
  let first = readJson(positionals[0]) as { format?: unknown; trainer?: unknown };
  // A recipe run's checkpoint holds its current stage's trainer checkpoint.
  if (first?.format === RECIPE_CHECKPOINT_FORMAT) first = first.trainer as { format?: unknown };
  let candidates: RankCandidate[];
  let trainer: Trainer | null = null;
  if (first?.format === CHECKPOINT_FORMAT) {
    if (positionals.length > 1) throw new Error('rank one checkpoint at a time');
    trainer = Trainer.fromCheckpoint(first as TrainerCheckpoint);
    const next = trainer.nextGenomes;
    const genomes = [...(trainer.champion ? [trainer.champion.genome] : []), ...next];
    const labels = [...(trainer.champion ? [`champion (gen ${trainer.champion.generation})`] : []), ...next.map((_, i) => `gen ${trainer!.generation} #${i}`)];
    candidates = fromCheckpoint(trainer.config, genomes, labels, overrides);
  } else {
    if (values.out !== undefined) throw new Error('--out needs a training checkpoint (genome files are already genome files)');
    candidates = positionals.map((p, i) => fromFile(p, parseGenomeFile(i === 0 ? JSON.stringify(first) : readFileSync(p, 'utf8')), overrides));
  }

  // Built before any worker starts: a candidate whose physics do not validate fails here.
  const requests = rankRequests(candidates, seeds);
  const evaluator: Evaluator = workers === 1 ? new SerialEvaluator(await loadAmmoNode()) : createNodePool(workers);
  let entries: RankEntry[];
  try {
    entries = rankResults(candidates, seeds, await evaluator.evaluate(requests));
  } finally {
    await evaluator.close();
  }
  if (values.out !== undefined && trainer) {
    const best = entries[0];
    // Record a typical draw, not the luckiest or the worst: the seed of the (lower) median fitness.
    const k = medianIndex(best.fitness);
    const r0 = best.results[k];
    const c = requests[best.candidate * seeds.length + k];
    const config = { ...trainer.config, sim: c.sim, seconds: c.seconds, ...(c.stallSeconds ? { stallSeconds: c.stallSeconds } : {}) };
    const file = championFile(config, {
      genome: c.genome, fitness: r0.fitness, terms: r0.terms, generation: trainer.champion && best.candidate === 0 ? trainer.champion.generation : trainer.generation,
      seed: seeds[k], index: best.candidate,
    }, new Date().toISOString());
    file.provenance.notes = `arachne rank: first of ${candidates.length} (${best.label}) by mean fitness ${best.mean.toFixed(4)} over ${seeds.length} seeds `
      + `(min ${best.min.toFixed(4)}, max ${best.max.toFixed(4)}, ${best.falls} falls, ${best.stalls} stalls); recorded fitness: the median seed's`;
    writeGenomeFile(values.out, file);
  }
  const shown = entries.slice(0, top);
  if (values.json) {
    process.stdout.write(JSON.stringify({ seeds, candidates: candidates.length, entries: shown.map(({ results: _r, ...e }) => e) }) + '\n');
  } else {
    process.stdout.write(`${candidates.length} candidates x ${seeds.length} seeds\n`);
    shown.forEach((e, i) => process.stdout.write(`${String(i + 1).padStart(3)}. ${e.label}: mean ${e.mean.toFixed(3)} (min ${e.min.toFixed(3)}, max ${e.max.toFixed(3)}), `
      + `distance ${e.meanDistance.toFixed(2)}, falls ${e.falls}/${seeds.length}, stalls ${e.stalls}/${seeds.length}\n`));
  }
  return 0;
}

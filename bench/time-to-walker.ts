/**
 * `arachne bench --time-to-walker [--seeds 3] [--first-seed 1] [--workers N] [--json] [--recipe NAME|FILE]
 *   [--max-minutes M] [--distance D] [--starts K] [--check-seconds T] [--noise X] [--falls F] [--save DIR]`:
 * how long the walker recipe takes from NEAT's minimal seed to a walker, per run seed S..S+N-1 (S = --first-seed, default 1).
 *
 * The walker criterion is the project's walker target (docs/RESULTS.md: at least 15 units in 10 s
 * without falling) made robust the way `arachne rank` checks a gait (src/evolve/rank.ts): the
 * champion is re-evaluated from K = 8 starts perturbed by restNoise 0.01 (rank seeds of base 1, the
 * same starts for every run), T = 10 s each, no stall stop, no kicks, in its stage's physics, and
 * passes when the mean forward distance is >= D = 15 units per 10 s and at most F = 0 starts fell.
 * The champion checked after each generation is the current stage's (the one train --recipe writes
 * as champion.json, and each stage's at its end); each new champion is checked once. A seed ends at
 * the first champion that passes (success), when the recipe ends without one, or at --max-minutes
 * (checked between generations). A recipe with restarts (version 3), or with a champion check that
 * restarts (version 4, advance.restartUnless: the same check as here, champion-check.ts), may start a
 * seed over from NEAT's seed: the champion of the stage that restarts is checked too, and `restarts` counts, per seed, the
 * restarts before the walker (or before the end). Seconds are wall time from the start of the seed, checks included;
 * evals/s counts the recipe's training episodes over all seeds' wall time. With --save DIR the
 * champion that passed is written as DIR/walker-seed-S.json (a genome file, as train --recipe writes
 * its stages' champions), so a walker the bench found can be replayed, ranked and driven.
 */
import { parseArgs } from 'node:util';
import { availableParallelism, cpus, loadavg } from 'node:os';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SerialEvaluator, type Evaluator } from '../src/evolve/train/evaluator.js';
import { createNodePool } from '../src/workers/node-pool.js';
import { RecipeRun, checkText, recipePopulations, restartText } from '../src/evolve/train/recipe.js';
import { baseTask } from '../src/evolve/episode/tasks.js';
import { checkChampion, type ChampionCheck, type ChampionCheckSpec } from '../src/evolve/train/champion-check.js';
import type { Champion, TrainConfig } from '../src/evolve/train/trainer.js';
import { readLeadFiles, readRecipe } from '../src/cli/train-recipe.js';
import { intArg, numArg } from '../src/cli/args.js';
import { writeGenomeFile } from '../src/cli/genome-io.js';
import { championFile } from '../src/evolve/train/champion-file.js';

export interface WalkerCriterion extends ChampionCheckSpec {
  /** Mean forward distance per 10 s at least this (units). */
  distance: number;
  /** Starts allowed to fall. */
  falls: number;
}

export const WALKER_CRITERION: Readonly<WalkerCriterion> = Object.freeze({ distance: 15, starts: 8, seconds: 10, noise: 0.01, falls: 0 });

export interface WalkerCheck extends ChampionCheck { passed: boolean }

/** Re-evaluates `champion` (trained under `config`) on the criterion's starts (champion-check.ts). */
export async function checkWalker(evaluator: Evaluator, champion: Champion, config: TrainConfig, c: WalkerCriterion): Promise<WalkerCheck> {
  const check = await checkChampion(evaluator, champion, config, c);
  return { passed: check.per10s >= c.distance && check.falls <= c.falls, ...check };
}

interface SeedOutcome { seed: number; restarts: number; success: boolean; seconds: number; generations: number; episodes: number; stage: string; why: string; best: WalkerCheck | null; saved?: string }

export async function run(argv: string[]): Promise<number> {
  const { values } = parseArgs({
    args: argv,
    options: {
      seeds: { type: 'string', default: '3' },
      'first-seed': { type: 'string', default: '1' },
      workers: { type: 'string', default: String(Math.max(1, availableParallelism() - 1)) },
      json: { type: 'boolean', default: false },
      recipe: { type: 'string', default: 'walker_checked' },
      'max-minutes': { type: 'string', default: '30' },
      distance: { type: 'string', default: String(WALKER_CRITERION.distance) },
      starts: { type: 'string', default: String(WALKER_CRITERION.starts) },
      'check-seconds': { type: 'string', default: String(WALKER_CRITERION.seconds) },
      noise: { type: 'string', default: String(WALKER_CRITERION.noise) },
      falls: { type: 'string', default: String(WALKER_CRITERION.falls) },
      save: { type: 'string' },
    },
  });
  const seeds = intArg('seeds', values.seeds, 1, 1000);
  const firstSeed = intArg('first-seed', values['first-seed'], 0, 0xffffffff);
  const workers = intArg('workers', values.workers, 1, 256);
  const maxMinutes = numArg('max-minutes', values['max-minutes'], 0, 1e6);
  const c: WalkerCriterion = {
    distance: numArg('distance', values.distance, -1e6, 1e6),
    starts: intArg('starts', values.starts, 1, 1000),
    seconds: numArg('check-seconds', values['check-seconds'], 0.1, 3600),
    noise: numArg('noise', values.noise, 0, 1),
    falls: intArg('falls', values.falls, 0, 1000),
  };
  const recipe = readRecipe(values.recipe);
  const kinds = recipePopulations(recipe).map((p) => p.task);
  if (!kinds.includes('walk')) throw new Error(`--time-to-walker needs a recipe that trains a walker (${recipe.name} trains ${kinds.join(', ')})`);
  const leads = readLeadFiles(recipe);
  const saveDir = values.save;
  if (saveDir !== undefined) mkdirSync(saveDir, { recursive: true });
  const log = (s: string): void => void process.stderr.write(s + '\n');
  const load0 = loadavg()[0];
  const evaluator: Evaluator = workers === 1 ? new SerialEvaluator(await loadAmmoNode()) : createNodePool(workers);
  const outcomes: SeedOutcome[] = [];
  try {
    for (let seed = firstSeed; seed < firstSeed + seeds; seed++) {
      const t0 = performance.now(); // benchmarks may read the clock; src/evolve may not
      const elapsed = (): number => (performance.now() - t0) / 1000;
      const run = RecipeRun.create(recipe, seed, leads);
      let episodes = 0;
      let checked = '';
      let best: WalkerCheck | null = null;
      let outcome: SeedOutcome | null = null;
      while (!outcome) {
        const stage = run.stageName;
        const attempt = run.attempt;
        const events = await run.step(evaluator, () => { episodes++; });
        // The stage's champion: at a stage's end or a restart the event's (the run has moved on), else the current one.
        const ended = events.find((e) => e.kind === 'stage-end' || e.kind === 'restart');
        const champ = ended ? { champion: ended.champion, config: ended.config } : { champion: run.current.champion, config: run.current.config };
        let note = '';
        const key = champ.champion ? JSON.stringify(champ.champion.genome) : '';
        // A recipe of several populations (tandem) checks its walker's champions only.
        const walker = champ.champion !== null && baseTask(champ.config.task) === 'walk';
        if (walker && champ.champion && key !== checked) {
          checked = key;
          const check = await checkWalker(evaluator, champ.champion, champ.config, c);
          if (!best || check.per10s > best.per10s) best = check;
          note = `; check: ${check.per10s.toFixed(2)} units per 10 s, ${check.falls} of ${c.starts} fell${check.passed ? ': a walker' : ''}`;
          if (check.passed) {
            outcome = { seed, restarts: attempt, success: true, seconds: elapsed(), generations: run.generation, episodes, stage, why: 'walker', best: check };
            if (saveDir !== undefined) {
              const path = join(saveDir, `walker-seed-${seed}.json`);
              writeGenomeFile(path, championFile(champ.config, champ.champion, new Date().toISOString()));
              outcome.saved = path;
              note += ` (saved as ${path})`;
            }
          }
        }
        const rec = events[0].kind === 'generation' ? events[0].record : null;
        if (ended?.kind === 'restart') note += `; ${stage} ${restartText(ended, run.recipe)}: restart ${ended.attempt}`;
        else if (ended?.check) note += `; ${stage}'s check: ${checkText(ended.check, run.recipe.stages[ended.stage])}`;
        const at = attempt > 0 ? `, attempt ${attempt + 1}` : '';
        log(`seed ${seed} gen ${run.generation - 1} [${stage}${at}]: best ${rec ? rec.best.toFixed(3) : '-'}, ${elapsed().toFixed(0)} s${note}`);
        if (outcome) break;
        if (run.done) outcome = { seed, restarts: run.attempt, success: false, seconds: elapsed(), generations: run.generation, episodes, stage, why: 'the recipe ended without a walker', best };
        else if (elapsed() >= maxMinutes * 60) outcome = { seed, restarts: run.attempt, success: false, seconds: elapsed(), generations: run.generation, episodes, stage, why: `--max-minutes ${maxMinutes} reached`, best };
      }
      outcomes.push(outcome);
      process.stdout.write(`seed ${seed}: ${outcome.success ? `walker after ${outcome.generations} generations` : `no walker (${outcome.why}) after ${outcome.generations} generations`}, ` +
        `${outcome.seconds.toFixed(1)} s (stage ${outcome.stage}, after ${outcome.restarts} restart(s); ${outcome.episodes} episodes)\n`);
    }
  } finally {
    await evaluator.close();
  }
  const wall = outcomes.reduce((a, o) => a + o.seconds, 0);
  const evalsPerS = outcomes.reduce((a, o) => a + o.episodes, 0) / wall;
  const wins = outcomes.filter((o) => o.success).length;
  const r2 = (v: number): number => Math.round(v * 100) / 100;
  process.stdout.write(`success ${wins} of ${outcomes.length}; ${evalsPerS.toFixed(2)} evals/s with ${workers} worker(s); criterion: mean >= ${c.distance} units per 10 s ` +
    `over ${c.starts} starts of ${c.seconds} s (restNoise ${c.noise}), at most ${c.falls} fell; recipe ${recipe.name}; ` +
    `${availableParallelism()} cores (${cpus()[0]?.model ?? 'unknown'}), 1-min load ${load0.toFixed(2)} -> ${loadavg()[0].toFixed(2)}\n`);
  if (values.json) {
    process.stdout.write(JSON.stringify({
      recipe: recipe.name, workers, max_minutes: maxMinutes, criterion: c, run_seeds: outcomes.map((o) => o.seed),
      seconds: outcomes.map((o) => r2(o.seconds)), generations: outcomes.map((o) => o.generations), success: outcomes.map((o) => o.success),
      success_rate: wins / outcomes.length, evals_per_s: r2(evalsPerS), episodes: outcomes.map((o) => o.episodes),
      stage: outcomes.map((o) => o.stage), restarts: outcomes.map((o) => o.restarts), why: outcomes.map((o) => o.why),
      ...(saveDir !== undefined ? { saved: outcomes.map((o) => o.saved ?? null) } : {}),
      best_check: outcomes.map((o) => (o.best ? { per10s: r2(o.best.per10s), falls: o.best.falls } : null)),
      cores: availableParallelism(), load_avg_1min: [r2(load0), r2(loadavg()[0])], node: process.version,
    }) + '\n');
  }
  return 0;
}

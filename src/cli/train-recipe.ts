/**
 * `arachne train --recipe NAME|FILE --out DIR [--seed S] [--workers N | --redis URL [--queue NAME]] [--resume]`: runs a training
 * recipe (src/evolve/train/recipe.ts) from NEAT's minimal seed through all its stages. NAME is a shipped
 * recipe (public/recipes/NAME.json). After every generation DIR holds checkpoint.json (the whole
 * run, recipe included: --resume continues exactly, mid-stage too), stats.csv / stats.json (with
 * the stage of each generation) and champion.json (the current stage's champion); at the end of each
 * stage, stage-K-NAME.json keeps that stage's champion, and the last one is the recipe's result.
 */
import { parseArgs } from 'node:util';
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { availableParallelism } from 'node:os';
import { RecipeRun, parseRecipe, RECIPE_CHECKPOINT_FORMAT, type RecipeCheckpoint } from '../evolve/train/recipe.js';
import { SerialEvaluator, type Evaluator } from '../evolve/train/evaluator.js';
import { createNodePool } from '../workers/node-pool.js';
import { loadAmmoNode } from '../sim/load-ammo-node.js';
import { championFile } from '../evolve/train/champion-file.js';
import { writeFileAtomic, writeGenomeFile } from './genome-io.js';
import { intArg } from './args.js';
import { openQueueEvaluator } from './queue-evaluator-arg.js';

const RECIPES_DIR = resolve(dirname(fileURLToPath(import.meta.url)), '../../public/recipes');

interface Row {
  generation: number; stage: string; best: number; mean: number; species: number; bestEver: number;
  episodes: number; seconds: number; evalsPerSecond: number;
  /** Control ticks simulated per second (EvalResult.ticks; preparation included); absent in rows from before it. */
  ticksPerSecond?: number;
}
const COLUMNS: (keyof Row)[] = ['generation', 'stage', 'best', 'mean', 'species', 'bestEver', 'episodes', 'seconds', 'evalsPerSecond', 'ticksPerSecond'];

/** Whether DIR holds a recipe run's checkpoint (so `train --resume` continues it as one). */
export function isRecipeCheckpoint(path: string): boolean {
  if (!existsSync(path)) return false;
  try {
    return (JSON.parse(readFileSync(path, 'utf8')) as { format?: unknown }).format === RECIPE_CHECKPOINT_FORMAT;
  } catch {
    return false;
  }
}

/** A shipped recipe by name, or a recipe file by path. */
export function readRecipe(nameOrPath: string): ReturnType<typeof parseRecipe> {
  const path = /^[a-z0-9_-]+$/.test(nameOrPath) ? join(RECIPES_DIR, `${nameOrPath}.json`) : nameOrPath;
  if (!existsSync(path)) throw new Error(`--recipe: no recipe ${nameOrPath} (shipped: public/recipes/*.json; or give a file path)`);
  let raw: unknown;
  try {
    raw = JSON.parse(readFileSync(path, 'utf8'));
  } catch (err) {
    throw new Error(`${path}: not valid JSON: ${(err as Error).message}`);
  }
  return parseRecipe(raw);
}

export async function runRecipe(argv: string[]): Promise<number> {
  const { values } = parseArgs({
    args: argv,
    options: {
      recipe: { type: 'string' },
      out: { type: 'string' },
      seed: { type: 'string', default: '1' },
      workers: { type: 'string', default: String(Math.max(1, availableParallelism() - 1)) },
      resume: { type: 'boolean', default: false },
      quiet: { type: 'boolean', default: false },
      redis: { type: 'string' },
      queue: { type: 'string', default: 'arachne-eval' },
    },
  });
  if (!values.out) throw new Error('--out DIR is required');
  const out = values.out;
  const cpPath = join(out, 'checkpoint.json');
  const statsPath = join(out, 'stats.json');
  const workers = intArg('workers', values.workers, 1, 256);
  let run: RecipeRun;
  let rows: Row[] = [];
  if (values.resume) {
    if (!isRecipeCheckpoint(cpPath)) throw new Error(`--resume: no recipe checkpoint at ${cpPath}`);
    run = RecipeRun.fromCheckpoint(JSON.parse(readFileSync(cpPath, 'utf8')) as RecipeCheckpoint);
    if (existsSync(statsPath)) rows = (JSON.parse(readFileSync(statsPath, 'utf8')) as Row[]).slice(0, run.generation);
    log(`resuming recipe ${run.recipe.name} at generation ${run.generation}, stage ${run.stage + 1} of ${run.recipe.stages.length} (${run.stageName})`);
  } else {
    if (!values.recipe) throw new Error('--recipe NAME|FILE is required (or --resume)');
    if (existsSync(cpPath)) throw new Error(`${cpPath} exists: pass --resume to continue that run, or choose another --out`);
    run = RecipeRun.create(readRecipe(values.recipe), intArg('seed', values.seed, 0, 0xffffffff));
  }
  if (run.done) { log('this recipe run has finished'); return 0; }
  mkdirSync(out, { recursive: true });
  const evaluator: Evaluator = values.redis !== undefined ? await openQueueEvaluator(values.redis, values.queue, log)
    : workers === 1 ? new SerialEvaluator(await loadAmmoNode()) : createNodePool(workers);
  let stop = false;
  const onSignal = (): void => {
    if (stop) process.exit(130);
    stop = true;
    process.stderr.write('\nstopping after this generation (again to stop now; the last checkpoint is kept)\n');
  };
  process.on('SIGINT', onSignal);
  try {
    while (!run.done && !stop) {
      const stageName = run.stageName;
      const t0 = performance.now();
      let episodes = 0;
      let ticks = 0;
      const events = await run.step(evaluator, (r, done) => { episodes = done; ticks += r.ticks ?? 0; });
      const seconds = (performance.now() - t0) / 1000;
      for (const e of events) {
        if (e.kind === 'generation') {
          const r = e.record;
          rows.push({ generation: r.generation, stage: stageName, best: r.best, mean: r.mean, species: r.species, bestEver: r.bestEver, episodes, seconds, evalsPerSecond: episodes / seconds, ticksPerSecond: ticks / seconds });
          log(`gen ${r.generation} [${stageName}]: best ${r.best.toFixed(4)} mean ${r.mean.toFixed(4)} species ${r.species} (${episodes} episodes, ${(episodes / seconds).toFixed(1)} evals/s, ${(ticks / seconds).toFixed(0)} ticks/s)`);
        } else if (e.champion) {
          const file = championFile(e.config, e.champion, new Date().toISOString());
          writeGenomeFile(join(out, `stage-${e.stage + 1}-${stageName}.json`), file);
          log(`stage ${e.stage + 1} (${stageName}) ended after ${e.generations} generations, best ${e.best.toFixed(4)}`);
        }
      }
      writeFileAtomic(cpPath, JSON.stringify(run.toCheckpoint()));
      writeFileAtomic(statsPath, JSON.stringify(rows, null, 1));
      writeFileAtomic(join(out, 'stats.csv'), [COLUMNS.join(','), ...rows.map((r) => COLUMNS.map((c) => String(r[c] ?? '')).join(','))].join('\n') + '\n');
      const champ = run.current.champion;
      if (champ) writeGenomeFile(join(out, 'champion.json'), championFile(run.current.config, champ, new Date().toISOString()));
    }
  } finally {
    process.off('SIGINT', onSignal);
    await evaluator.close();
  }
  log(run.done ? `recipe ${run.recipe.name} done after ${run.generation} generations` : `stopped at generation ${run.generation}; resume with --resume`);
  return 0;
}

function log(msg: string): void {
  process.stdout.write(msg + '\n');
}

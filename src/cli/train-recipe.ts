/**
 * `arachne train --recipe NAME|FILE --out DIR [--seed S] [--workers N | --redis URL [--queue NAME]] [--resume]`: runs a training
 * recipe (src/evolve/train/recipe.ts) from NEAT's minimal seed through all its stages. NAME is a shipped
 * recipe (public/recipes/NAME.json). The lead files a recipe names are paths under public/
 * (recipe-leads.ts), read once at the start and kept in the checkpoint. After every generation DIR
 * holds checkpoint.json (the whole run, recipe, populations and leads included: --resume continues
 * exactly, mid-stage too), stats.csv / stats.json (with the stage of each generation, its population
 * in a recipe with several, its attempt in a recipe with restarts) and champion.json (the current stage's champion); at the
 * end of each stage, stage-K-NAME.json keeps that stage's champion; at the end, set.json is the
 * result as a controller set (controller-set.ts: each population's last stage champion in its
 * task's slot; `arachne drive --set DIR/set.json` drives it).
 */
import { parseArgs } from 'node:util';
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { availableParallelism } from 'node:os';
import { RecipeRun, checkText, maxRestarts, restartText, parseRecipe, recipePopulations, resultStage, RECIPE_CHECKPOINT_FORMAT, type Recipe, type RecipeCheckpoint } from '../evolve/train/recipe.js';
import { recipeLeadPaths, stageFileName } from '../evolve/train/recipe-leads.js';
import { CONTROLLER_SET_FORMAT, CONTROLLER_SET_VERSION, validateControllerSet, type ControllerSet } from '../evolve/drive/controller-set.js';
import { SerialEvaluator, type Evaluator } from '../evolve/train/evaluator.js';
import { createNodePool } from '../workers/node-pool.js';
import { loadAmmoNode } from '../sim/load-ammo-node.js';
import { championFile } from '../evolve/train/champion-file.js';
import { writeFileAtomic, writeGenomeFile } from './genome-io.js';
import { intArg } from './args.js';
import { openQueueEvaluator } from './queue-evaluator-arg.js';

const PUBLIC_DIR = resolve(dirname(fileURLToPath(import.meta.url)), '../../public');
const RECIPES_DIR = join(PUBLIC_DIR, 'recipes');

interface Row {
  /** The generation of the row's population (a recipe with several populations counts each one's own). */
  generation: number; stage: string;
  /** The population (recipes with several only). */
  population?: string;
  /** Restarts before this generation (recipes with restarts only; 0: the first attempt). */
  attempt?: number; best: number; mean: number; species: number; bestEver: number;
  episodes: number; seconds: number; evalsPerSecond: number;
  /** Control ticks simulated per second (EvalResult.ticks; preparation included); absent in rows from before it. */
  ticksPerSecond?: number;
}
const COLUMNS: (keyof Row)[] = ['generation', 'stage', 'population', 'attempt', 'best', 'mean', 'species', 'bestEver', 'episodes', 'seconds', 'evalsPerSecond', 'ticksPerSecond'];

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

/** The lead files `recipe` names (paths under public/), parsed, by path, for RecipeRun.create to check. */
export function readLeadFiles(recipe: Recipe): Record<string, unknown> {
  const out: Record<string, unknown> = {};
  for (const p of recipeLeadPaths(recipe)) {
    const path = join(PUBLIC_DIR, p);
    if (!existsSync(path)) throw new Error(`recipe ${recipe.name}: lead file ${p}: no file ${path} (lead files are paths under public/)`);
    try {
      out[p] = JSON.parse(readFileSync(path, 'utf8'));
    } catch (err) {
      throw new Error(`recipe ${recipe.name}: lead file ${p}: not valid JSON: ${(err as Error).message}`);
    }
  }
  return out;
}

/** The recipe's result as a controller set: each population's last stage champion (stage-K-NAME.json in DIR) in its task's slot. */
export function resultSet(recipe: Recipe, seed: number): ControllerSet {
  const controllers: Record<string, string> = {};
  recipePopulations(recipe).forEach((p, i) => { controllers[p.task] = stageFileName(recipe, resultStage(recipe, i)); });
  return validateControllerSet({
    format: CONTROLLER_SET_FORMAT, version: CONTROLLER_SET_VERSION,
    description: `The result of the ${recipe.name} recipe, seed ${seed}: each population's last stage champion, in the physics it recorded. Paths are relative to this file.`,
    controllers, physics: 'file',
  });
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
    const recipe = readRecipe(values.recipe);
    run = RecipeRun.create(recipe, intArg('seed', values.seed, 0, 0xffffffff), readLeadFiles(recipe));
  }
  if (run.done) { log('this recipe run has finished'); return 0; }
  const several = recipePopulations(run.recipe).length > 1;
  const restarts = maxRestarts(run.recipe) > 0;
  const columns = COLUMNS.filter((c) => (c !== 'population' || several) && (c !== 'attempt' || restarts));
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
      const population = run.population;
      const attempt = run.attempt;
      const at = several ? `${stageName}, ${population}` : stageName;
      const t0 = performance.now();
      let episodes = 0;
      let ticks = 0;
      const events = await run.step(evaluator, (r, done) => { episodes = done; ticks += r.ticks ?? 0; });
      const seconds = (performance.now() - t0) / 1000;
      for (const e of events) {
        if (e.kind === 'generation') {
          const r = e.record;
          rows.push({ generation: r.generation, stage: stageName, ...(several ? { population } : {}), ...(restarts ? { attempt } : {}), best: r.best, mean: r.mean, species: r.species, bestEver: r.bestEver, episodes, seconds, evalsPerSecond: episodes / seconds, ticksPerSecond: ticks / seconds });
          log(`gen ${r.generation} [${at}]: best ${r.best.toFixed(4)} mean ${r.mean.toFixed(4)} species ${r.species} (${episodes} episodes, ${(episodes / seconds).toFixed(1)} evals/s, ${(ticks / seconds).toFixed(0)} ticks/s)`);
        } else if (e.kind === 'restart') {
          log(`stage ${e.stage + 1} (${at}) ${restartText(e, run.recipe)}: restart ${e.attempt}, from NEAT's seed at stage 1`);
        } else if (e.champion) {
          const file = championFile(e.config, e.champion, new Date().toISOString());
          writeGenomeFile(join(out, stageFileName(run.recipe, e.stage)), file);
          const checked = e.check ? `; its champion's check: ${checkText(e.check, run.recipe.stages[e.stage])}` : '';
          log(`stage ${e.stage + 1} (${at}) ended after ${e.generations} generations, best ${e.best.toFixed(4)}${checked}`);
        }
      }
      writeFileAtomic(cpPath, JSON.stringify(run.toCheckpoint()));
      writeFileAtomic(statsPath, JSON.stringify(rows, null, 1));
      writeFileAtomic(join(out, 'stats.csv'), [columns.join(','), ...rows.map((r) => columns.map((c) => String(r[c] ?? '')).join(','))].join('\n') + '\n');
      const champ = run.current.champion;
      if (champ) writeGenomeFile(join(out, 'champion.json'), championFile(run.current.config, champ, new Date().toISOString()));
      if (run.done) writeFileAtomic(join(out, 'set.json'), JSON.stringify(resultSet(run.recipe, run.seed), null, 2) + '\n');
    }
  } finally {
    process.off('SIGINT', onSignal);
    await evaluator.close();
  }
  log(run.done ? `recipe ${run.recipe.name} done after ${run.generation} generations; the result: ${join(out, 'set.json')}` : `stopped at generation ${run.generation}; resume with --resume`);
  return 0;
}

function log(msg: string): void {
  process.stdout.write(msg + '\n');
}

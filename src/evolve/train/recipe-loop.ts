/**
 * One generation of a recipe run as both the CLI (`train --recipe`) and the page's training worker
 * drive it: RecipeRun.step, then, when a stage ended, that stage's champion as a genome file
 * (championFile of the stage's config, as src/cli/train-recipe.ts writes stage-K-NAME.json). The
 * page's population override is a recipe with another `population`, so a page run with an override
 * equals a CLI run of the same recipe file with that population. No clock: the creation time of a
 * champion file is passed in.
 */
import { parseRecipe, type Recipe, type RecipeRun } from './recipe.js';
import { championFile } from './champion-file.js';
import type { Evaluator } from './evaluator.js';
import type { EvalResult } from './eval-context.js';
import type { GenerationRecord } from './trainer.js';
import type { GenomeFile } from '../files/genome-file.js';

/** The recipe a run uses: the recipe itself, or with its population replaced (checked as a recipe). */
export function recipeForRun(recipe: Recipe, population?: number): Recipe {
  return parseRecipe(population === undefined ? recipe : { ...recipe, population });
}

/** A stage's result: its champion file (the last stage's is the recipe's result). */
export interface StageChampion {
  /** Stage index (0-based) and name. */
  stage: number;
  name: string;
  generations: number;
  best: number;
  file: GenomeFile;
}

export interface RecipeStep {
  record: GenerationRecord;
  /** The stage this generation ran in. */
  stage: number;
  stageName: string;
  /** Set when this generation ended its stage (with a champion). */
  ended: StageChampion | null;
  /** Set when this generation's stage missed its fitness and the run started over: the new attempt (1: the first restart). */
  restarted: number | null;
}

/** Runs one generation of `run`; a stage that ends returns its champion file, created at `createdAt()`. */
export async function recipeStep(
  run: RecipeRun, evaluator: Evaluator, createdAt: () => string,
  onResult?: (r: EvalResult, done: number, total: number) => void,
): Promise<RecipeStep> {
  const stage = run.stage;
  const stageName = run.stageName;
  const events = await run.step(evaluator, onResult);
  let record: GenerationRecord | null = null;
  let ended: StageChampion | null = null;
  let restarted: number | null = null;
  for (const e of events) {
    if (e.kind === 'generation') record = e.record;
    else if (e.kind === 'restart') restarted = e.attempt;
    else if (e.champion) ended = { stage: e.stage, name: stageName, generations: e.generations, best: e.best, file: championFile(e.config, e.champion, createdAt()) };
  }
  if (!record) throw new Error('a recipe step brought no generation record');
  return { record, stage, stageName, ended, restarted };
}

/** The best generation fitness of the current stage so far (0 before its first generation), from the records. */
export function stageBest(run: RecipeRun): number {
  // In the current population's generations (a recipe with several counts each one's own).
  const start = run.current.generation - run.stageGenerations;
  let best = 0;
  for (const r of run.current.records) if (r.generation >= start && r.best > best) best = r.best;
  return best;
}

/** What the recipe tests share: the tiny test recipe, a serial evaluator for the file, and a run taken to its end. */
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll } from 'vitest';
import { parseRecipe, type Recipe, type RecipeRun, type StageEvent } from '../../../src/evolve/train/recipe.js';
import { SerialEvaluator } from '../../../src/evolve/train/evaluator.js';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';

/** tests/fixtures/recipes/tiny.json, parsed (a fresh copy each call). */
export function tinyRecipe(): Recipe {
  return parseRecipe(JSON.parse(readFileSync('tests/fixtures/recipes/tiny.json', 'utf8')));
}

/** A serial evaluator on real ammo, made before the file's tests and closed after them. */
export function useSerialEvaluator(): () => SerialEvaluator {
  let evaluator: SerialEvaluator | null = null;
  beforeAll(async () => { evaluator = new SerialEvaluator(await loadAmmoNode()); });
  afterAll(async () => { await evaluator?.close(); });
  return () => evaluator!;
}

/** Steps `run` to its end, collecting its events. */
export async function runAll(run: RecipeRun, evaluator: SerialEvaluator, events: StageEvent[] = []): Promise<StageEvent[]> {
  while (!run.done) events.push(...await run.step(evaluator));
  return events;
}

/**
 * Recipe restarts (recipe version 3, a stage's advance.restarts; src/evolve/train/recipe.ts): a stage
 * that misses its fitness within its budget starts the run over from NEAT's seed, and the new
 * attempt is exactly a fresh run of the attempt's derived seed; once the restarts are used up the
 * stage goes on as any other; a resume across a restart ends as a straight run; the rule is checked.
 */
import { describe, expect, it } from 'vitest';
import { RecipeRun, attemptSeed, parseRecipe, type Recipe, type StageEvent } from '../../../src/evolve/train/recipe.js';
import { runAll as runToEnd, tinyRecipe, useSerialEvaluator } from './recipe-fixtures.js';

const tiny = tinyRecipe();
/** tiny.json with a first stage no genome can pass in 2 generations, allowed one restart. */
function restarting(): Recipe {
  const r = structuredClone(tiny);
  r.version = 3;
  r.stages[0].advance = { fitness: 1e6, maxGenerations: 2, restarts: 1 };
  return parseRecipe(r);
}
const serial = useSerialEvaluator();
const runAll = (run: RecipeRun, events: StageEvent[] = []): Promise<StageEvent[]> => runToEnd(run, serial(), events);

describe('recipe restarts', () => {
  it('a stage that misses its fitness restarts the run once, then goes on; the second attempt is a fresh run of the derived seed', async () => {
    const recipe = restarting();
    const run = RecipeRun.create(recipe, 5);
    const first = [...await run.step(serial()), ...await run.step(serial())];
    const restart = first.find((e) => e.kind === 'restart');
    expect(restart).toMatchObject({ kind: 'restart', stage: 0, generations: 2, attempt: 1 });
    expect(restart?.kind === 'restart' && restart.champion).toBeTruthy();
    expect(first.some((e) => e.kind === 'stage-end')).toBe(false);
    expect([run.attempt, run.stage, run.stageGenerations, run.generation]).toEqual([1, 0, 0, 2]);
    // Independently: a new run whose seed is the attempt's, with no restart left, is the same population.
    const once = structuredClone(recipe);
    delete once.stages[0].advance.restarts;
    const fresh = RecipeRun.create(parseRecipe(once), attemptSeed(5, 1));
    expect(attemptSeed(5, 1)).not.toBe(5);
    expect(run.toCheckpoint().trainer).toEqual(fresh.toCheckpoint().trainer);
    const rest = await runAll(run);
    await runAll(fresh);
    // The restart is used up: stage 1 now ends at its budget and the run goes through every stage.
    expect(rest.filter((e) => e.kind === 'restart')).toEqual([]);
    expect(rest.flatMap((e) => (e.kind === 'stage-end' ? [e.stage] : []))).toEqual([0, 1, 2]);
    expect(run.generation).toBe(2 + 6);
    expect(run.current.champion).toEqual(fresh.current.champion);
  }, 180_000);

  it('resumed from a JSON checkpoint just after a restart, or just before, it ends exactly as a straight run', async () => {
    const straight = RecipeRun.create(restarting(), 7);
    await runAll(straight);
    for (const at of [1, 2]) {
      const first = RecipeRun.create(restarting(), 7);
      while (first.generation < at) await first.step(serial());
      const resumed = RecipeRun.fromCheckpoint(JSON.parse(JSON.stringify(first.toCheckpoint())));
      expect(resumed.attempt).toBe(at === 2 ? 1 : 0);
      await runAll(resumed);
      expect(resumed.toCheckpoint()).toEqual(straight.toCheckpoint());
    }
  }, 240_000);

  it('checks the rule and the checkpoint; a version 2 checkpoint is the first attempt', () => {
    const bad = (patch: (r: Recipe) => void): (() => void) => () => { const r = structuredClone(restarting()); patch(r); parseRecipe(r); };
    expect(bad((r) => { r.version = 2; })).toThrow(/stages\.0\.advance\.restarts: needs version 3/);
    expect(bad((r) => { delete r.stages[0].advance.fitness; })).toThrow(/stages\.0\.advance\.restarts: .*give it advance\.fitness/);
    expect(bad((r) => { r.stages[0].advance.restarts = 0; })).toThrow(/restarts/);
    const cp = RecipeRun.create(restarting(), 5).toCheckpoint();
    expect(() => RecipeRun.fromCheckpoint({ ...cp, attempt: 2 })).toThrow(/attempt 2: the recipe allows 1 restart/);
    expect(() => RecipeRun.fromCheckpoint({ ...cp, priorGenerations: 3 })).toThrow(/priorGenerations 3/);
    const old = RecipeRun.create(parseRecipe(tiny), 5).toCheckpoint();
    const v2 = RecipeRun.fromCheckpoint({ ...old, version: 2, attempt: undefined, priorGenerations: undefined });
    expect([v2.attempt, v2.generation]).toEqual([0, 0]);
  });
});

/**
 * A recipe stage's handoff (src/evolve/train/recipe-handoff.ts): a tiny stand recipe whose second
 * stage hands each evaluation over to a shipped walker file and to the first stage's champion.
 * Its requests carry the followers, its evaluations are scaled by them, a resume from the
 * checkpoint continues exactly, and bad handoffs are refused with the stage and field named.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { RecipeRun, parseRecipe, type RecipeCheckpoint } from '../../../src/evolve/train/recipe.js';
import { recipeLeadPaths } from '../../../src/evolve/train/recipe-leads.js';
import { SerialEvaluator } from '../../../src/evolve/train/evaluator.js';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';

const WALKER = 'genomes/arachne-walker-handover.json';
const read = (p: string): unknown => JSON.parse(readFileSync(join('public', p), 'utf8'));
const recipe = (handoff: Record<string, unknown>, version = 2) => ({
  format: 'arachne-recipe', version, name: 'tiny-handoff', task: 'stand', io: 'rhythm', population: 6,
  stages: [
    { name: 'first', seconds: 0.5, sim: { restNoise: 0.01 }, advance: { maxGenerations: 1 } },
    { name: 'second', seconds: 1, sim: { restNoise: 0.01 }, handoff, advance: { maxGenerations: 2 } },
  ],
});
const good = { files: [WALKER], stages: ['first'], seconds: [0.25, 0.5], weight: 0.5, speed: 1, at: [0.5, 0.75] };

const evaluator = new SerialEvaluator(await loadAmmoNode());
afterAll(() => evaluator.close());

describe('a recipe stage with a handoff', () => {
  it('hands every evaluation of the stage to a follower of its pool, and resumes exactly', async () => {
    const r = parseRecipe(recipe(good));
    expect(recipeLeadPaths(r)).toEqual([WALKER]);
    const run = RecipeRun.create(r, 3, { [WALKER]: read(WALKER) });
    await run.step(evaluator); // stage 1: no handoff
    expect(run.stage).toBe(1);
    const config = run.current.config;
    expect(config.handoff!.pool.map((p) => p.path)).toEqual([WALKER, 'stage-1-first.json']);
    expect([config.handoff!.seconds, config.handoff!.weight, config.handoff!.at]).toEqual([[0.25, 0.5], 0.5, [0.5, 0.75]]);
    const requests = run.current.requests();
    expect(requests.every((q) => q.handoff && q.handoff.at! >= 0.5 && q.handoff.at! < 0.75)).toBe(true);
    const results = await evaluator.evaluate(requests);
    expect(results.every((x) => x.error === undefined && x.terms.handoffScore !== undefined)).toBe(true);

    const saved = JSON.parse(JSON.stringify(run.toCheckpoint())) as RecipeCheckpoint;
    await run.step(evaluator);
    const resumed = RecipeRun.fromCheckpoint(saved);
    await resumed.step(evaluator);
    expect(resumed.toCheckpoint()).toEqual(run.toCheckpoint());
  });

  it('refuses a bad handoff, naming the stage and the field', () => {
    expect(() => parseRecipe(recipe({ files: [WALKER], weight: 2 }))).toThrow(/stages\.1\.handoff/);
    expect(() => parseRecipe(recipe({}))).toThrow(/stages\.1\.handoff: names 0 followers/);
    expect(() => parseRecipe(recipe({ stages: ['second'] }))).toThrow(/stages\.1\.handoff\.stages\.0: stage second does not come before/);
    expect(() => parseRecipe(recipe({ files: [WALKER], at: [0.5, 2] }))).toThrow(/handoff at must be/);
    expect(() => parseRecipe(recipe({ files: [WALKER], speed: 0 }))).toThrow(/handoff speed/);
    expect(() => parseRecipe(recipe(good, 1))).toThrow(/stages\.1\.handoff: needs version 2/);
    expect(() => RecipeRun.create(parseRecipe(recipe(good)), 3, {})).toThrow(/handoff\.files\.0: genomes\/arachne-walker-handover\.json was not read/);
  });
});

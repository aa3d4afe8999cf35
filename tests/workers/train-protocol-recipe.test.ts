/**
 * The training worker's boundary for recipe runs (src/workers/train-protocol.ts): start-recipe and
 * resume-recipe commands, recipe-progress and stage-end reports, and the recipe run's IndexedDB
 * record. Good ones pass unchanged; malformed ones are refused naming the field. Scored without
 * physics (fitness = index / 10), so nothing here runs Bullet.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { RecipeRun, parseRecipe, type RecipeCheckpoint } from '../../src/evolve/train/recipe.js';
import { recipeStep, type StageChampion } from '../../src/evolve/train/recipe-loop.js';
import type { Evaluator } from '../../src/evolve/train/evaluator.js';
import type { EvalRequest, EvalResult } from '../../src/evolve/train/eval-context.js';
import { parseFromTrainWorker, parseSavedRecord, parseToTrainWorker } from '../../src/workers/train-protocol.js';

const wasmModule = new WebAssembly.Module(new Uint8Array([0x00, 0x61, 0x73, 0x6d, 1, 0, 0, 0]));
const tiny = parseRecipe(JSON.parse(readFileSync('tests/fixtures/recipes/tiny.json', 'utf8')));

const fake: Evaluator = {
  workers: 1,
  async evaluate(requests: readonly EvalRequest[]): Promise<EvalResult[]> {
    return requests.map((r) => ({ index: r.index, fitness: r.index / 10, terms: { distance: r.index }, fell: false, fellAt: null, distance: r.index, nan: false, hash: '0'.repeat(16) }));
  },
  async close() {},
};

/** A run through stage 1 (which ends after 2 generations: fitness 0.5 >= 0.05) and one generation of stage 2. */
async function midRun(): Promise<{ cp: RecipeCheckpoint; champions: StageChampion[] }> {
  const run = RecipeRun.create(tiny, 4);
  const champions: StageChampion[] = [];
  for (let g = 0; g < 3; g++) {
    const s = await recipeStep(run, fake, () => '2025-01-01T00:00:00.000Z');
    if (s.ended) champions.push(s.ended);
  }
  return { cp: JSON.parse(JSON.stringify(run.toCheckpoint())), champions: JSON.parse(JSON.stringify(champions)) };
}

const { cp, champions } = await midRun();
const startRecipe = (over: Record<string, unknown> = {}) => ({ v: 1, type: 'start-recipe', recipe: structuredClone(tiny), seed: 7, workers: 1, wasmModule, ...over });
const resumeRecipe = (over: Record<string, unknown> = {}) => ({ v: 1, type: 'resume-recipe', checkpoint: structuredClone(cp), stageChampions: structuredClone(champions), workers: 2, wasmModule, ...over });

describe('recipe commands to the training worker', () => {
  it('pass when well formed, with or without a population override', () => {
    const m = parseToTrainWorker(startRecipe({ population: 5 }));
    expect(m.type === 'start-recipe' && [m.recipe, m.seed, m.population]).toEqual([tiny, 7, 5]);
    const plain = parseToTrainWorker(startRecipe());
    expect(plain.type === 'start-recipe' && plain.population).toBeUndefined();
    const r = parseToTrainWorker(resumeRecipe({ populationOverride: { from: 6, to: 6 } }));
    expect(r.type === 'resume-recipe' && r.checkpoint).toEqual(cp);
    if (r.type === 'resume-recipe') {
      expect(RecipeRun.fromCheckpoint(r.checkpoint).stage).toBe(1);
      expect(r.stageChampions.map((c) => c.name)).toEqual(['first']);
    }
  });

  it('refuses a bad recipe, seed or population, naming the field', () => {
    const bad: [Record<string, unknown>, RegExp][] = [
      [{ recipe: { ...tiny, stages: [] } }, /recipe: recipe: stages/],
      [{ recipe: { ...tiny, format: 'arachne-genome' } }, /recipe: recipe: format/],
      [{ recipe: 'walker' }, /recipe: /],
      [{ seed: -1 }, /seed: seed must be a whole number/],
      [{ population: 3 }, /population: population must be a whole number in \[4, 10000\]/],
      [{ population: 6.5 }, /population/],
      [{ workers: 0 }, /workers/],
      [{ wasmModule: {} }, /wasmModule/],
    ];
    for (const [patch, want] of bad) expect(() => parseToTrainWorker(startRecipe(patch)), JSON.stringify(patch)).toThrow(want);
  });

  it('refuses a bad recipe checkpoint or stage champions, naming the field', () => {
    const bad: [Record<string, unknown>, RegExp][] = [
      [{ checkpoint: { ...cp, format: 'arachne-training-checkpoint' } }, /checkpoint\.format: not an Arachne recipe checkpoint/],
      [{ checkpoint: { ...cp, version: 4 } }, /checkpoint\.version/],
      [{ checkpoint: { ...cp, stage: 3 } }, /checkpoint: stage: not a stage of the recipe/],
      [{ checkpoint: { ...cp, stageStart: 99 } }, /checkpoint: stageStart/],
      [{ checkpoint: { ...cp, stageBest: -1 } }, /checkpoint\.stageBest/],
      [{ checkpoint: { ...cp, recipe: { ...cp.recipe, population: 9 } } }, /checkpoint: trainer: its population size is not the recipe's/],
      [{ checkpoint: { ...cp, trainer: { ...cp.trainer, records: [] } } }, /checkpoint\.trainer: records/],
      [{ checkpoint: { ...cp, done: 'no' } }, /checkpoint\.done/],
      [{ stageChampions: [{ ...champions[0], file: { format: 'arachne-genome' } }] }, /stageChampions\.0\.file/],
      [{ stageChampions: 'all' }, /stageChampions/],
      [{ populationOverride: { from: 6, to: 2 } }, /populationOverride/],
    ];
    for (const [patch, want] of bad) expect(() => parseToTrainWorker(resumeRecipe(patch)), JSON.stringify(patch).slice(0, 80)).toThrow(want);
  });
});

describe('recipe reports from the training worker', () => {
  const progress = {
    recipe: 'tiny', stage: 1, stages: 3, stageName: 'robust', stageGenerations: 1, stageBudget: 2, stageBest: 0.5, minGenerations: 1,
    generation: 3, episodes: 4, episodeTotal: 12, generationEta: 2, stageEta: NaN, evalsPerSecond: 3,
  };

  it('pass when well formed', () => {
    expect(parseFromTrainWorker({ v: 1, type: 'recipe-progress', progress })).toEqual({ v: 1, type: 'recipe-progress', progress });
    const withRule = { ...progress, stage: 0, stageName: 'first', advanceFitness: 0.05, minGenerations: 2 };
    expect(parseFromTrainWorker({ v: 1, type: 'recipe-progress', progress: withRule })).toEqual({ v: 1, type: 'recipe-progress', progress: withRule });
    const restarted = { ...progress, attempt: 2 }; // a recipe with restarts, on its third attempt
    expect(parseFromTrainWorker({ v: 1, type: 'recipe-progress', progress: restarted })).toEqual({ v: 1, type: 'recipe-progress', progress: restarted });
    const end = parseFromTrainWorker({ v: 1, type: 'stage-end', result: champions[0], stages: 3, final: false });
    expect(end.type === 'stage-end' && end.result.file.cppn.genome).toEqual(champions[0].file.cppn.genome);
  });

  it('refuses malformed ones, naming the field', () => {
    const bad: [Record<string, unknown>, RegExp][] = [
      [{ stage: -1 }, /progress\.stage/],
      [{ stageBudget: 0 }, /progress\.stageBudget/],
      [{ stageBest: -0.5 }, /progress\.stageBest/],
      [{ episodes: 1.5 }, /progress\.episodes/],
      [{ stageEta: -3 }, /progress\.stageEta/],
      [{ stageName: 'x'.repeat(100) }, /progress\.stageName/],
      [{ attempt: -1 }, /progress\.attempt/],
      [{ attempt: 0.5 }, /progress\.attempt/],
    ];
    for (const [patch, want] of bad) expect(() => parseFromTrainWorker({ v: 1, type: 'recipe-progress', progress: { ...progress, ...patch } })).toThrow(want);
    expect(() => parseFromTrainWorker({ v: 1, type: 'stage-end', result: { ...champions[0], best: NaN }, stages: 3, final: true })).toThrow(/result\.best/);
    expect(() => parseFromTrainWorker({ v: 1, type: 'stage-end', result: champions[0], stages: 3, final: 'yes' })).toThrow(/final/);
    expect(() => parseFromTrainWorker({ v: 1, type: 'stage-end', result: { ...champions[0], file: null }, stages: 3, final: true })).toThrow(/result\.file/);
  });
});

describe('the IndexedDB record of a recipe run', () => {
  const record = () => ({ kind: 'recipe', checkpoint: structuredClone(cp), stageChampions: structuredClone(champions), populationOverride: { from: 6, to: 6 }, workers: 1, savedAt: '2025-01-01T12:00:00.000Z' });

  it('reads back whole, and a plain run\'s record still reads as one', () => {
    const saved = parseSavedRecord(record());
    expect('kind' in saved && saved.checkpoint).toEqual(cp);
    if ('kind' in saved) expect(RecipeRun.fromCheckpoint(saved.checkpoint).generation).toBe(3);
    const plain = parseSavedRecord({ checkpoint: cp.trainer, workers: 1, savedAt: '2025-01-01T12:00:00.000Z' });
    expect('kind' in plain).toBe(false);
    // A recipe checkpoint without the recipe record's kind is not a plain run.
    expect(() => parseSavedRecord({ checkpoint: cp, workers: 1, savedAt: '2025-01-01T12:00:00.000Z' })).toThrow(/checkpoint\.format: not an Arachne training checkpoint/);
  });

  it('refuses a bad record, naming the field', () => {
    expect(() => parseSavedRecord({ ...record(), kind: 'other' })).toThrow(/kind: expected "recipe" or none/);
    expect(() => parseSavedRecord({ ...record(), checkpoint: { format: 'arachne-recipe-checkpoint' } })).toThrow(/^the saved recipe run is not a valid record: checkpoint\./);
    expect(() => parseSavedRecord({ ...record(), savedAt: 'now' })).toThrow(/savedAt must be an ISO timestamp/);
    expect(() => parseSavedRecord({ ...record(), workers: 100 })).toThrow(/workers/);
  });
});

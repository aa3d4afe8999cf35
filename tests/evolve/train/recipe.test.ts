/**
 * Training recipes (src/evolve/recipe.ts): a tiny recipe made for the test walks through every
 * stage; a run resumed from its checkpoint mid-stage (through JSON, as from disk) ends exactly as a
 * straight run; malformed recipes are refused with the field named.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { RecipeRun, parseRecipe, stageConfig, type Recipe, type StageEvent } from '../../../src/evolve/train/recipe.js';
import { championFile } from '../../../src/evolve/train/champion-file.js';
import { runAll as runToEnd, tinyRecipe, useSerialEvaluator } from './recipe-fixtures.js';

const tiny = tinyRecipe();
const serial = useSerialEvaluator();
const runAll = (run: RecipeRun, events: StageEvent[] = []): Promise<StageEvent[]> => runToEnd(run, serial(), events);

describe('training recipes', () => {
  it('walks a tiny recipe through every stage, each with its own scoring and champion', async () => {
    const run = RecipeRun.create(tiny, 5);
    const events = await runAll(run);
    const ends = events.filter((e) => e.kind === 'stage-end');
    expect(ends.map((e) => e.stage)).toEqual([0, 1, 2]);
    // Stage 1 advances on fitness after its minimum of 2 generations; the others run their budget.
    expect(ends.map((e) => (e.kind === 'stage-end' ? e.generations : 0))).toEqual([2, 2, 2]);
    const configs = ends.map((e) => (e.kind === 'stage-end' ? e.config : null)!);
    expect(configs[0].seconds).toBe(1);
    expect(configs[1]).toMatchObject({ seconds: 2, stallSeconds: 1, kicks: { count: 1, strength: 0.3 }, robust: { draws: 2, aggregate: 'lowerHalfMean', racing: true } });
    expect(configs[1].sim).toMatchObject({ restNoise: 0.02, insertionOrder: 'original' });
    expect(configs[2].robust).toMatchObject({ draws: 2, aggregate: 'mean', racing: false });
    expect(configs.every((c) => c.io === 'rhythm')).toBe(true);
    for (const e of ends) if (e.kind === 'stage-end') expect(e.champion).not.toBeNull();
    expect(run.generation).toBe(6);
    // The population carries across stages: generation numbers run on, species persist.
    const gens = events.flatMap((e) => (e.kind === 'generation' ? [e.record.generation] : []));
    expect(gens).toEqual([0, 1, 2, 3, 4, 5]);
  }, 180_000);

  it('resumed mid-stage from a JSON checkpoint, it ends exactly as a straight run', async () => {
    const straight = RecipeRun.create(tiny, 9);
    await runAll(straight);
    const first = RecipeRun.create(tiny, 9);
    while (first.generation < 3) await first.step(serial()); // gen 3 is the middle of stage 2
    expect(first.stage).toBe(1);
    expect(first.stageGenerations).toBe(1);
    const resumed = RecipeRun.fromCheckpoint(JSON.parse(JSON.stringify(first.toCheckpoint())));
    await runAll(resumed);
    expect(resumed.toCheckpoint()).toEqual(straight.toCheckpoint());
  }, 180_000);

  it('with restartImprovement a population enters its next stage with NEAT\'s improvement records afresh; without, they carry over', async () => {
    const records = async (recipe: Recipe) => {
      const run = RecipeRun.create(recipe, 5);
      while (run.stage === 0) await run.step(serial());
      const pop = run.toCheckpoint().trainer.population;
      return { best: pop.species.map((s) => s.bestFitness), bestEver: pop.bestEver?.fitness ?? null, genomes: pop.genomes };
    };
    const kept = await records(tiny);
    const restarted = await records(parseRecipe({ ...tiny, restartImprovement: true }));
    expect(Math.max(...kept.best)).toBeGreaterThan(0);
    expect(kept.bestEver).toBeGreaterThan(0);
    expect(restarted.best.every((b) => b === 0)).toBe(true);
    expect(restarted.bestEver).toBeNull();
    expect(restarted.genomes).toEqual(kept.genomes); // the same population goes on; only the records differ
    expect(() => parseRecipe({ ...tiny, restartImprovement: 'yes' })).toThrow(/restartImprovement/);
  }, 120_000);

  it('takes a stage\'s racing keep fraction, 0.5 when it says none', () => {
    const r = structuredClone(tiny);
    r.stages[1].keep = 0.4;
    expect(stageConfig(parseRecipe(r), 1, 1, 0).robust?.keep).toBe(0.4);
    expect(stageConfig(tiny, 1, 1, 0).robust?.keep).toBe(0.5);
    // A fall factor only where a stage says one, so every recipe without it scores as before.
    r.stages[1].fallFactor = 0.5;
    expect(stageConfig(parseRecipe(r), 1, 1, 0).robust?.fallFactor).toBe(0.5);
    expect(stageConfig(tiny, 1, 1, 0).robust).not.toHaveProperty('fallFactor');
  });

  it('gives every stage the recipe\'s soft start unless the stage sets its own, none when neither says', () => {
    const r = structuredClone(tiny);
    r.softStart = 0.75;
    const parsed = parseRecipe(r);
    for (const k of [0, 1, 2]) expect(stageConfig(parsed, k, 1, 0).softStart).toBe(0.75);
    expect(stageConfig(tiny, 1, 1, 0).softStart).toBeUndefined();
    r.stages[1].softStart = 0;
    r.stages[2].softStart = 0.5;
    const staged = parseRecipe(r);
    expect([0, 1, 2].map((k) => stageConfig(staged, k, 1, 0).softStart)).toEqual([0.75, undefined, 0.5]);
  });

  it('trains with a version-5 recipe\'s rest offset: its champions are scored and written with it', async () => {
    const r = structuredClone(tiny);
    (r as { version: number }).version = 5;
    r.restOffset = 0.2;
    r.stages = r.stages.slice(0, 1);
    const plain = structuredClone(tiny);
    plain.stages = plain.stages.slice(0, 1);
    const [withOffset, without] = await Promise.all([runAll(RecipeRun.create(parseRecipe(r), 5)), runAll(RecipeRun.create(parseRecipe(plain), 5))]);
    const end = (events: StageEvent[]) => events.find((e) => e.kind === 'stage-end')!;
    const a = end(withOffset), b = end(without);
    if (a.kind !== 'stage-end' || b.kind !== 'stage-end') throw new Error('no stage end');
    expect(championFile(a.config, a.champion!, '2026-12-24T00:00:00.000Z').controller.restOffset).toBe(0.2);
    expect(championFile(b.config, b.champion!, '2026-12-24T00:00:00.000Z').controller).not.toHaveProperty('restOffset');
    // The same seed and genomes, scored with commands read from the rest pose: other fitness.
    expect(a.best).not.toBe(b.best);
  });

  it('gives every stage of a version-5 recipe its rest offset, and refuses one it cannot apply', () => {
    const r = structuredClone(tiny);
    (r as { version: number }).version = 5;
    r.restOffset = 0.2;
    const parsed = parseRecipe(r);
    for (const k of [0, 1, 2]) expect(stageConfig(parsed, k, 1, 0).restOffset).toBe(0.2);
    expect(stageConfig(tiny, 1, 1, 0)).not.toHaveProperty('restOffset');
    const bad = (patch: (r: Recipe) => void): (() => void) => () => { const b = structuredClone(r); patch(b); parseRecipe(b); };
    expect(bad((b) => { (b as { version: number }).version = 4; })).toThrow(/restOffset: needs version 5/);
    expect(bad((b) => { b.restOffset = 0; })).toThrow(/restOffset/);
    expect(bad((b) => { b.restOffset = 1.5; })).toThrow(/restOffset/);
  });

  it('refuses malformed recipes, naming the field', () => {
    const bad = (patch: (r: Recipe) => void): (() => void) => () => { const r = structuredClone(tiny); patch(r); parseRecipe(r); };
    expect(bad((r) => { r.stages = []; })).toThrow(/stages/);
    expect(bad((r) => { (r as { version: number }).version = 6; })).toThrow(/version/);
    expect(bad((r) => { r.stages[0].advance.maxGenerations = 0; })).toThrow(/maxGenerations/);
    expect(bad((r) => { r.stages[1].sim = { restNoise: 5 }; })).toThrow(/stages\.1\.sim.*restNoise/);
    expect(bad((r) => { r.stages[1].keep = 0; })).toThrow(/stages\.1\.keep/);
    expect(bad((r) => { r.stages[1].keep = 1.5; })).toThrow(/stages\.1\.keep/);
    expect(bad((r) => { r.stages[1].fallFactor = 0; })).toThrow(/stages\.1\.fallFactor/);
    expect(bad((r) => { r.stages[1].fallFactor = 2; })).toThrow(/stages\.1\.fallFactor/);
    expect(bad((r) => { r.softStart = 6; })).toThrow(/softStart/);
    expect(bad((r) => { r.task = 'stand'; })).toThrow(/stall stop is for walking/);
    expect(bad((r) => { (r.stages[0] as Record<string, unknown>).extra = 1; })).toThrow(/extra|Invalid key/);
    expect(bad((r) => { r.stages[2].task = 'stand'; })).toThrow(/stages\.2\.task: stand trains a stander, the recipe a mover/);
    expect(bad((r) => { r.stages[1].task = 'turn_left'; })).toThrow(/stages\.1\.stallSeconds: a stall stop is for walking stages/);
  });

  it('a stage may change the task within the controller kind: the shipped turner recipes walk first, then turn', () => {
    for (const side of ['left', 'right'] as const) {
      const r = parseRecipe(JSON.parse(readFileSync(`public/recipes/turn_${side}.json`, 'utf8')));
      expect(r.task).toBe(`turn_${side}`);
      const tasks = r.stages.map((_, k) => stageConfig(r, k, 1, 0).task);
      expect(tasks).toEqual(['walk', 'walk', `turn_${side}`]);
      expect(stageConfig(r, 2, 1, 0).io).toBe('rhythm');
    }
    const index = JSON.parse(readFileSync('public/recipes/index.json', 'utf8')) as { recipes: { file: string }[] };
    for (const { file } of index.recipes) expect(() => parseRecipe(JSON.parse(readFileSync(`public/recipes/${file}`, 'utf8')))).not.toThrow();
  });
});

/**
 * The page's recipe runs reach the CLI's champions (src/evolve/recipe-loop.ts): a start-recipe
 * command as the training worker receives it (checked by parseToTrainWorker, the population
 * override applied by recipeForRun) and driven by recipeStep, the loop the worker runs, gives the
 * same stage champions and the same final checkpoint as `arachne train --recipe FILE` run on the
 * same recipe with that population written into the file.
 */
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { RecipeRun, parseRecipe } from '../../../src/evolve/train/recipe.js';
import { recipeForRun, recipeStep, stageBest, type StageChampion } from '../../../src/evolve/train/recipe-loop.js';
import { SerialEvaluator } from '../../../src/evolve/train/evaluator.js';
import { parseGenomeFile, type GenomeFile } from '../../../src/evolve/files/genome-file.js';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { parseToTrainWorker } from '../../../src/workers/train-protocol.js';
import { runRecipe } from '../../../src/cli/train-recipe.js';
import { captured } from '../../cli/capture.js';

const tiny = parseRecipe(JSON.parse(readFileSync('tests/fixtures/recipes/tiny.json', 'utf8')));
const SEED = 3;
const POPULATION = 5; // the override (tiny's own is 6)
const wasmModule = new WebAssembly.Module(new Uint8Array([0x00, 0x61, 0x73, 0x6d, 1, 0, 0, 0]));

let evaluator: SerialEvaluator;
let dir: string;
beforeAll(async () => {
  evaluator = new SerialEvaluator(await loadAmmoNode());
  dir = mkdtempSync(join(tmpdir(), 'arachne-recipe-loop-'));
});
afterAll(async () => {
  await evaluator.close();
  rmSync(dir, { recursive: true, force: true });
});

/** A genome file with its creation time (the only clock in it) blanked. */
const timeless = (f: GenomeFile): GenomeFile => ({ ...f, provenance: { ...f.provenance, createdAt: '' } });

describe('recipe runs in the page and the CLI', () => {
  it('the worker\'s path (start-recipe, recipeForRun, recipeStep) gives the CLI\'s stage champions and checkpoint', async () => {
    // The page's path: the command as the worker parses it, the override, the worker's loop.
    const m = parseToTrainWorker({ v: 1, type: 'start-recipe', recipe: structuredClone(tiny), seed: SEED, population: POPULATION, workers: 1, wasmModule });
    if (m.type !== 'start-recipe') throw new Error('expected start-recipe');
    const run = RecipeRun.create(recipeForRun(m.recipe, m.population), m.seed);
    const page: StageChampion[] = [];
    const bests: number[][] = [[], [], []];
    while (!run.done) {
      const step = await recipeStep(run, evaluator, () => '2025-01-01T00:00:00.000Z');
      bests[step.stage].push(step.record.best);
      if (step.ended) page.push(step.ended);
    }
    expect(page.map((c) => c.stage)).toEqual([0, 1, 2]);
    expect(page.map((c) => c.name)).toEqual(['first', 'robust', 'last']);
    page.forEach((c) => expect(c.best).toBe(Math.max(...bests[c.stage])));

    // The CLI's path: the same recipe with the population written into the file.
    const file = join(dir, 'tiny-5.json');
    writeFileSync(file, JSON.stringify({ ...tiny, population: POPULATION }));
    const out = join(dir, 'out');
    await captured(() => runRecipe(['--recipe', file, '--out', out, '--seed', String(SEED), '--workers', '1', '--quiet']));
    for (const c of page) {
      const cli = parseGenomeFile(readFileSync(join(out, `stage-${c.stage + 1}-${c.name}.json`), 'utf8'));
      expect(timeless(c.file)).toEqual(timeless(cli));
    }
    const cp = JSON.parse(readFileSync(join(out, 'checkpoint.json'), 'utf8'));
    expect(JSON.parse(JSON.stringify(run.toCheckpoint()))).toEqual(cp);
    expect(cp.recipe.population).toBe(POPULATION);
  }, 120_000);

  it('stageBest follows the stage (0 as a stage starts) and recipeForRun checks the override', async () => {
    const run = RecipeRun.create(tiny, 1);
    expect(stageBest(run)).toBe(0);
    const step = await recipeStep(run, evaluator, () => 'now');
    expect(stageBest(run)).toBe(step.record.best);
    expect(run.toCheckpoint().stageBest).toBe(stageBest(run));
    expect(recipeForRun(tiny)).toEqual(tiny);
    expect(recipeForRun(tiny, 9).population).toBe(9);
    expect(() => recipeForRun(tiny, 2)).toThrow(/population/);
    expect(() => recipeForRun(tiny, 4.5)).toThrow(/population/);
  }, 60_000);
});

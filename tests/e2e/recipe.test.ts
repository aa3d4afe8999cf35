/**
 * A training recipe from the Train tab, end to end, as a person runs one: recipe mode (the default,
 * with the walker_checked recipe selected), a custom recipe file uploaded (tests/fixtures/recipes/tiny.json:
 * the shipped recipes' stages last minutes), a population override, start; the stage line moves
 * through every stage, each stage's champion joins the library, and "Drive it" makes the recipe's
 * result the live world's walk controller. The result is trained with the settings the same
 * recipe, seed and population give in Node (the CLI's loop: task, physics, NEAT parameters with the
 * overridden population, substrate, scoring) and is Node's result to the bit (genome, fitness and
 * every field but the creation time: both compute their math with det-math's portable rule, where
 * the engines' own Math functions differ in the last bit), and a run paused, reloaded and resumed
 * from its IndexedDB checkpoint reaches exactly the same champion. A recipe with a restart, for a
 * stage that misses its fitness (tests/fixtures/recipes/tiny-restart.json) or for a champion check
 * (tiny-check.json, recipe version 4), shows its second attempt and ends on Node's result.
 */
import { readFileSync } from 'node:fs';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { RUN_E2E, openApp, startHarness, type Harness } from './harness.js';
import { RecipeRun, parseRecipe } from '../../src/evolve/train/recipe.js';
import { recipeForRun, recipeStep } from '../../src/evolve/train/recipe-loop.js';
import { SerialEvaluator } from '../../src/evolve/train/evaluator.js';
import { parseGenomeFile, type GenomeFile } from '../../src/evolve/files/genome-file.js';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';

const TINY = 'tests/fixtures/recipes/tiny.json';
const SEED = 3;
const POPULATION = 5;
let h: Harness;

/** The final stage champion of a recipe (default: the tiny one) in Node, as `arachne train --recipe` gets it. */
async function nodeResult(file = TINY): Promise<GenomeFile> {
  const evaluator = new SerialEvaluator(await loadAmmoNode());
  try {
    const run = RecipeRun.create(recipeForRun(parseRecipe(JSON.parse(readFileSync(file, 'utf8'))), POPULATION), SEED);
    let last: GenomeFile | null = null;
    while (!run.done) last = (await recipeStep(run, evaluator, () => '2025-01-01T00:00:00.000Z'))?.ended?.file ?? last;
    return last!;
  } finally {
    await evaluator.close();
  }
}

const timeless = (f: GenomeFile): GenomeFile => ({ ...f, provenance: { ...f.provenance, createdAt: '' } });

/** What a champion file says about how it was trained, without what depends on the run's trajectory. */
function settings(f: GenomeFile): unknown {
  const { createdAt: _c, evalSeed: _e, generation: _g, notes: _n, ...provenance } = f.provenance;
  return { task: f.task, substrate: f.substrate, controller: f.controller, params: f.params, rules: f.fitness.rules, provenance };
}

type Training = { state: string; mode: string; stage: string; stages: { stage: number; name: string; id: string }[]; result: string | null };
const training = (page: Page): Promise<Training> => page.evaluate(() => (window as any).__arachne.training());

/** Train tab, recipe mode, a recipe file (default: the tiny one) uploaded, seed, one worker and the population override. */
async function setUp(page: Page, file = TINY, name = 'tiny'): Promise<void> {
  await page.click('button[data-tab=train]');
  await page.check('input[name=train-mode][value=recipe]');
  await page.setInputFiles('#recipe-upload', file);
  await page.waitForFunction((n) => (document.querySelector('#recipe-select') as HTMLSelectElement).selectedOptions[0]?.textContent?.startsWith(`custom: ${n}`), name);
  await page.fill('#recipe-seed', String(SEED));
  await page.fill('#recipe-workers', '1');
  await page.fill('#recipe-population', String(POPULATION));
}

/** From now on, keeps every text the stage line shows in window.__stageTexts. */
async function watchStageLine(page: Page): Promise<void> {
  await page.evaluate(() => {
    const el = document.getElementById('recipe-stage')!;
    const seen: string[] = ((window as any).__stageTexts = []);
    new MutationObserver(() => seen.push(el.textContent ?? '')).observe(el, { childList: true, characterData: true, subtree: true });
  });
}

describe.runIf(RUN_E2E)('training recipes in Chromium', () => {
  let expected: GenomeFile;
  let first: GenomeFile | null = null;
  beforeAll(async () => { h = await startHarness(); expected = await nodeResult(); }, 180_000);
  afterAll(async () => { await h?.close(); });

  it('runs a recipe from the Train tab through its stages and drives the result', async () => {
    const { page, errors } = await openApp(h);
    await page.click('button[data-tab=train]');
    // Recipe mode is the default, with the walker_checked recipe selected.
    expect(await page.isChecked('input[name=train-mode][value=recipe]')).toBe(true);
    await page.waitForFunction(() => (document.querySelector('#recipe-select') as HTMLSelectElement).value === 'shipped:walker_checked');
    expect(await page.locator('#recipe-about').textContent()).toMatch(/walker_checked: walk, population 100, 5 stages/);
    await setUp(page);
    await watchStageLine(page);
    await page.click('button[data-action=train-start]');
    await page.waitForFunction(() => (window as any).__arachne.training().state === 'done', null, { timeout: 120_000, polling: 250 });
    const seen: string[] = await page.evaluate(() => (window as any).__stageTexts);
    for (const [k, name] of ['first', 'robust', 'last'].entries()) {
      expect(seen.some((t) => new RegExp(`^stage ${k + 1} of 3: ${name} · generation \\d+ of at most \\d+ · best \\d`).test(t)), name).toBe(true);
    }
    expect(await page.locator('[data-bar=stage]').textContent()).toMatch(/recipe done/);
    const t = await training(page);
    expect(t.mode).toBe('recipe');
    expect(t.stages.map((s) => s.name)).toEqual(['first', 'robust', 'last']);
    expect(t.result).toBe(t.stages[2].id);
    const lib: { id: string; name: string; source: string }[] = await page.evaluate(() => (window as any).__arachne.library());
    for (const s of t.stages) expect(lib.find((e) => e.id === s.id)).toMatchObject({ source: 'trained', name: expect.stringMatching(new RegExp(`tiny recipe, stage ${s.stage + 1}/3 ${s.name} \\(walk, population ${POPULATION}`)) });
    // Trained as the CLI trains this recipe with this seed and population.
    const result = parseGenomeFile(await page.evaluate((id) => (window as any).__arachne.genomeText(id), t.result));
    expect(settings(result)).toEqual(settings(expected));
    expect(timeless(result)).toEqual(timeless(expected));
    expect((result.params.neat as Record<string, number>).populationSize).toBe(POPULATION);
    expect(result.provenance.seed).toBe(SEED);
    first = result;

    const drive = page.locator('button[data-action=drive-result]');
    expect(await drive.isVisible()).toBe(true);
    await drive.click();
    await page.waitForFunction((id) => {
      const a = (window as any).__arachne;
      return a.parts.slots.get('walk') === id && a.sim()?.active === 'walk';
    }, t.result, { timeout: 30_000 });
    expect(await page.getAttribute('button[data-tab=drive]', 'aria-selected')).toBe('true');
    expect(errors).toEqual([]);
    await page.close();
  }, 150_000);

  it('a recipe run paused, reloaded and resumed from IndexedDB reaches the same result', async () => {
    const { page, errors } = await openApp(h);
    await setUp(page);
    // Start, then Pause as soon as the run is going (in the page, so the pause reaches the worker
    // during generation 0 however loaded the machine is): the run stops after generation 0.
    await page.evaluate(() => new Promise<void>((ok) => {
      const button = (action: string): HTMLButtonElement => document.querySelector(`button[data-action=train-${action}]`)!;
      button('start').click();
      const t = setInterval(() => {
        if ((window as any).__arachne.training().state !== 'running') return;
        clearInterval(t);
        button('pause').click();
        ok();
      }, 5);
    }));
    await page.waitForFunction(() => (window as any).__arachne.training().state === 'paused', null, { timeout: 60_000, polling: 100 });
    await page.reload();
    await page.waitForFunction(() => (window as any).__arachne?.ready, null, { timeout: 60_000 });
    await page.click('button[data-tab=train]');
    const resume = page.locator('button[data-action=resume-saved]');
    await resume.waitFor({ timeout: 30_000 });
    expect(await page.locator('#panel-train').textContent()).toMatch(new RegExp(`A tiny recipe run \\(seed ${SEED}, population ${POPULATION} instead of 6\\) was saved at stage 1 of 3 \\(first\\), generation 1 `));
    await resume.click();
    await page.waitForFunction(() => (window as any).__arachne.training().state === 'done', null, { timeout: 120_000, polling: 250 });
    const t = await training(page);
    // The stage champions from before the reload come back from the saved record; the result is the straight run's.
    expect(t.stages.map((s) => s.name)).toEqual(['first', 'robust', 'last']);
    const result = parseGenomeFile(await page.evaluate((id) => (window as any).__arachne.genomeText(id), t.result));
    expect(first, 'the first test ran').not.toBeNull();
    expect(timeless(result)).toEqual(timeless(first!));
    expect(errors).toEqual([]);
    await page.close();
  }, 150_000);

  it.each([
    ['a stage that misses its fitness', 'tiny-restart'],
    ['a champion check', 'tiny-check'],
  ])('a recipe with a restart (%s) shows its second attempt and ends on Node\'s result', async (_, name) => {
    const file = `tests/fixtures/recipes/${name}.json`;
    const want = await nodeResult(file);
    const { page, errors } = await openApp(h);
    await setUp(page, file, name);
    await watchStageLine(page);
    await page.click('button[data-action=train-start]');
    await page.waitForFunction(() => (window as any).__arachne.training().state === 'done', null, { timeout: 120_000, polling: 250 });
    const seen: string[] = await page.evaluate(() => (window as any).__stageTexts);
    expect(seen.some((t) => /^stage 1 of 3: first/.test(t))).toBe(true);
    expect(seen.some((t) => /^attempt 2 \(restarted from scratch: a stage missed its mark\) · stage 1 of 3: first/.test(t))).toBe(true);
    const t = await training(page);
    const result = parseGenomeFile(await page.evaluate((id) => (window as any).__arachne.genomeText(id), t.result));
    expect(timeless(result)).toEqual(timeless(want));
    expect(errors).toEqual([]);
    await page.close();
  }, 150_000);
});

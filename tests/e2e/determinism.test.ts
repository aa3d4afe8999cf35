/**
 * Bit-for-bit determinism across platforms: the same genome, seed and build give
 * the same trajectory in Node and in a browser Web Worker. The browser side is
 * the page's live worker scoring a shipped genome; the Node side is the same
 * pure evaluation on real ammo in this process. The state hash covers every
 * body's transform and velocities at the last tick.
 *
 * Both sides compute transcendental math with det-math's portable rule (src/core/det-math.ts):
 * the engines' own Math.exp / sin / atan2 ... differ in the last bit (Chromium 156 against Node 20:
 * 3-18 % of arguments), which a training run amplifies. The shipped files below were measured with
 * Node's Math ('native', what their recorded fitness needs), so they are scored here as if they
 * recorded 'portable'. And a short training from scratch in the page's training worker ends with
 * the champion Node's Trainer gets: the same genome, fitness and recorded settings.
 */
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { RUN_E2E, openApp, startHarness, type Harness } from './harness.js';
import { parseGenomeFile } from '../../src/evolve/files/genome-file.js';
import { fileRequest } from '../../src/evolve/train/file-request.js';
import { EvalContext } from '../../src/evolve/train/eval-context.js';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';
import { Trainer, defaultTrainConfig } from '../../src/evolve/train/trainer.js';
import { SerialEvaluator } from '../../src/evolve/train/evaluator.js';
import { championFile } from '../../src/evolve/train/champion-file.js';
import type { GenomeFile } from '../../src/evolve/files/genome-file.js';

let h: Harness;

describe.runIf(RUN_E2E)('determinism across Node and the browser', () => {
  beforeAll(async () => { h = await startHarness(); }, 180_000);
  afterAll(async () => { await h?.close(); });

  // JSON order (arachne-walker), the original's order (original-stander) and its walker without fall termination.
  for (const name of ['arachne-walker.json', 'original-stander.json', 'original-walker.json']) {
    it(`${name}: the same hash and fitness in a browser worker as in Node`, async () => {
      const shipped = parseGenomeFile(readFileSync(`public/genomes/${name}`, 'utf8'));
      const file: GenomeFile = { ...shipped, fitness: { ...shipped.fitness, math: 'portable' } };
      const text = JSON.stringify(file);
      const seconds = 3;
      const seed = 4242;
      // As the page's Insight score builds it (live/insight.ts): the file's own physics and rules, no lead-in, no kicks.
      const node = new EvalContext(await loadAmmoNode()).evaluate(fileRequest(file, { seconds, seed, lead: null, kicks: null }));
      const { page, errors } = await openApp(h);
      const browser = await page.evaluate(
        ([raw, s, sd]) => (window as any).__arachne.parts.live.api.evaluate(JSON.parse(raw as string), s, sd, false),
        [text, seconds, seed] as const,
      ) as { hash: string; fitness: number; distance: number };
      expect(node.hash).toMatch(/^[0-9a-f]{16}$/);
      expect(browser.hash).toBe(node.hash);
      expect(browser.fitness).toBe(node.fitness);
      expect(browser.distance).toBe(node.distance);
      expect(errors).toEqual([]);
      await page.close();
    });
  }

  it('a short training from scratch: the page\'s training worker ends with the champion Node\'s Trainer gets', async () => {
    // Tiny, but every part of a run: NEAT from the minimal seed, decoding, the 'rhythm' IO scheme
    // (sines, atan2 heading), sigmoid substrate, walk scoring; two generations breed on the scores.
    const run = { task: 'walk' as const, populationSize: 6, generations: 2, seconds: 2, seed: 11, workers: 1, io: 'rhythm' as const };
    const { page, errors } = await openApp(h);
    await page.click('button[data-tab=train]');
    const settings = await page.evaluate((r) => {
      const train = (window as any).__arachne.parts.train;
      void train.start({ ...r, stallSeconds: 0 });
      return { motorGain: train.settings.motorGain, massPreset: train.settings.massPreset };
    }, run);
    await page.waitForFunction(() => (window as any).__arachne.training().state === 'done', null, { timeout: 150_000, polling: 250 });
    const lib: { id: string; source: string }[] = await page.evaluate(() => (window as any).__arachne.library());
    const trained = lib.filter((e) => e.source === 'trained');
    expect(trained.length).toBeGreaterThan(0);
    // Each new champion joined the library; the run's is the latest one.
    const files: GenomeFile[] = [];
    for (const e of trained) files.push(parseGenomeFile(await page.evaluate((id) => (window as any).__arachne.genomeText(id), e.id)));
    const browser = files.reduce((a, b) => ((b.provenance.generation ?? -1) > (a.provenance.generation ?? -1) ? b : a));
    expect(errors).toEqual([]);
    await page.close();

    // Node: the same config (TrainingSession.config's, from the tab's physics settings), serially.
    const config = defaultTrainConfig(run.task, {
      populationSize: run.populationSize, generations: run.generations, seconds: run.seconds, seed: run.seed, io: run.io, sim: settings,
    });
    const trainer = Trainer.create(config);
    const evaluator = new SerialEvaluator(await loadAmmoNode());
    try {
      while (!trainer.done) await trainer.runGeneration(evaluator);
    } finally {
      await evaluator.close();
    }
    const node = championFile(config, trainer.champion!, browser.provenance.createdAt);
    expect(browser.fitness.math).toBe('portable');
    expect(browser.controller.oscillator).toBe('rhythm');
    expect(browser.provenance.generation).toBe(node.provenance.generation);
    expect(browser.cppn.genome).toEqual(node.cppn.genome);
    expect(browser.fitness.value).toBe(node.fitness.value);
    expect(browser).toEqual(node);
  }, 240_000);
});

/**
 * Bit-for-bit determinism across platforms: the same genome, seed and build give
 * the same trajectory in Node and in a browser Web Worker. The browser side is
 * the page's live worker scoring a shipped genome; the Node side is the same
 * pure evaluation on real ammo in this process. The state hash covers every
 * body's transform and velocities at the last tick.
 */
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { RUN_E2E, openApp, startHarness, type Harness } from './harness.js';
import { parseGenomeFile, recordedEvaluation } from '../../src/evolve/genome-file.js';
import { EvalContext } from '../../src/evolve/evaluate.js';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';
import { validateSimParams } from '../../src/sim/params.js';
import type { TaskName } from '../../src/evolve/tasks.js';

let h: Harness;

describe.runIf(RUN_E2E)('determinism across Node and the browser', () => {
  beforeAll(async () => { h = await startHarness(); }, 180_000);
  afterAll(async () => { await h?.close(); });

  // JSON order (arachne-walker), the original's order (original-stander) and its walker without fall termination.
  for (const name of ['arachne-walker.json', 'original-stander.json', 'original-walker.json']) {
    it(`${name}: the same hash and fitness in a browser worker as in Node`, async () => {
      const text = readFileSync(`public/genomes/${name}`, 'utf8');
      const file = parseGenomeFile(text);
      const seconds = 3;
      const seed = 4242;
      const { rules, stallSeconds } = recordedEvaluation(file);
      const sim = validateSimParams(file.params.sim);
      if (!sim.ok) throw new Error(sim.errors.join('; '));
      const node = new EvalContext(await loadAmmoNode()).evaluate({
        index: 0, genome: file.cppn.genome, substrate: file.substrate, oscillator: file.controller.oscillator,
        task: file.task as TaskName, sim: sim.params, seconds, seed, rules,
        ...(stallSeconds ? { stallSeconds } : {}),
      });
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
});

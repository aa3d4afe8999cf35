import { describe, expect, it } from 'vitest';
import { createNodePool } from '../../src/workers/node-pool.js';
import { BatchCancelledError } from '../../src/workers/pool.js';
import { SerialEvaluator } from '../../src/evolve/train/evaluator.js';
import { Trainer, defaultTrainConfig } from '../../src/evolve/train/trainer.js';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';

const config = () => defaultTrainConfig('walk', { populationSize: 8, seconds: 0.25, seed: 11, generations: 2 });

describe('WorkerPool', () => {
  it('gives the same results as the serial evaluator, whatever the worker count', async () => {
    const requests = Trainer.create(config()).requests();
    const serial = await new SerialEvaluator(await loadAmmoNode()).evaluate(requests);
    const pool = createNodePool(2);
    try {
      const parallel = await pool.evaluate(requests);
      expect(parallel).toEqual(serial);
      expect(new Set(serial.map((r) => r.hash)).size).toBeGreaterThan(1);
    } finally {
      await pool.close();
    }
  });

  it('replaces crashed and hung workers and scores their genomes 0 with the reason', async () => {
    const requests = Trainer.create(config()).requests().slice(0, 4);
    // The timeout must outlast a normal 0.25 s episode even on a loaded machine.
    const pool = createNodePool(2, { timeoutMs: 8000, maxAttempts: 2 }, new URL('./flaky-worker.ts', import.meta.url));
    try {
      const results = await pool.evaluate(requests);
      expect(results.map((r) => r.index)).toEqual([0, 1, 2, 3]);
      expect(results[1].fitness).toBe(0);
      expect(results[1].error).toMatch(/exited with code 3/);
      expect(results[2].fitness).toBe(0);
      expect(results[2].error).toMatch(/timed out/);
      expect(results[0].error).toBeUndefined();
      expect(results[3].error).toBeUndefined();
      expect(pool.replaced).toBeGreaterThanOrEqual(4);
      // The pool still works after the replacements.
      const again = await pool.evaluate([requests[0]]);
      expect(again[0]).toEqual(results[0]);
    } finally {
      await pool.close();
    }
  });

  it('cancels a batch at once and stays usable', async () => {
    const requests = Trainer.create(config()).requests();
    const pool = createNodePool(2);
    try {
      const pending = pool.evaluate(requests);
      pool.cancel();
      await expect(pending).rejects.toBeInstanceOf(BatchCancelledError);
      const after = await pool.evaluate(requests.slice(0, 2));
      expect(after.map((r) => r.index)).toEqual([0, 1]);
      expect(after.every((r) => r.error === undefined)).toBe(true);
    } finally {
      await pool.close();
    }
  });
});

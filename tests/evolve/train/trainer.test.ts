import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { parseGenomeFile } from '../../../src/evolve/files/genome-file.js';
import { Trainer, defaultTrainConfig, type TrainerCheckpoint } from '../../../src/evolve/train/trainer.js';
import { SerialEvaluator } from '../../../src/evolve/train/evaluator.js';
import { EvalContext } from '../../../src/evolve/train/eval-context.js';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { createNodePool } from '../../../src/workers/node-pool.js';
import { championFile } from '../../../src/evolve/train/champion-file.js';
import { fileRequest } from '../../../src/evolve/train/file-request.js';

describe('Trainer', () => {
  it('resumes from a JSON checkpoint exactly as if never stopped, and its champion replays to its fitness', async () => {
    const ammo = await loadAmmoNode();
    const evaluator = new SerialEvaluator(ammo);
    const config = defaultTrainConfig('walk', { populationSize: 6, seconds: 0.5, seed: 5, generations: 3 });
    const straight = Trainer.create(config);
    while (!straight.done) await straight.runGeneration(evaluator);

    const first = Trainer.create(config);
    await first.runGeneration(evaluator);
    const saved = JSON.parse(JSON.stringify(first.toCheckpoint())) as TrainerCheckpoint;
    const resumed = Trainer.fromCheckpoint(saved);
    while (!resumed.done) await resumed.runGeneration(evaluator);

    expect(resumed.records).toEqual(straight.records);
    expect(resumed.toCheckpoint()).toEqual(straight.toCheckpoint());

    const champ = straight.champion!;
    const c = straight.config;
    const replay = new EvalContext(ammo).evaluate({
      index: 0, genome: champ.genome, substrate: c.substrate, oscillator: 'sincos', task: c.task, sim: c.sim, seconds: c.seconds, seed: champ.seed,
    });
    expect(replay.fitness).toBe(champ.fitness);
    await evaluator.close();
  });

  it('gives identical statistics with 1 and 2 workers', async () => {
    const config = defaultTrainConfig('stand', { populationSize: 6, seconds: 0.5, seed: 9, generations: 2 });
    const serial = new SerialEvaluator(await loadAmmoNode());
    const pool = createNodePool(2);
    try {
      const a = Trainer.create(config);
      const b = Trainer.create(config);
      while (!a.done) await a.runGeneration(serial);
      while (!b.done) await b.runGeneration(pool);
      expect(b.records).toEqual(a.records);
      expect(b.champion).toEqual(a.champion);
    } finally {
      await pool.close();
      await serial.close();
    }
  });

  it('passes the stall stop through the worker protocol: pool and serial agree, and the stop happened', async () => {
    // Started from the tandem walker, whose gait runs down at about 10 s: its own copy stalls (at 13 s).
    const walker = parseGenomeFile(readFileSync('public/genomes/arachne-walker-robust.json', 'utf8'));
    // In the physics it was trained in (JSON order): in the original's order this gait falls instead.
    const config = { ...defaultTrainConfig('walk', { populationSize: 6, seconds: 16, seed: 4, generations: 1, stallSeconds: 3, sim: { insertionOrder: 'json' } }), initialGenome: walker.cppn.genome };
    const serial = new SerialEvaluator(await loadAmmoNode());
    const pool = createNodePool(2);
    try {
      const requests = Trainer.create(config).requests();
      expect(requests.every((r) => r.stallSeconds === 3)).toBe(true);
      const a = await serial.evaluate(requests);
      const b = await pool.evaluate(requests);
      expect(b).toEqual(a);
      // A field the protocol dropped would show as no stall in the pool's results.
      expect(a[0].terms.stalledAt).toBeGreaterThanOrEqual(3);
    } finally {
      await pool.close();
      await serial.close();
    }
  });

  it('rejects a checkpoint from a newer Arachne', () => {
    const cp = Trainer.create(defaultTrainConfig('stand', { populationSize: 8 })).toCheckpoint();
    expect(() => Trainer.fromCheckpoint({ ...cp, version: 2 as 1 })).toThrow(/newer/);
  });
});

describe('trainer: repeats reuse their result when the seed cannot matter', () => {
  it('evaluates fewer episodes and tells the same fitness as evaluating every genome', async () => {
    const config = defaultTrainConfig('walk', { populationSize: 12, seconds: 1, seed: 2, generations: 4, io: 'rhythm' });
    const serial = new SerialEvaluator(await loadAmmoNode());
    let episodes = 0;
    const counting = { workers: 1, evaluate: (reqs: Parameters<typeof serial.evaluate>[0], cb?: Parameters<typeof serial.evaluate>[1]) => { episodes += reqs.length; return serial.evaluate(reqs, cb); }, close: async () => {} };
    try {
      const t = Trainer.create(config);
      for (let g = 0; g < 4; g++) {
        const all = await serial.evaluate(t.requests()); // every genome, independently
        const fit = all.map((r) => r.fitness);
        const rec = await t.runGeneration(counting);
        expect(rec.best).toBe(Math.max(...fit));
        expect(rec.mean).toBeCloseTo(fit.reduce((a, b) => a + b, 0) / fit.length, 12);
      }
      expect(episodes).toBeLessThan(4 * 12); // NEAT's elites and unmutated copies were not run again
    } finally {
      await serial.close();
    }
  }, 60_000);

  it('trains mirror images through the worker protocol; the champion file records the mirror and replays to its fitness', async () => {
    const left = parseGenomeFile(readFileSync('public/genomes/arachne-turn-left-handover.json', 'utf8'));
    const base = { ...defaultTrainConfig('turn_right', { populationSize: 4, seconds: 5, seed: 3, generations: 1, io: 'rhythm', sim: left.params.sim }), initialGenome: left.cppn.genome };
    const serial = new SerialEvaluator(await loadAmmoNode());
    const pool = createNodePool(2);
    try {
      const a = Trainer.create({ ...base, mirror: true });
      const b = Trainer.create({ ...base, mirror: true });
      const plain = Trainer.create(base);
      await a.runGeneration(serial);
      await b.runGeneration(pool);
      await plain.runGeneration(serial);
      expect(b.records).toEqual(a.records);
      // The left turner's copies turn left: scored as right turners they are far behind their mirror images.
      expect(a.records[0].bestTerms.turned).toBeGreaterThan(3 * plain.records[0].bestTerms.turned);
      const file = championFile(a.config, a.champion!, '2026-01-01T00:00:00.000Z');
      expect(file.controller.mirror).toBe(true);
      expect(new EvalContext(await loadAmmoNode()).evaluate(fileRequest(file, {})).fitness).toBe(file.fitness.value);
    } finally {
      await pool.close();
      await serial.close();
    }
  }, 60_000);
});

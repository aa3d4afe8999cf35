/**
 * Robust scoring (src/evolve/robust.ts): aggregates, the racing schedule, racing against a
 * constructed population whose true ranking is known, and a real trainer generation that gives the
 * same records with one worker and with two.
 */
import { describe, expect, it } from 'vitest';
import { aggregate, drawScore, medianDraw, race, raceEpisodes, rungs, type RobustScoring } from '../../../src/evolve/train/robust.js';
import { Rng } from '../../../src/core/rng.js';
import { Trainer, defaultTrainConfig } from '../../../src/evolve/train/trainer.js';
import { SerialEvaluator } from '../../../src/evolve/train/evaluator.js';
import { createNodePool } from '../../../src/workers/node-pool.js';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { parseTrainArgs } from '../../../src/cli/train-args.js';
import { TrainConfigSchema } from '../../../src/workers/train-schemas.js';
import * as v from 'valibot';
import { readFileSync } from 'node:fs';
import { validateGenomeFile } from '../../../src/evolve/files/genome-file.js';

const cfg = (draws: number, racing = true, agg: RobustScoring['aggregate'] = 'lowerHalfMean'): RobustScoring => ({ draws, aggregate: agg, racing, keep: 0.5 });

describe('robust scoring', () => {
  it('aggregates: mean, and the mean of the worse half (ceil(n/2) values)', () => {
    expect(aggregate([4, 1, 3, 2], 'mean')).toBe(2.5);
    expect(aggregate([4, 1, 3, 2], 'lowerHalfMean')).toBe(1.5);
    expect(aggregate([5, 1, 9], 'lowerHalfMean')).toBe(3); // (1 + 5) / 2
    expect(aggregate([7], 'lowerHalfMean')).toBe(7);
    expect(aggregate([], 'mean')).toBe(0);
    expect(medianDraw([5, 1, 9, 3])).toBe(3); // lower median 3 is draw 3
    expect(medianDraw([2, 2, 2])).toBe(1);
  });

  it('runs rungs of 1, 2, 4 ... draws, and counts the episodes exactly', () => {
    expect(rungs(4, true)).toEqual([1, 2, 4]);
    expect(rungs(6, true)).toEqual([1, 2, 4, 6]);
    expect(rungs(1, true)).toEqual([1]);
    expect(rungs(4, false)).toEqual([4]);
    expect(raceEpisodes(100, cfg(4))).toBe(100 + 50 * 1 + 25 * 2);
    expect(raceEpisodes(100, cfg(4, false))).toBe(400);
  });

  it('never drops the true best: a constructed population with noisy draws', async () => {
    // Genome i's draws are its true quality q_i plus noise smaller than the gap to the next one, so
    // the best genome's worst draw beats every other genome's best: racing must keep it to the end.
    const rng = new Rng(5);
    const n = 40;
    const quality = Array.from({ length: n }, (_, i) => ((i * 17) % n) * 1.0);
    const best = quality.indexOf(Math.max(...quality));
    const draw = (i: number): number => quality[i] + rng.uniform(-0.45, 0.45);
    const calls: number[] = [];
    const out = await race(n, cfg(8), async (pairs) => { calls.push(pairs.length); return pairs.map(([i]) => draw(i)); });
    expect(out.fitness[best].length).toBe(8);
    expect(out.scores.indexOf(Math.max(...out.scores))).toBe(best);
    expect(calls).toEqual([40, 20, 20, 20]); // 40 x 1, then 20 x 1 more, 10 x 2 more, 5 x 4 more
    // Nothing stopped early outranks a genome that went further.
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) {
        if (out.fitness[i].length < out.fitness[j].length) expect(out.scores[i]).toBeLessThanOrEqual(out.scores[j]);
      }
    }
  });

  it('keeps a genome whose lucky first draw is not its rank: it is raced on more draws, not crowned', async () => {
    // Genome 0 draws 100 once and then 0s; genome 1 draws 10 every time. Lower-half mean over 4: 0 vs 10.
    const seq: Record<number, number[]> = { 0: [100, 0, 0, 0], 1: [10, 10, 10, 10], 2: [1, 1, 1, 1], 3: [0, 0, 0, 0] };
    const out = await race(4, cfg(4), async (pairs) => pairs.map(([i, k]) => seq[i][k]));
    expect(out.scores[1]).toBe(10);
    expect(out.scores[0]).toBeLessThan(out.scores[1]);
  });

  it('a fall factor counts a draw that fell at that fraction, and crowns the upright genome over a faster faller', async () => {
    expect(drawScore(10, true, { ...cfg(4), fallFactor: 0.5 })).toBe(5);
    expect(drawScore(10, false, { ...cfg(4), fallFactor: 0.5 })).toBe(10);
    expect(drawScore(10, true, cfg(4))).toBe(10); // absent: as before
    expect(drawScore(Number.NaN, true, { ...cfg(4), fallFactor: 0.5 })).toBe(0);
    expect(drawScore(-1, false, cfg(4))).toBe(0);
    // Genome 0 goes 8 and falls in every draw; genome 1 goes 5 upright; genome 2 goes 3 and falls.
    const draws: Record<number, { fitness: number; fell: boolean }> = {
      0: { fitness: 8, fell: true }, 1: { fitness: 5, fell: false }, 2: { fitness: 3, fell: true },
    };
    const scored = (c: RobustScoring) => race(3, c, async (pairs) => pairs.map(([i]) => drawScore(draws[i].fitness, draws[i].fell, c)));
    const before = await scored(cfg(4));
    expect(before.scores.indexOf(Math.max(...before.scores))).toBe(0);
    const after = await scored({ ...cfg(4), fallFactor: 0.5 });
    expect(after.scores.indexOf(Math.max(...after.scores))).toBe(1);
    expect(after.scores[1]).toBe(5);
    expect(after.scores[2]).toBeLessThanOrEqual(1.5); // the fallers keep their order below it
  });

  it('refuses a bad fall factor at the CLI and in a worker\'s train config, and keeps a good one', () => {
    const args = (...extra: string[]) => parseTrainArgs(['--task', 'walk', '--out', 'x', ...extra]);
    expect(args('--draws', '4', '--fall-factor', '0.5').start).toMatchObject({ robust: { fallFactor: 0.5 } });
    expect(args('--draws', '4').start).not.toMatchObject({ robust: { fallFactor: expect.anything() } });
    expect(() => args('--draws', '4', '--fall-factor', '0')).toThrow(/fall-factor/);
    expect(() => args('--fall-factor', '0.5')).toThrow(/need --draws/);
    const config = (fallFactor: unknown) => ({ ...defaultTrainConfig('walk', {}), robust: { ...cfg(4), fallFactor } });
    expect(v.parse(TrainConfigSchema, config(0.5)).robust?.fallFactor).toBe(0.5);
    for (const bad of [0, 1.5, -1]) expect(() => v.parse(TrainConfigSchema, config(bad))).toThrow(/fallFactor/);
    // A genome file records it in its provenance's robust scoring.
    const file = JSON.parse(readFileSync(new URL('../../../public/genomes/arachne-stander-handoff.json', import.meta.url), 'utf8'));
    const withFactor = (f: unknown) => ({ ...file, provenance: { ...file.provenance, robust: { ...file.provenance.robust, fallFactor: f } } });
    expect(validateGenomeFile(withFactor(0.5)).provenance.robust?.fallFactor).toBe(0.5);
    expect(() => validateGenomeFile(withFactor(3))).toThrow(/fallFactor/);
  });

  it('a trainer generation with robust scoring gives the same records with one worker and with two', async () => {
    const config = defaultTrainConfig('walk', {
      populationSize: 8, seconds: 2, seed: 3, generations: 2, io: 'rhythm',
      robust: { draws: 4, aggregate: 'lowerHalfMean', racing: true, keep: 0.5 }, kicks: { count: 1, strength: 0.3 },
      sim: { restNoise: 0.02 },
    });
    const serial = new SerialEvaluator(await loadAmmoNode());
    const pool = createNodePool(2);
    try {
      const a = Trainer.create(config);
      const b = Trainer.create(config);
      let episodesA = 0;
      for (let g = 0; g < 2; g++) {
        await a.runGeneration(serial, () => { episodesA++; });
        await b.runGeneration(pool);
      }
      expect(b.records).toEqual(a.records);
      expect(b.champion).toEqual(a.champion);
      expect(episodesA).toBe(2 * raceEpisodes(8, config.robust!));
      expect(a.champion!.terms.draws).toBe(4);
      expect(a.champion!.drawFitness).toBeDefined();
    } finally {
      await pool.close();
      await serial.close();
    }
  }, 60_000);
});

import { describe, expect, it } from 'vitest';
import { Rng } from '../../../src/core/rng.js';
import { CompiledCppn } from '../../../src/evolve/genome/cppn.js';
import type { CppnGenome } from '../../../src/evolve/genome/genome-types.js';
import { type GenerationStats, Population, WALKING_PRESET, genomeProblems, makeNeatParams } from '../../../src/evolve/neat/index.js';
import { XOR_PARAMS, evaluateXor } from './helpers.js';

const SMALL = makeNeatParams({ populationSize: 60 }, XOR_PARAMS);
const xorFitness = (gs: readonly CppnGenome[]): number[] => gs.map((g) => evaluateXor(g).fitness);

function run(pop: Population, gens: number): GenerationStats[] {
  const stats: GenerationStats[] = [];
  for (let g = 0; g < gens; g++) stats.push(pop.tell(xorFitness(pop.ask())));
  return stats;
}

describe('Population (ask/tell)', () => {
  it('creates a valid, speciated initial population', () => {
    const pop = Population.create(SMALL, new Rng(1));
    expect(pop.generation).toBe(0);
    expect(pop.ask()).toHaveLength(60);
    const state = pop.toJSON();
    expect(state.bestEver).toBeNull();
    for (const g of pop.ask()) expect(genomeProblems(g)).toEqual([]);
    const members = state.species.flatMap((s) => s.members).sort((a, b) => a - b);
    expect(members).toEqual([...Array(60).keys()]);
    expect(Object.isFrozen(pop.ask()[0].connections[0])).toBe(true);
  });

  it('is deterministic: the same seed gives identical generations', () => {
    const a = Population.create(SMALL, new Rng(77));
    const b = Population.create(SMALL, new Rng(77));
    expect(run(a, 5)).toEqual(run(b, 5));
    expect(b.ask()).toEqual(a.ask());
    expect(b.toJSON()).toEqual(a.toJSON());
    const c = Population.create(SMALL, new Rng(78));
    run(c, 5);
    expect(c.ask()).not.toEqual(a.ask());
  });

  it('resumes from a JSON checkpoint exactly as if never stopped', () => {
    const straight = Population.create(SMALL, new Rng(5));
    const straightStats = run(straight, 6);

    const first = Population.create(SMALL, new Rng(5));
    const firstStats = run(first, 3);
    const saved = JSON.stringify(first.toJSON());
    const resumed = Population.fromJSON(JSON.parse(saved));
    expect(resumed.generation).toBe(3);
    const resumedStats = run(resumed, 3);

    expect([...firstStats, ...resumedStats]).toEqual(straightStats);
    expect(resumed.ask()).toEqual(straight.ask());
    // The whole state: genome ids, species, the best genome ever, the rng and the innovations.
    expect(resumed.toJSON()).toEqual(straight.toJSON());
  });

  it('rejects bad checkpoints with every problem listed', () => {
    const json = Population.create(SMALL, new Rng(1)).toJSON();
    expect(() => Population.fromJSON({ ...json, version: 99 } as never)).toThrow(/newer/);
    const broken = { ...json, nextGenomeId: -1, params: { ...json.params, survivalRate: 3 } };
    expect(() => Population.fromJSON(broken)).toThrow(/nextGenomeId[\s\S]*survivalRate|survivalRate[\s\S]*nextGenomeId/);
  });

  it('tell() rejects NaN, infinite, negative fitness and a wrong count, leaving the state unchanged', () => {
    const pop = Population.create(SMALL, new Rng(3));
    const ok = xorFitness(pop.ask());
    const before = pop.toJSON();
    for (const bad of [Number.NaN, -0.5, Number.POSITIVE_INFINITY]) {
      const f = [...ok];
      f[7] = bad;
      expect(() => pop.tell(f)).toThrow(/fitness\[7\]/);
    }
    expect(() => pop.tell(ok.slice(1))).toThrow(/expected 60/);
    expect(pop.toJSON()).toEqual(before);
    expect(pop.tell(ok).generation).toBe(0);
    expect(pop.generation).toBe(1);
    expect(pop.ask()).toHaveLength(60);
  });

  it('keeps the best genome ever, its fitness and the population size', () => {
    const pop = Population.create(SMALL, new Rng(9));
    let best = 0;
    for (const s of run(pop, 8)) {
      best = Math.max(best, s.bestFitness);
      expect(s.bestEverFitness).toBe(best);
      expect(s.species.reduce((n, sp) => n + sp.offspring, 0)).toBe(60);
      expect(s.species.reduce((n, sp) => n + sp.size, 0)).toBe(60);
    }
    const b = pop.toJSON().bestEver!;
    expect(b.fitness).toBe(best);
    expect(evaluateXor(b.genome).fitness).toBe(best);
    expect(pop.ask()).toHaveLength(60);
  });
});

describe('dynamic compatibility threshold', () => {
  // A cheap stand-in task for the 7-input, 2-output HyperNEAT CPPN: fit two functions at 16 fixed points.
  const r = new Rng(99);
  const points = Array.from({ length: 16 }, () => [...Array.from({ length: 6 }, () => r.uniform(-1, 1)), 1]);
  const fitness = (g: CppnGenome): number => {
    const c = new CompiledCppn(g);
    const out = [0, 0];
    let e = 0;
    for (const x of points) {
      c.query(x, out);
      e += (out[0] - Math.sin(3 * x[0] * x[4])) ** 2 + (out[1] - x[1] * x[3]) ** 2;
    }
    return Math.max(0, 64 - e);
  };

  it('steers the species count towards [minSpecies, maxSpecies] (WALKING_PRESET, 150 genomes)', () => {
    // The controller itself, exactly: +0.3 after a generation above the band, -0.3 below it, floor 0.2.
    // The count it achieves, measured over generations 10..59 for seeds 1-4: in the band 54%, 64%,
    // 46%, 100% of the time; within one species of it (9..16) 88%, 98%, 100%, 100%; range 9..19.
    // Species now drift apart about as fast as the threshold rises (self-matings and babies that
    // repeat a parent's network must mutate, issue 10), so a surplus species goes only when it
    // stagnates and the count sits at 16 for stretches. Before that change this test measured 29/30
    // and 30/30 in band over generations 10..39 for seeds 1 and 2.
    const nearBand: number[] = [];
    for (const seed of [1, 2, 3, 4]) {
      const pop = Population.create(WALKING_PRESET, new Rng(seed));
      const counts: number[] = [];
      let threshold = pop.toJSON().compatThreshold;
      for (let g = 0; g < 60; g++) {
        const stats = pop.tell(pop.ask().map(fitness));
        const expected = stats.speciesCount > 15 ? threshold + 0.3 : stats.speciesCount < 10 ? Math.max(threshold - 0.3, 0.2) : threshold;
        expect(stats.compatThreshold).toBeCloseTo(expected, 12);
        threshold = stats.compatThreshold;
        counts.push(stats.speciesCount);
      }
      const warm = counts.slice(10);
      nearBand.push(warm.filter((n) => n >= 9 && n <= 16).length / warm.length);
      expect(Math.min(...warm), `seed ${seed}: ${counts.join(',')}`).toBeGreaterThanOrEqual(8);
      expect(Math.max(...warm), `seed ${seed}: ${counts.join(',')}`).toBeLessThanOrEqual(20);
    }
    expect(nearBand.reduce((a, b) => a + b, 0) / nearBand.length, nearBand.join(', ')).toBeGreaterThanOrEqual(0.9);
  });
});

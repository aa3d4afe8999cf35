/**
 * NEAT 1.2.1's code details and the paper's literal text, as parameters that are off by default
 * (issue 10, item 4): seed and new-link weight ranges, champion copies on population stagnation,
 * speciation against champions, the paper's per-weight replacement, stagnation without the best
 * species' exemption. Defaults leave every earlier run unchanged (the goldens in xor.test.ts and
 * benchmarks.test.ts pin that).
 */
import { describe, expect, it } from 'vitest';
import { Rng } from '../../../src/core/rng.js';
import type { CppnGenome } from '../../../src/evolve/genome/genome-types.js';
import {
  BENCH_VARIANTS, type BenchVariant, XOR_BENCH_PARAMS, benchParams, evaluateXor, runBenchmark,
} from '../../../src/evolve/neat/benchmarks.js';
import {
  DEFAULT_NEAT_PARAMS, InnovationDb, NEW_PARAM_KEYS, Population, compatibilityDistance, makeNeatParams, mutateAddLink, networkKey,
  seedGenome, validateNeatParams,
} from '../../../src/evolve/neat/index.js';
import { mutateWeights } from '../../../src/evolve/neat/mutate.js';
import { adjustedFitness, isStagnant } from '../../../src/evolve/neat/species.js';

const ADDED = ['initialWeightRange', 'newLinkWeightRange', 'stagnationChampionClones', 'speciateByChampion', 'weightReplacementRate', 'stagnationSparesBest'] as const;
const weights = (gs: readonly CppnGenome[]): number[] => gs.flatMap((g) => g.connections.map((c) => c.weight));

describe('the new parameters', () => {
  it('are new keys (older checkpoints load with their defaults) and default to the earlier behaviour', () => {
    for (const k of ADDED) expect(NEW_PARAM_KEYS).toContain(k);
    expect(DEFAULT_NEAT_PARAMS).toMatchObject({
      initialWeightRange: 0, newLinkWeightRange: 0, stagnationChampionClones: false, speciateByChampion: false,
      weightReplacementRate: 0, stagnationSparesBest: true,
    });
    const { initialWeightRange: _a, stagnationSparesBest: _b, ...older } = DEFAULT_NEAT_PARAMS;
    expect(validateNeatParams(older)).toEqual({ ok: true, errors: [] });
    expect(validateNeatParams({ ...DEFAULT_NEAT_PARAMS, weightReplacementRate: 2 }).errors).toEqual(['weightReplacementRate: 2 out of range [0, 1]']);
  });
});

describe('weight ranges', () => {
  it('initialWeightRange bounds the seed weights (0: +-maxWeight)', () => {
    const wide = weights(Population.create(XOR_BENCH_PARAMS, new Rng(3)).ask());
    expect(Math.max(...wide.map(Math.abs))).toBeGreaterThan(4);
    expect(Math.max(...wide.map(Math.abs))).toBeLessThanOrEqual(8);
    const narrow = weights(Population.create(makeNeatParams({ initialWeightRange: 1 }, XOR_BENCH_PARAMS), new Rng(3)).ask());
    expect(Math.max(...narrow.map(Math.abs))).toBeLessThanOrEqual(1);
    expect(Math.max(...narrow.map(Math.abs))).toBeGreaterThan(0.9);
  });

  it('newLinkWeightRange bounds a new link\'s weight (0: weightReplacementMaxPower); same draws either way', () => {
    const draw = (over: object, seed: number): number => {
      const p = makeNeatParams({ ...over, cppnInputs: 3, cppnOutputs: 1, mutateAddLinkFromBiasProb: 0 }, XOR_BENCH_PARAMS);
      const g = seedGenome(p);
      g.connections.splice(0, 1); // free the 1->4 pair
      const db = InnovationDb.forSeed(g);
      expect(mutateAddLink(g, p, db, new Rng(seed))).toBe(true);
      return g.connections.find((c) => c.from === 1)!.weight;
    };
    for (let seed = 1; seed <= 20; seed++) {
      const old = draw({}, seed);
      expect(Math.abs(old)).toBeLessThanOrEqual(2.5);
      expect(draw({ newLinkWeightRange: 1 }, seed)).toBeCloseTo(old / 2.5, 12);
    }
  });

  it('weightReplacementRate: every link replaced with that probability, else perturbed by at most weightMutationMaxPower', () => {
    const base = makeNeatParams({ weightMutationMaxPower: 0.1, weightReplacementMaxPower: 0.001 }, XOR_BENCH_PARAMS);
    const g = seedGenome(base);
    g.connections.forEach((c, k) => { c.weight = 2 + k; });
    const replaced = structuredClone(g);
    mutateWeights(replaced, { ...base, weightReplacementRate: 1 }, new Rng(1));
    for (const c of replaced.connections) expect(Math.abs(c.weight)).toBeLessThanOrEqual(0.001);
    const perturbed = structuredClone(g);
    mutateWeights(perturbed, { ...base, weightReplacementRate: 1e-12 }, new Rng(1));
    perturbed.connections.forEach((c, k) => {
      expect(c.weight).not.toBe(2 + k);
      expect(Math.abs(c.weight - (2 + k))).toBeLessThanOrEqual(0.1);
    });
    // Over many links about one in ten is replaced at 0.1.
    const big = { nodes: g.nodes, connections: Array.from({ length: 2000 }, (_, k) => ({ ...g.connections[0], innovation: k + 1, weight: 5 })) };
    mutateWeights(big, { ...base, weightReplacementRate: 0.1 }, new Rng(2));
    const share = big.connections.filter((c) => Math.abs(c.weight) <= 0.001).length / 2000;
    expect(share).toBeGreaterThan(0.08);
    expect(share).toBeLessThan(0.12);
  });
});

/** A population whose fitness never rises: with populationStagnationGenerations 1 the second tell stagnates. */
function stagnating(over: object): { pop: Population; before: readonly CppnGenome[] } {
  const p = makeNeatParams({ populationSize: 40, compatThreshold: 1.0, populationStagnationGenerations: 1, ...over }, XOR_BENCH_PARAMS);
  const pop = Population.create(p, new Rng(5));
  pop.tell(pop.ask().map((_, i) => 1 + (i % 7)));
  const before = pop.ask();
  const stats = pop.tell(before.map((_, i) => 1 + (i % 5)));
  expect(stats.populationStagnation).toBe(true);
  return { pop, before };
}

describe('stagnationChampionClones (NEAT\'s super_champ_offspring)', () => {
  it('after population stagnation every genome is a copy of one of the two chosen champions, one of each unchanged', () => {
    const { pop, before } = stagnating({ stagnationChampionClones: true });
    const next = pop.ask();
    const links = (g: CppnGenome): string => g.connections.map((c) => c.innovation).join(',');
    const champions = new Set(pop.repeats().filter((r) => r?.kind === 'told').map((r) => (r!.kind === 'told' ? r!.index : -1)));
    expect(champions.size).toBe(2);
    const shapes = [...champions].map((i) => links(before[i]));
    for (const g of next) {
      // Same links as a champion (weights mutated), or one link more (add-link).
      const own = links(g);
      expect(shapes.some((s) => own === s || (own.startsWith(s) && own.split(',').length === s.split(',').length + 1))).toBe(true);
    }
    expect(next.filter((g) => [...champions].some((i) => networkKey(g) === networkKey(before[i])))).toHaveLength(2);
  });

  it('off (the default), the chosen species breed as usual: crossovers, not only copies', () => {
    const { pop } = stagnating({});
    expect(pop.repeats().filter((r) => r !== null).length).toBeLessThan(5);
    const { pop: clones } = stagnating({ stagnationChampionClones: true });
    expect(clones.ask()).not.toEqual(pop.ask());
  });
});

describe('speciateByChampion (NEAT\'s Species::first())', () => {
  it('a new genome joins the oldest species whose champion just evaluated is within the threshold', () => {
    const p = makeNeatParams({ populationSize: 60, speciateByChampion: true }, XOR_BENCH_PARAMS);
    const pop = Population.create(p, new Rng(11));
    for (let gen = 0; gen < 4; gen++) {
      const gs = pop.ask();
      const f = gs.map((g) => evaluateXor(g).fitness);
      const old = pop.toJSON().species;
      const champions = old.map((sp) => ({ id: sp.id, champion: gs[[...sp.members].sort((a, b) => f[b] - f[a] || a - b)[0]] }))
        .sort((a, b) => a.id - b.id);
      pop.tell(f);
      const speciesOf = new Map<number, number>();
      for (const sp of pop.toJSON().species) for (const m of sp.members) speciesOf.set(m, sp.id);
      const lastOld = Math.max(...old.map((sp) => sp.id));
      pop.ask().forEach((g, i) => {
        const home = champions.find((c) => compatibilityDistance(g, c.champion, p) <= p.compatThreshold);
        if (home) expect(speciesOf.get(i), `genome ${i}, generation ${gen + 1}`).toBe(home.id);
        else expect(speciesOf.get(i)).toBeGreaterThan(lastOld);
      });
    }
  });
});

describe('stagnationSparesBest', () => {
  const species = (over: object) => ({ id: 1, representative: seedGenome(XOR_BENCH_PARAMS), members: [0, 1], age: 30, gensNoImprovement: 20, bestFitness: 9, isBest: true, ...over });

  it('true (default): the best species is exempt from speciesMaxStagnation; false: it is not', () => {
    expect(isStagnant(species({}), XOR_BENCH_PARAMS)).toBe(false);
    expect(isStagnant(species({ isBest: false }), XOR_BENCH_PARAMS)).toBe(true);
    expect(isStagnant(species({}), { ...XOR_BENCH_PARAMS, stagnationSparesBest: false })).toBe(true);
    expect(isStagnant(species({ gensNoImprovement: 15 }), { ...XOR_BENCH_PARAMS, stagnationSparesBest: false })).toBe(false);
    expect(adjustedFitness(species({}), [4, 2], { ...XOR_BENCH_PARAMS, stagnationSparesBest: false })).toEqual([0, 0]);
    expect(adjustedFitness(species({}), [4, 2], { ...XOR_BENCH_PARAMS, stagnationSparesBest: false }, false)).toEqual([2, 1]);
  });

  const run = (over: object) => {
    const p = makeNeatParams({ populationSize: 40, speciesMaxStagnation: 0, populationStagnationGenerations: 0, stagnationSparesBest: false, ...over }, XOR_BENCH_PARAMS);
    const pop = Population.create(p, new Rng(4));
    pop.tell(pop.ask().map((_, i) => 1 + (i % 3)));
    return pop.tell(pop.ask().map((_, i) => 1 + (i % 3))); // nobody improves: every species of generation 0 stagnates
  };

  it('false: a stagnant best species gets no offspring while another species is not stagnant', () => {
    const s = run({ compatThreshold: 0.5 });
    const best = s.species.find((sp) => sp.isBest)!;
    expect(best).toMatchObject({ stagnant: true, offspring: 0 });
    expect(s.species.some((sp) => !sp.stagnant)).toBe(true);
    for (const sp of s.species) if (sp.stagnant) expect(sp.offspring).toBe(0);
    expect(s.species.reduce((a, sp) => a + sp.offspring, 0)).toBe(40);
  });

  it('false: with every species stagnant, the shares stay as they were (NEAT: every fitness x 0.01)', () => {
    const s = run({ compatThreshold: 100 });
    expect(s.species).toHaveLength(1);
    expect(s.species[0]).toMatchObject({ stagnant: true, offspring: 40 });
  });
});

describe('benchmark variants', () => {
  it('each variant validates and solves XOR seed 1 within 100 generations', () => {
    for (const v of Object.keys(BENCH_VARIANTS) as BenchVariant[]) {
      const p = benchParams('xor', v);
      expect(validateNeatParams(p).ok).toBe(true);
      expect(p).toMatchObject(BENCH_VARIANTS[v]);
      expect(runBenchmark(evaluateXor, p, 1, 100).solved, v).toBe(true);
    }
    expect(benchParams('xor')).toEqual(XOR_BENCH_PARAMS);
  });
});

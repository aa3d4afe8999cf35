/**
 * NEAT's mechanisms that MultiNEAT lacks or had otherwise (issue 10, item 4): disable on split,
 * disable inheritance, population-level stagnation, forced mutation of self-matings, and exact
 * copies (repeats) reusing their scores.
 */
import { describe, expect, it } from 'vitest';
import { Rng } from '../../../src/core/rng.js';
import { CompiledCppn } from '../../../src/evolve/genome/cppn.js';
import type { CppnGenome } from '../../../src/evolve/genome/genome-types.js';
import {
  DEFAULT_NEAT_PARAMS, InnovationDb, NEW_PARAM_KEYS, Population, type PopulationJson, compatibilityDistance, crossover, networkKey,
  genomeProblems, makeNeatParams, mutateAddLink, mutateAddNeuron, mutateRemoveSimpleNeuron, seedGenome, validateNeatParams,
  withImprovementRestarted,
} from '../../../src/evolve/neat/index.js';
import { breedSpecies } from '../../../src/evolve/neat/reproduce.js';
import { XOR_BENCH_PARAMS, evaluateXor } from '../../../src/evolve/neat/benchmarks.js';
import { evaluateXor as evaluateSignedXor, genome, link, node } from './helpers.js';

const xor = (gs: readonly CppnGenome[]): number[] => gs.map((g) => evaluateXor(g).fitness);

describe('add-node disables the split link', () => {
  it('keeps a->b disabled beside a->n (weight 1) and n->b (the old weight); the network is unchanged in shape', () => {
    const p = makeNeatParams({ cppnInputs: 3, cppnOutputs: 1 });
    const g = seedGenome(p);
    g.connections.forEach((c, k) => { c.weight = 0.5 + k; });
    const before = g.connections.map((c) => ({ ...c }));
    const db = InnovationDb.forSeed(g);
    expect(mutateAddNeuron(g, p, db, new Rng(4))).toBe(true);
    expect(genomeProblems(g)).toEqual([]);
    const hidden = g.nodes.find((n) => n.kind === 'hidden')!;
    const split = g.connections.find((c) => !c.enabled)!;
    expect(g.connections).toHaveLength(before.length + 2);
    expect(before.find((c) => c.innovation === split.innovation)).toEqual({ ...split, enabled: true });
    expect(g.connections.find((c) => c.from === split.from && c.to === hidden.id)).toMatchObject({ weight: 1, enabled: true });
    expect(g.connections.find((c) => c.from === hidden.id && c.to === split.to)).toMatchObject({ weight: split.weight, enabled: true });
    // Bias links are never split; a disabled link is never split again.
    expect(g.nodes.find((n) => n.id === split.from)!.kind).not.toBe('bias');
    for (let s = 0; s < 20; s++) {
      const again = structuredClone(g);
      mutateAddNeuron(again, p, db, new Rng(s));
      expect(again.connections.filter((c) => c.innovation === split.innovation)).toEqual([split]);
    }
  });

  it('the child of an add-node stays within the compatibility threshold of its parent (distance 2 + 0 weight change)', () => {
    const p = makeNeatParams({ cppnInputs: 3, cppnOutputs: 1, weightDiffCoeff: 0.4, activationFunctionDiffCoeff: 0 });
    const g = seedGenome(p);
    const child = structuredClone(g);
    mutateAddNeuron(child, p, InnovationDb.forSeed(g), new Rng(1));
    expect(compatibilityDistance(g, child, p)).toBe(2);
  });

  it('remove-simple-neuron undoes a split: the disabled link comes back with its own weight', () => {
    const p = makeNeatParams({ cppnInputs: 3, cppnOutputs: 1 });
    const g = seedGenome(p);
    g.connections.forEach((c, k) => { c.weight = 0.25 * (k + 1); });
    const original = structuredClone(g);
    const db = InnovationDb.forSeed(g);
    mutateAddNeuron(g, p, db, new Rng(2));
    expect(mutateRemoveSimpleNeuron(g, db, new Rng(0))).toBe(true);
    expect(g).toEqual(original);
  });
});

describe('disable inheritance (the paper\'s 75% rule)', () => {
  // mum: 1->3 enabled, 2->3 disabled; dad: 1->3 disabled, 2->3 enabled (mum is the fitter).
  const mum = genome([node(1, 'input'), node(2, 'bias'), node(3, 'output')], [link(1, 1, 3, 0.5), { ...link(2, 2, 3, -1), enabled: false }]);
  const dad = genome([node(1, 'input'), node(2, 'bias'), node(3, 'output')], [{ ...link(1, 1, 3, 0.7), enabled: false }, link(2, 2, 3, 1)]);

  it('a matching gene disabled in either parent is disabled with probability 0.75 (20,000 matings, +-0.01)', () => {
    const rng = new Rng(12345);
    let disabled = 0;
    let total = 0;
    for (let k = 0; k < 10_000; k++) {
      const baby = crossover({ genome: mum, fitness: 2 }, { genome: dad, fitness: 1 }, { average: k % 2 === 0, interspecies: false }, rng);
      for (const c of baby.connections) { total++; if (!c.enabled) disabled++; }
    }
    expect(total).toBe(20_000);
    expect(Math.abs(disabled / total - 0.75)).toBeLessThan(0.01);
  });

  it('follows disableInheritanceProb, keeps genes enabled in both parents enabled, and a disjoint gene keeps its state', () => {
    const rng = new Rng(7);
    const both = genome(mum.nodes, [link(1, 1, 3, 0.5), link(2, 2, 3, 1)]);
    const withExcess = genome([...mum.nodes, node(4, 'hidden')], [...mum.connections, { ...link(3, 1, 4, 1), enabled: false }, link(4, 4, 3, 1)]);
    for (let k = 0; k < 200; k++) {
      const never = crossover({ genome: mum, fitness: 2 }, { genome: dad, fitness: 1 }, { average: false, interspecies: false, disableInheritanceProb: 0 }, rng);
      expect(never.connections.every((c) => c.enabled)).toBe(true);
      const always = crossover({ genome: mum, fitness: 2 }, { genome: dad, fitness: 1 }, { average: true, interspecies: false, disableInheritanceProb: 1 }, rng);
      expect(always.connections.every((c) => !c.enabled)).toBe(true);
      const enabled = crossover({ genome: both, fitness: 2 }, { genome: both, fitness: 1 }, { average: false, interspecies: false }, rng);
      expect(enabled.connections.every((c) => c.enabled)).toBe(true);
      const excess = crossover({ genome: withExcess, fitness: 2 }, { genome: dad, fitness: 1 }, { average: false, interspecies: false }, rng);
      expect(excess.connections.find((c) => c.innovation === 3)!.enabled).toBe(false);
      expect(excess.connections.find((c) => c.innovation === 4)!.enabled).toBe(true);
    }
  });
});

describe('population-level stagnation', () => {
  const params = makeNeatParams({
    populationSize: 60, dynamicCompatibility: false, compatThreshold: 0.4, populationStagnationGenerations: 3, populationStagnationSpecies: 2,
  }, XOR_BENCH_PARAMS);
  // Generation 0 sets a best no later generation beats; later generations vary, below it.
  const fitness = (gen: number, n: number): number[] => Array.from({ length: n }, (_, i) => (gen === 0 ? (i === 0 ? 10 : 1) : 1 + ((i * 7 + gen) % 13) / 20));

  it('after N generations without progress, only the 2 species with the best genomes breed, in equal shares; then the count restarts', () => {
    const pop = Population.create(params, new Rng(3));
    const fired: number[] = [];
    for (let gen = 0; gen < 10; gen++) {
      const stats = pop.tell(fitness(gen, pop.ask().length));
      expect(stats.species.reduce((a, s) => a + s.offspring, 0)).toBe(60);
      if (!stats.populationStagnation) continue;
      fired.push(gen);
      expect(stats.speciesCount).toBeGreaterThan(2);
      const breeding = stats.species.filter((s) => s.offspring > 0);
      expect(breeding.map((s) => s.offspring)).toEqual([30, 30]);
      const best = [...stats.species].sort((a, b) => b.generationBest - a.generationBest).slice(0, 2);
      expect(breeding.map((s) => s.id).sort()).toEqual(best.map((s) => s.id).sort());
      for (const s of breeding) expect(s.gensNoImprovement).toBe(0);
    }
    // Told at generation 0 (best set); no progress at 1, 2, 3 -> fires at 3, then at 6 and 9.
    expect(fired).toEqual([3, 6, 9]);
  });

  it('is off at 0, and progress (by at least stagnationDelta) restarts the count', () => {
    const off = Population.create(makeNeatParams({ populationStagnationGenerations: 0 }, params), new Rng(3));
    for (let gen = 0; gen < 10; gen++) expect(off.tell(fitness(gen, 60)).populationStagnation).toBe(false);
    const rising = Population.create(params, new Rng(3));
    for (let gen = 0; gen < 10; gen++) expect(rising.tell(Array.from({ length: 60 }, (_, i) => gen + i / 100)).populationStagnation).toBe(false);
    const tiny = Population.create(makeNeatParams({ stagnationDelta: 0.5 }, params), new Rng(3));
    const fired = Array.from({ length: 8 }, (_, gen) => tiny.tell(Array.from({ length: 60 }, () => 1 + gen * 0.01)).populationStagnation);
    expect(fired.indexOf(true)).toBe(3);
  });

  it('restarted records (a recipe stage that changes the scoring): the lower scale is progress, not stagnation', () => {
    const kept = Population.create(params, new Rng(3));
    const restarted = Population.create(params, new Rng(3));
    const firedKept: number[] = [];
    const firedRestarted: number[] = [];
    let pop = restarted;
    for (let gen = 0; gen < 10; gen++) {
      if (gen === 3) {
        // Between generations 2 and 3, as RecipeRun.advance does to the checkpoint of its population.
        const json = withImprovementRestarted(pop.toJSON());
        expect(json.species.every((s) => s.bestFitness === 0 && s.gensNoImprovement === 0)).toBe(true);
        expect(json.bestEver).toBeNull();
        pop = Population.fromJSON(json);
        expect(pop.ask()).toEqual(kept.ask()); // genomes, species and rng stay: only the records change
      }
      if (kept.tell(fitness(gen, 60)).populationStagnation) firedKept.push(gen);
      if (pop.tell(fitness(gen, 60)).populationStagnation) firedRestarted.push(gen);
    }
    // Kept: generation 0's 10 is never beaten, so it fires at 3, 6, 9. Restarted before generation 3:
    // that generation's best (1.6) is a new best-ever, and the count runs from there.
    expect(firedKept).toEqual([3, 6, 9]);
    expect(firedRestarted).toEqual([6, 9]);
  });

  it('defaults: the paper\'s 20 generations and 2 species; disable inheritance 0.75', () => {
    expect(DEFAULT_NEAT_PARAMS).toMatchObject({ populationStagnationGenerations: 20, populationStagnationSpecies: 2, disableInheritanceProb: 0.75 });
  });
});

describe('self-mating is forced to mutate', () => {
  it('a species of copies (different ids) breeds no copy of their network except its champion', () => {
    const p = makeNeatParams({ crossoverRate: 1, overallMutationRate: 0, eliteFraction: 0, interspeciesCrossoverRate: 0 }, XOR_BENCH_PARAMS);
    const g = seedGenome(p);
    g.connections.forEach((c, k) => { c.weight = k / 3; });
    const genomes = Array.from({ length: 10 }, () => structuredClone(g));
    const species = { id: 1, representative: g, members: [...genomes.keys()], age: 1, gensNoImprovement: 0, bestFitness: 1, isBest: true };
    const gen = { genomes, ids: genomes.map((_, i) => 100 + i), fitness: genomes.map(() => 1), species: [species], keys: genomes.map(networkKey) };
    const babies = breedSpecies(species, 20, gen, p, InnovationDb.forSeed(g), new Rng(5));
    expect(networkKey(babies[0])).toBe(networkKey(g)); // the champion, copied unchanged
    for (const b of babies.slice(1)) expect(networkKey(b)).not.toBe(networkKey(g));
  });
});

describe('forward links stay forward (recurrence off)', () => {
  it('add-link never closes a cycle of forward links, even between neurons of equal splitY', () => {
    const p = makeNeatParams({ cppnInputs: 2, cppnOutputs: 1, recurrentProb: 0, linkTries: 400 });
    const hid = (id: number) => ({ ...node(id, 'hidden'), splitY: 0.5 });
    const nodes = [node(1, 'input'), node(2, 'bias'), node(3, 'output'), hid(4), hid(5)];
    const all = [[1, 3], [2, 3], [1, 4], [1, 5], [2, 4], [2, 5], [4, 3], [5, 3]].map(([a, b], k) => link(k + 1, a, b, 1));
    const closed = genome(nodes, [...all, link(9, 4, 5, 1)]); // only 5->4 is left, and it would close 4->5->4
    for (let s = 0; s < 50; s++) expect(mutateAddLink(structuredClone(closed), p, InnovationDb.forSeed(closed), new Rng(s))).toBe(false);
    const open = genome(nodes, all);
    const added = new Set<string>();
    for (let s = 0; s < 50; s++) {
      const g = structuredClone(open);
      expect(mutateAddLink(g, p, InnovationDb.forSeed(open), new Rng(s))).toBe(true);
      added.add(g.connections.filter((c) => c.from >= 4 && c.to >= 4).map((c) => `${c.from}>${c.to}`).join());
    }
    expect([...added].sort()).toEqual(['4>5', '5>4']);
  });
});

describe('championMinSpeciesSize (the paper: only species of more than five copy their champion)', () => {
  const p = makeNeatParams({ championMinSpeciesSize: 5, eliteFraction: 0 }, XOR_BENCH_PARAMS);
  const g = seedGenome(p);
  g.connections.forEach((c, k) => { c.weight = k / 3; });
  const breed = (size: number, isBest: boolean): CppnGenome[] => {
    const genomes = Array.from({ length: size }, (_, i) => ({ ...structuredClone(g), connections: g.connections.map((c) => ({ ...c, weight: c.weight + i })) }));
    const species = { id: 1, representative: g, members: [...genomes.keys()], age: 1, gensNoImprovement: 0, bestFitness: 1, isBest };
    const gen = { genomes, ids: genomes.map((_, i) => i), fitness: genomes.map((_, i) => size - i), species: [species], keys: genomes.map(networkKey) };
    return breedSpecies(species, 8, gen, p, InnovationDb.forSeed(g), new Rng(9)).filter((b) => networkKey(b) === gen.keys[0]);
  };
  it('a species of 5 does not copy its champion, one of 6 does, and so does the best species whatever its size', () => {
    expect(breed(5, false)).toHaveLength(0);
    expect(breed(6, false)).toHaveLength(1);
    expect(breed(2, true)).toHaveLength(1);
    expect(DEFAULT_NEAT_PARAMS.championMinSpeciesSize).toBe(0); // MultiNEAT: always
  });
});

describe('networkKey: the same network, to the bit', () => {
  it('ignores what evaluation never reads; tells apart everything it does', () => {
    const base = genome([node(1, 'input'), node(2, 'bias'), node(3, 'output'), node(4, 'hidden')],
      [link(1, 1, 3, 0.5), { ...link(2, 2, 3, 1), enabled: false }, link(3, 1, 4, 1), link(4, 4, 3, -2)]);
    const k = networkKey(base);
    const variant = (f: (g: CppnGenome) => void): string => { const g = structuredClone(base); f(g); return networkKey(g); };
    expect(variant((g) => { g.nodes[3].splitY = 0.7; })).toBe(k);
    expect(variant((g) => { g.connections[0].recurrent = true; })).toBe(k);
    expect(variant((g) => { g.connections[1].weight = 7; })).toBe(k); // a disabled link
    expect(variant((g) => { g.connections.forEach((c) => { c.innovation += 10; }); })).toBe(k);
    expect(variant((g) => { g.connections[1].enabled = true; })).not.toBe(k);
    expect(variant((g) => { g.connections[0].weight = 0.5 + 2 ** -52; })).not.toBe(k);
    expect(variant((g) => { g.connections[3].weight = 0; })).not.toBe(variant((g) => { g.connections[3].weight = -0; }));
    expect(variant((g) => { g.nodes[3].activation = 'tanh'; })).not.toBe(k);
    expect(variant((g) => { g.nodes[2].slope = 2; })).not.toBe(k);
  });
});

describe('repeats (the same network as a scored genome) reuse their scores', () => {
  const params = makeNeatParams({ populationSize: 60 }, XOR_BENCH_PARAMS);

  it('repeats name the networks told before with their fitness, and siblings within a generation', () => {
    const pop = Population.create(params, new Rng(11));
    expect(pop.repeats().every((r) => r === null)).toBe(true); // random initial weights: all distinct
    let told = new Map<string, { fitness: number; times: number; index: number }>(); // the previous generation's networks
    let prevIds: number[] = [];
    let sawTold = 0;
    for (let gen = 0; gen < 12; gen++) {
      const gs = pop.ask();
      const reps = pop.repeats();
      expect(reps).toHaveLength(gs.length);
      expect(Object.isFrozen(reps)).toBe(true);
      reps.forEach((r, i) => {
        const k = networkKey(gs[i]);
        if (r === null) {
          expect(told.has(k)).toBe(false);
          expect(gs.slice(0, i).some((g) => networkKey(g) === k)).toBe(false);
        } else if (r.kind === 'told') {
          sawTold++;
          expect(r.fitness).toBe(told.get(k)!.fitness);
          expect(r.times).toBe(told.get(k)!.times);
          expect(r.index).toBe(told.get(k)!.index);
          expect(r.genomeId).toBe(prevIds[r.index]);
          expect(evaluateXor(gs[i]).fitness).toBe(r.fitness); // deterministic: the reuse is exact
          expect(r.generation).toBe(gen - 1);
        } else {
          expect(r.index).toBeLessThan(i);
          expect(reps[r.index]).toBeNull();
          expect(networkKey(gs[r.index])).toBe(k);
        }
      });
      prevIds = pop.toJSON().ids;
      const stats = pop.tell(xor(gs));
      const next = new Map<string, { fitness: number; times: number; index: number }>();
      gs.forEach((g, i) => {
        const k = networkKey(g);
        const r = reps[i];
        if (!next.has(k)) next.set(k, { fitness: evaluateXor(g).fitness, times: (r?.kind === 'told' ? r.times : 0) + 1, index: i });
      });
      told = next;
      expect(stats.nextRepeats).toBe(pop.repeats().filter((r) => r !== null).length);
      expect(stats.nextRepeats).toBeGreaterThanOrEqual(1); // the best species' champion at least is copied unchanged
    }
    expect(sawTold).toBeGreaterThan(12);
  });

  it('on a deterministic task, evaluating only non-repeats and filling the rest gives exactly the same run', () => {
    const all = Population.create(params, new Rng(21));
    const reuse = Population.create(params, new Rng(21));
    let evaluated = 0;
    for (let gen = 0; gen < 15; gen++) {
      all.tell(xor(all.ask()));
      const gs = reuse.ask();
      const todo = new Set(reuse.toEvaluate());
      evaluated += todo.size;
      reuse.tell(reuse.fillRepeats(gs.map((g, i) => (todo.has(i) ? evaluateXor(g).fitness : undefined))));
    }
    expect(reuse.toJSON()).toEqual(all.toJSON());
    expect(evaluated).toBeLessThan(15 * 60);
  });

  it('fillRepeats wants a score for every genome that is not a repeat', () => {
    const pop = Population.create(params, new Rng(2));
    pop.tell(xor(pop.ask()));
    const missing = pop.toEvaluate()[0];
    const scores = xor(pop.ask()).map((f, i) => (i === missing ? undefined : f));
    expect(() => pop.fillRepeats(scores)).toThrow(new RegExp(`genome ${missing} is not a repeat`));
    expect(() => pop.fillRepeats([1])).toThrow(/expected 60/);
  });

  it('repeats survive a checkpoint; a version-1 checkpoint (no repeats, older params) still loads', () => {
    const pop = Population.create(params, new Rng(8));
    for (let g = 0; g < 3; g++) pop.tell(xor(pop.ask()));
    const json = JSON.parse(JSON.stringify(pop.toJSON())) as PopulationJson;
    expect(json.version).toBe(2);
    const back = Population.fromJSON(json);
    expect(back.repeats()).toEqual(pop.repeats());
    expect(back.toJSON()).toEqual(pop.toJSON());

    const { repeats: _r, ...rest } = json;
    const v1 = { ...rest, version: 1, params: Object.fromEntries(Object.entries(json.params).filter(([k]) => !NEW_PARAM_KEYS.includes(k as never))) };
    const old = Population.fromJSON(v1 as unknown as PopulationJson);
    expect(old.repeats().every((r) => r === null)).toBe(true);
    for (const k of NEW_PARAM_KEYS) expect(old.toJSON().params[k]).toEqual(DEFAULT_NEAT_PARAMS[k]);
    expect(() => old.tell(xor(old.ask()))).not.toThrow();

    // Parameters saved before the new keys existed (a trainer checkpoint's config, a stored browser run) stay valid,
    // and a population made from them gets the defaults.
    const oldParams = v1.params as unknown;
    expect(validateNeatParams(oldParams)).toEqual({ ok: true, errors: [] });
    expect(validateNeatParams({ ...(oldParams as object), championMinSpeciesSize: -1 }).errors).toEqual(['championMinSpeciesSize: -1 out of range [0, 1000000000]']);
    const fresh = Population.create(oldParams as typeof params, new Rng(1)).toJSON().params;
    for (const k of NEW_PARAM_KEYS) expect(fresh[k]).toEqual(DEFAULT_NEAT_PARAMS[k]);

    // The first version-2 checkpoints wrote told repeats without `index` (runs started mid-development): re-evaluated.
    const early = { ...json, repeats: json.repeats.map((r) => (r?.kind === 'told' ? { kind: 'told', genomeId: 1, generation: 2, fitness: r.fitness, times: 1 } : r)) };
    const loaded = Population.fromJSON(early as PopulationJson);
    expect(loaded.repeats().filter((r) => r?.kind === 'told')).toEqual([]);
    expect(loaded.repeats().filter((r) => r?.kind === 'sibling')).toEqual(pop.repeats().filter((r) => r?.kind === 'sibling'));

    const bad = { ...json, repeats: json.repeats.map((r, i) => (i === 5 ? { kind: 'sibling', index: 9 } : r)) };
    expect(() => Population.fromJSON(bad as PopulationJson)).toThrow(/repeats\[5\]/);
  });
});

describe('the signed-sigmoid XOR fixture still works with repeats', () => {
  it('a CompiledCppn ignores disabled links', () => {
    const g = genome([node(1, 'input'), node(2, 'bias'), node(3, 'output')], [link(1, 1, 3, 2), { ...link(2, 2, 3, 5), enabled: false }]);
    const out = [0];
    new CompiledCppn(g).query([0.5, 1], out);
    const plain = [0];
    new CompiledCppn(genome(g.nodes, [link(1, 1, 3, 2)])).query([0.5, 1], plain);
    expect(out[0]).toBe(plain[0]);
    expect(evaluateSignedXor(g).fitness).toBeGreaterThanOrEqual(0);
  });
});

import { describe, expect, it } from 'vitest';
import { Rng } from '../../../src/core/rng.js';
import { CompiledCppn } from '../../../src/evolve/genome/cppn.js';
import type { CppnGenome } from '../../../src/evolve/genome/genome-types.js';
import {
  DEFAULT_NEAT_PARAMS, InnovationDb, WALKING_PRESET, cloneGenome, compatibilityDistance, crossover, genomeProblems,
  hasDeadEnds, makeNeatParams, mutateAddLink, mutateAddNeuron, mutateGenome, mutateRemoveSimpleNeuron, randomizeWeights,
  seedGenome,
} from '../../../src/evolve/neat/index.js';
import { genome, link, node } from './helpers.js';

describe('seed genome', () => {
  it('is MultiNEAT Genome(0, 7, 0, 2, ...): 6 inputs, bias 7, outputs 8-9, 14 links', () => {
    const g = seedGenome(WALKING_PRESET);
    expect(g.nodes.map((n) => [n.id, n.kind])).toEqual([
      [1, 'input'], [2, 'input'], [3, 'input'], [4, 'input'], [5, 'input'], [6, 'input'], [7, 'bias'], [8, 'output'], [9, 'output']]);
    for (const o of g.nodes.slice(7)) expect(o).toMatchObject({ activation: 'signed_sine', slope: 3.5, shift: 0, splitY: 1 });
    expect(g.connections.map((c) => [c.innovation, c.from, c.to])).toEqual(
      [1, 2, 3, 4, 5, 6, 7].map((i) => [i, i, 8]).concat([1, 2, 3, 4, 5, 6, 7].map((i) => [i + 7, i, 9])));
    const rng = new Rng(1);
    randomizeWeights(g, WALKING_PRESET.maxWeight, rng);
    expect(g.connections.every((c) => Math.abs(c.weight) <= 3 && c.weight !== 0)).toBe(true);
    expect(genomeProblems(g)).toEqual([]);
  });
});

// Two hand-built genomes: A links 1,2,4; B links 1,3,5,6.
const A = genome(
  [node(1, 'input'), node(2, 'input'), node(3, 'bias'), node(4, 'output', 'signed_sigmoid', 3.5), node(5, 'hidden', 'tanh', 1)],
  [link(1, 1, 4, 1.0), link(2, 2, 5, 0.5), link(4, 5, 4, -1)],
);
const B = genome(
  [node(1, 'input'), node(2, 'input'), node(3, 'bias'), node(4, 'output', 'signed_sigmoid', 2.5), node(5, 'hidden', 'signed_gauss', 2),
    node(6, 'hidden')],
  [link(1, 1, 4, 0.0), link(3, 3, 4, 2), link(5, 2, 6, 1), link(6, 6, 4, 0.5)],
);

describe('compatibility distance', () => {
  it('matches the hand computation', () => {
    // Walk: 1 matches (|1-0| = 1); 2, 3, 4 disjoint; 5, 6 excess (past the end of A).
    // Neurons (non-input, in A and B): 4 same activation, 5 differs -> 1/2.
    // 1*E + 1*D + 1*mean|dw| + 1*actFn = 2 + 3 + 1 + 0.5
    const p = DEFAULT_NEAT_PARAMS;
    expect(compatibilityDistance(A, B, p)).toBeCloseTo(6.5, 12);
    expect(compatibilityDistance(B, A, p)).toBeCloseTo(6.5, 12);
    const q = makeNeatParams({ excessCoeff: 2, disjointCoeff: 0.5, weightDiffCoeff: 0.4, activationFunctionDiffCoeff: 0, activationADiffCoeff: 0.5 });
    // 2*2 + 0.5*3 + 0.4*1 + 0.5*mean(|3.5-2.5|, |1-2|) = 4 + 1.5 + 0.4 + 0.5
    expect(compatibilityDistance(A, B, q)).toBeCloseTo(6.4, 12);
    expect(compatibilityDistance(A, A, p)).toBe(0);
  });
});

describe('crossover', () => {
  const mum = { genome: A, fitness: 2 };
  const dad = { genome: B, fitness: 1 };
  const innovs = (g: CppnGenome) => g.connections.map((c) => c.innovation);

  it('aligns by innovation: matching genes from either parent, disjoint/excess from the fitter', () => {
    const seen = new Set<number>();
    for (let s = 0; s < 40; s++) {
      const baby = crossover(mum, dad, { average: false, interspecies: false }, new Rng(s));
      expect(innovs(baby)).toEqual([1, 2, 4]);
      expect(baby.nodes.map((n) => n.id)).toEqual([1, 2, 3, 4, 5]);
      expect(genomeProblems(baby)).toEqual([]);
      seen.add(baby.connections[0].weight);
      expect(baby.connections.slice(1)).toEqual(A.connections.slice(1));
    }
    expect([...seen].sort()).toEqual([0, 1]); // both parents' copies of gene 1 occur
  });

  it('averages matching weights; the fitter dad contributes his disjoint and excess genes', () => {
    const baby = crossover({ ...mum, fitness: 0 }, dad, { average: true, interspecies: false }, new Rng(3));
    expect(innovs(baby)).toEqual([1, 3, 5, 6]);
    expect(baby.connections[0].weight).toBe(0.5);
    expect(baby.nodes.map((n) => n.id)).toEqual([1, 2, 3, 4, 6]);
  });

  it('equal fitness: the smaller genome counts as fitter; interspecies keeps all genes', () => {
    expect(innovs(crossover({ ...mum, fitness: 1 }, dad, { average: false, interspecies: false }, new Rng(1)))).toEqual([1, 2, 4]);
    const all = crossover(mum, dad, { average: false, interspecies: true }, new Rng(1));
    expect(innovs(all)).toEqual([1, 2, 3, 4, 5, 6]);
    expect(all.nodes.map((n) => n.id)).toEqual([1, 2, 3, 4, 5, 6]);
  });
});

describe('mutations', () => {
  const p = WALKING_PRESET;

  it('the same split in one generation gets the same node id and innovations; a flush gives new ones', () => {
    const seed = seedGenome(p);
    const db = InnovationDb.forSeed(seed);
    const a = cloneGenome(seed);
    const b = cloneGenome(seed);
    expect(mutateAddNeuron(a, p, db, new Rng(42))).toBe(true);
    expect(mutateAddNeuron(b, p, db, new Rng(42))).toBe(true); // same rng draws -> same link split
    expect(b).toEqual(a);
    const hidden = a.nodes.find((n) => n.kind === 'hidden')!;
    expect(hidden.id).toBe(10);
    expect(a.connections.filter((c) => c.from === hidden.id || c.to === hidden.id).map((c) => c.innovation)).toEqual([15, 16]);
    db.flush();
    const c = cloneGenome(seed);
    mutateAddNeuron(c, p, db, new Rng(42));
    expect(c.nodes.find((n) => n.kind === 'hidden')!.id).toBe(11);
    expect(db.linkInnovation(1, 8)).toBe(19); // after the flush even an old pair is a new innovation
  });

  it('a genome splitting a link it already split gets a second node', () => {
    const db = InnovationDb.forSeed(A);
    const g = genome([node(1, 'input'), node(2, 'bias'), node(3, 'output')], [link(1, 1, 3, 1)]);
    const has = (id: number): boolean => g.nodes.some((n) => n.id === id);
    const split = (m: { nodeId: number; inInnovation: number; outInnovation: number }): void => {
      g.nodes.push(node(m.nodeId, 'hidden'));
      g.connections.push(link(m.inInnovation, 1, m.nodeId, 1), link(m.outInnovation, m.nodeId, 3, 1));
      g.nodes.sort((a, b) => a.id - b.id);
      g.connections.sort((a, b) => a.innovation - b.innovation);
    };
    // First split of 1->3: g gets the generation's node for it; the direct link 1->3 stays (as if re-added).
    const first = db.splitLink(1, 3, has);
    split(first);
    expect(genomeProblems(g)).toEqual([]);
    // Splitting 1->3 again: g already has that node, so it must get a second one with its own two links,
    // or g would hold the node and the links 1->h, h->3 twice.
    const again = db.splitLink(1, 3, has);
    expect(again.nodeId).not.toBe(first.nodeId);
    expect([again.inInnovation, again.outInnovation]).not.toContain(first.inInnovation);
    expect([again.inInnovation, again.outInnovation]).not.toContain(first.outInnovation);
    split(again);
    expect(genomeProblems(g)).toEqual([]);
    expect(g.nodes.filter((n) => n.kind === 'hidden').map((n) => n.id)).toEqual([first.nodeId, again.nodeId]);
    // The split a genome without either node would make is still the first one, and a second
    // genome splitting twice gets the same second node (innovations shared within the generation).
    expect(db.splitLink(1, 3, () => false)).toEqual(first);
    expect(db.splitLink(1, 3, (id) => id === first.nodeId)).toEqual(again);
    // Reusing the first marking for g would have been caught:
    const dup = genome(g.nodes.map((n) => ({ ...n })), g.connections.map((c) => ({ ...c })));
    dup.nodes.push(node(first.nodeId, 'hidden'));
    dup.nodes.sort((a, b) => a.id - b.id);
    expect(genomeProblems(dup)).toContain(`duplicate node id ${first.nodeId}`);
    expect(InnovationDb.fromJSON(JSON.parse(JSON.stringify(db))).toJSON()).toEqual(db.toJSON());
  });

  it('add-link reuses the generation\'s innovation; remove-simple-neuron bypasses the neuron', () => {
    const db = InnovationDb.forSeed(seedGenome(p));
    const g1 = cloneGenome(seedGenome(p));
    mutateAddNeuron(g1, p, db, new Rng(1));
    const g2 = cloneGenome(g1);
    const noRecurrence = makeNeatParams({ recurrentProb: 0 }, p);
    expect(mutateAddLink(g1, noRecurrence, db, new Rng(9))).toBe(true);
    expect(mutateAddLink(g2, noRecurrence, db, new Rng(9))).toBe(true);
    expect(g2.connections).toEqual(g1.connections);
    expect(g1.nodes.length).toBe(10);
    const g3 = cloneGenome(seedGenome(p));
    mutateAddNeuron(g3, p, db, new Rng(1));
    expect(mutateRemoveSimpleNeuron(g3, db, new Rng(0))).toBe(true);
    expect(g3.nodes.length).toBe(9);
    expect(genomeProblems(g3)).toEqual([]);
  });

  it('random mutation and crossover keep every genome valid', () => {
    const rng = new Rng(2024);
    const seed = seedGenome(p);
    const db = InnovationDb.forSeed(seed);
    let pool: CppnGenome[] = Array.from({ length: 12 }, () => { const g = cloneGenome(seed); randomizeWeights(g, 3, rng); return g; });
    for (let round = 0; round < 60; round++) {
      pool = pool.map((g, i) => {
        const child = rng.chance(0.3)
          ? crossover({ genome: g, fitness: rng.next() }, { genome: pool[(i + 1) % pool.length], fitness: rng.next() },
            { average: rng.chance(0.5), interspecies: rng.chance(0.2) }, rng)
          : cloneGenome(g);
        mutateGenome(child, p, db, rng);
        return child;
      });
      if (round % 10 === 9) db.flush();
      for (const g of pool) {
        expect(genomeProblems(g)).toEqual([]);
        expect(g.nodes.filter((n) => n.kind === 'input' || n.kind === 'bias').length).toBe(7);
        expect(g.nodes.filter((n) => n.kind === 'output').length).toBe(2);
        const out = [0, 0];
        new CompiledCppn(g).query([0.1, -0.2, 0.3, -0.4, 0.5, -0.6, 1], out);
        expect(out.every(Number.isFinite)).toBe(true);
      }
    }
    const hidden = pool.reduce((n, g) => n + g.nodes.filter((x) => x.kind === 'hidden').length, 0);
    expect(hidden).toBeGreaterThan(0);
  });

  it('hasDeadEnds flags hidden neurons without input or output', () => {
    const g = genome([node(1, 'input'), node(2, 'bias'), node(3, 'output'), node(4, 'hidden')],
      [link(1, 1, 3, 1), link(2, 1, 4, 1)]);
    expect(hasDeadEnds(g)).toBe(true);
    g.connections.push(link(3, 4, 3, 1));
    expect(hasDeadEnds(g)).toBe(false);
  });
});

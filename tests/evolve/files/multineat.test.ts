import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { decode, type DecodeStats } from '../../../src/evolve/hyperneat/decoder.js';
import { CompiledCppn } from '../../../src/evolve/genome/cppn.js';
import { referenceTick } from '../hyperneat/reference-network.js';
import { MultiNeatParseError, parseMultiNeatGenome, parseMultiNeatSubstrate } from '../../../src/evolve/files/multineat.js';
import { readOriginal as read } from '../../fixtures/original.js';
import { multiNeatDecode, ulpDistance } from '../../fixtures/multineat-dump.js';

function champion(name: 'Walking' | 'Standing') {
  const { id, genome } = parseMultiNeatGenome(read(`${name}Champion.genome`));
  const substrate = parseMultiNeatSubstrate(read(`${name}Champion.substrate`));
  const stats: DecodeStats = { queries: 0, links: 0, minMargin: 0 };
  const net = decode(genome, substrate, stats);
  return { id, genome, substrate, stats, net };
}

describe('MultiNEAT import of the original champions', () => {
  it('walking champion: 17 neurons, 26 links, 9,646 substrate links', () => {
    const w = champion('Walking');
    expect(w.id).toBe(42616);
    expect(w.genome.nodes.length).toBe(17);
    expect(w.genome.connections.length).toBe(26);
    expect(w.genome.nodes.find((n) => n.id === 8)).toMatchObject({ kind: 'output', activation: 'signed_sine', slope: 3.5 });
    expect(w.genome.nodes.find((n) => n.id === 1)).toMatchObject({ kind: 'input', activation: 'linear' });
    expect(w.substrate).toMatchObject({ maxWeight: 2, hiddenActivation: 'signed_sigmoid', outputActivation: 'signed_sigmoid', passesPerTick: 8 });
    expect(Object.values(w.substrate.links).every(Boolean)).toBe(true);
    expect(w.stats.queries).toBe(18816);
    expect(w.net.linkCount).toBe(9646);
    // No query comes near the cut-off: a semantic slip (passes, input order, bias) would show here.
    expect(w.stats.minMargin).toBeGreaterThan(0.002);
  });

  it("the decoded walker's tick is MultiNEAT's Activate() loop to the bit", () => {
    const w = champion('Walking');
    const out = new Float64Array(56);
    for (const phase of [0, 1, 2]) {
      const inputs = Array.from({ length: 56 }, (_, i) => Math.sin(i * 1.3 + phase) * (i < 8 ? 2 : 1));
      w.net.tick(inputs, out);
      expect(Array.from(out)).toEqual(referenceTick(w.net.links(), 'signed_sigmoid', 'signed_sigmoid', 8, inputs));
    }
  });

  it('the walker needs all 8 passes: 7 or 9 passes per query decode to other networks', () => {
    const w = champion('Walking');
    for (const passes of [7, 9]) {
      expect(decode(new CompiledCppn(w.genome, passes), w.substrate).links()).not.toEqual(w.net.links());
    }
  });

  it('standing champion: drives only the tarsus joints', () => {
    const s = champion('Standing');
    expect(s.id).toBe(40633);
    expect(s.genome.nodes.length).toBe(11);
    expect(s.genome.connections.length).toBe(14);
    expect(s.substrate).toMatchObject({ maxWeight: 4, hiddenActivation: 'tanh', outputActivation: 'tanh' });
    expect(s.stats.minMargin).toBeGreaterThan(0.002);
    const driven = new Set(s.net.links().filter(([, t]) => t >= 56 && t < 112).map(([, t]) => t - 56));
    const joints = [...driven].filter((slot) => slot >= 16).sort((a, b) => a - b);
    expect(joints).toEqual([32, 33, 34, 35, 36, 37, 38, 39]);
    const out = new Float64Array(56);
    s.net.tick(Array.from({ length: 56 }, (_, i) => Math.cos(i)), out);
    for (let slot = 16; slot < 56; slot++) if (slot < 32 || slot > 39) expect(out[slot]).toBe(0);
  });
});

describe('MultiNEAT parsing errors', () => {
  const genome = read('WalkingChampion.genome');
  const expectError = (text: string, pattern: RegExp, parse = parseMultiNeatGenome as (t: string) => unknown) => {
    try {
      parse(text);
    } catch (e) {
      expect(e).toBeInstanceOf(MultiNeatParseError);
      expect((e as Error).message).toMatch(pattern);
      return;
    }
    throw new Error('expected a parse error');
  };

  it('names the line and the problem', () => {
    expectError(genome.replace('Neuron 3 1', 'Neuron 3 7'), /^line 4: neuron type "7"/);
    expectError(genome.replace('-1.35367774', 'abc'), /^line 19: weight "abc" is not a number/);
    expectError(genome.replace('Link 2 8 2 0', 'Link 2 99 2 0'), /^line 19: link 2 -> 99 names a neuron not declared/);
    expectError(genome.replace('Neuron 12 3 0.50000000 2', 'Neuron 12 3 0.50000000 14'), /^line 11: activation 14/);
    expectError(genome.replace('Neuron 2 1', 'Neuron 1 1'), /^line 3: duplicate neuron id 1/);
    expectError(genome.split('\n').slice(0, 20).join('\n'), /missing GenomeEnd/);
    expectError(genome.replace('Link 3 8 3 0 0.12525023', 'Link 3 8 3 0'), /^line 20: Link needs 5 fields/);
    expectError('hello', /^line 1: expected GenomeStart/);
  });

  it('rejects substrates Arachne cannot reproduce', () => {
    const sub = read('WalkingChampion.substrate');
    const parse = parseMultiNeatSubstrate as (t: string) => unknown;
    expectError(sub.replace('m_leaky 0', 'm_leaky 1'), /^line 4: m_leaky 1 is not supported/, parse);
    expectError(sub.replace('[-0.710000,1.000000,-1.000000]', '[-0.700000,1.000000,-1.000000]'), /^line 1: m_input_coords\[1\]/, parse);
    expectError(sub.replace('m_max_weight_and_bias 2.000000\n', ''), /missing substrate key m_max_weight_and_bias/, parse);
    expectError(sub + 'm_bogus 1\n', /unknown substrate key m_bogus/, parse);
  });
});

describe('agreement with MultiNEAT itself (fixture from PyPI multineat 0.12, run with 8 passes)', () => {
  const fixture = JSON.parse(readFileSync(new URL('../fixtures/multineat-0.12-champions.json', import.meta.url), 'utf8'));
  for (const [name, key] of [['Walking', 'walker'], ['Standing', 'stander']] as const) {
    it(`${key}: the same links in the same order, the same weights and outputs`, () => {
      const want = fixture[key];
      const links = champion(name).net.links();
      expect(links.length).toBe(want.links);
      let h = 0x811c9dc5;
      for (const [s, t] of links) for (const v of [s, t]) { h ^= v; h = Math.imul(h, 0x01000193) >>> 0; }
      expect(h).toBe(want.pairHash);
      expect(links.reduce((a, l) => a + l[2], 0)).toBeCloseTo(want.weightSum, 9);
      expect(links.reduce((a, l) => a + Math.abs(l[2]), 0)).toBeCloseTo(want.absWeightSum, 9);
      expect(links.slice(0, 3).map((l) => l.slice(0, 2))).toEqual(want.first.map((l: number[]) => l.slice(0, 2)));
      want.first.forEach((l: number[], k: number) => expect(links[k][2]).toBeCloseTo(l[2], 14));
      const out = new Float64Array(56);
      champion(name).net.tick(Array.from({ length: 56 }, (_, i) => (i % 7) / 7 - 0.4), out);
      want.outputs.forEach((o: number, k: number) => expect(out[k]).toBeCloseTo(o, 12));
    });
  }
});

describe('agreement with MultiNEAT itself, weight by weight (every link of PyPI multineat 0.12, 8 passes)', () => {
  it('ulpDistance counts representable doubles', () => {
    expect(ulpDistance(1, 1)).toBe(0);
    expect(ulpDistance(1, 1 + Number.EPSILON)).toBe(1);
    expect(ulpDistance(1, 1 - Number.EPSILON / 2)).toBe(1);
    expect(ulpDistance(0, -0)).toBe(0);
    expect(ulpDistance(Number.MIN_VALUE, -Number.MIN_VALUE)).toBe(2);
    expect(ulpDistance(0.1 + 0.2, 0.3)).toBe(1);
  });

  for (const [name, key, links] of [['Walking', 'walker', 9646], ['Standing', 'stander', 2088]] as const) {
    it(`${key}: the same ${links} links in the same order, every weight within 1 ulp of MultiNEAT's`, () => {
      const want = multiNeatDecode(key);
      const { net } = champion(name);
      const got = net.links();
      expect(want.links.length).toBe(links);
      expect(got.map((l) => [l[0], l[1]])).toEqual(want.links.map((l) => [l[0], l[1]]));
      const ulps = got.map((l, k) => ulpDistance(l[2], want.links[k][2]));
      expect(Math.max(...ulps)).toBeLessThanOrEqual(1);
      // Most are bit-identical (measured: 9,254 of 9,646 and 2,034 of 2,088 with det-math's portable rule; 9,275 and
      // 2,024 with Node's Math); a sum order slip would show many more off.
      expect(ulps.filter((u) => u === 0).length).toBeGreaterThan(0.9 * links);
      // One tick on MultiNEAT's own inputs: outputs agree to 5e-13 (measured 0 and 1.5e-13 with the portable
      // math, 0 and 4e-14 with Node's: the 1-ulp weight differences carried through 8 passes).
      const out = new Float64Array(56);
      net.tick(want.inputs, out);
      want.outputs.forEach((o, k) => expect(Math.abs(out[k] - o)).toBeLessThan(5e-13));
    });
  }
});

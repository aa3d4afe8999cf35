import { describe, expect, it } from 'vitest';
import { decode, isCandidate, type DecodeStats } from '../../../src/evolve/hyperneat/decoder.js';
import type { CppnGenome, NodeGene } from '../../../src/evolve/genome/genome-types.js';
import { ALL_LINKS, candidateLinkCount, neuronCoords, walkSubstrate } from '../../../src/evolve/hyperneat/substrate.js';

const node = (id: number, kind: NodeGene['kind']): NodeGene => ({ id, kind, activation: 'linear', slope: 1, shift: 0, splitY: 0 });
const conn = (innovation: number, from: number, to: number, weight: number) => ({ innovation, from, to, weight, enabled: true, recurrent: false });

/** link = x1 - x2 (source x > target x), weight = 0.5 z2 + 0.25 y1 + 0.125 bias. */
function handBuilt(): CppnGenome {
  const nodes = [1, 2, 3, 4, 5, 6].map((i) => node(i, 'input'));
  nodes.push(node(7, 'bias'), node(8, 'output'), node(9, 'output'));
  return {
    nodes,
    connections: [conn(1, 1, 8, 1), conn(2, 4, 8, -1), conn(3, 6, 9, 0.5), conn(4, 2, 9, 0.25), conn(5, 7, 9, 0.125)],
  };
}

describe('decode (MultiNEAT BuildHyperNEATPhenotype)', () => {
  it('expresses exactly the hand-computed links and weights, in MultiNEAT order', () => {
    const settings = walkSubstrate();
    const stats: DecodeStats = { queries: 0, links: 0, minMargin: 0 };
    const net = decode(handBuilt(), settings, stats);
    const c = neuronCoords();
    const want: [number, number, number][] = [];
    for (let i = 56; i < 168; i++) {
      for (let j = 0; j < 168; j++) {
        if (c[j * 3] - c[i * 3] > 0) want.push([j, i, (0.5 * c[i * 3 + 2] + 0.25 * c[j * 3 + 1] + 0.125) * 2]);
      }
    }
    // 14 target rows x 8 columns; a column ranked r by x has 7 - r columns to its right, in 21 source rows.
    expect(want.length).toBe(14 * 21 * 28);
    const got = net.links();
    expect(got.length).toBe(want.length);
    got.forEach((l, k) => {
      expect(l[0]).toBe(want[k][0]);
      expect(l[1]).toBe(want[k][1]);
      expect(l[2]).toBeCloseTo(want[k][2], 14);
    });
    expect(stats.queries).toBe(18816);
    // Same-column pairs give out0 = 0 exactly: no link (strict > 0), and a margin of 0.
    expect(stats.minMargin).toBe(0);
  });

  it('queries what the flags allow (loops are their own flags)', () => {
    const always: CppnGenome = handBuilt();
    always.connections = [conn(1, 7, 8, 1), conn(2, 7, 9, 0.5)];
    const count = (links: typeof ALL_LINKS) => decode(always, { ...walkSubstrate(), links }).linkCount;
    expect(count(ALL_LINKS)).toBe(18816);
    expect(candidateLinkCount(ALL_LINKS)).toBe(18816);
    const noLoops = { ...ALL_LINKS, loopedHidden: false, loopedOutput: false };
    expect(count(noLoops)).toBe(18816 - 112);
    const feedForward = { ...ALL_LINKS, hiddenHidden: false, outputHidden: false, outputOutput: false, loopedHidden: false, loopedOutput: false };
    expect(count(feedForward)).toBe(3 * 56 * 56);
    expect(candidateLinkCount(feedForward)).toBe(3 * 56 * 56);
    expect(isCandidate(ALL_LINKS, 60, 3)).toBe(false);
    expect(isCandidate({ ...ALL_LINKS, hiddenHidden: false }, 120, 120)).toBe(true);
    expect(isCandidate({ ...ALL_LINKS, loopedHidden: false }, 120, 120)).toBe(false);
  });

  it('rejects a CPPN without the 7 inputs and 2 outputs', () => {
    const g = handBuilt();
    g.nodes = g.nodes.filter((n) => n.id !== 9);
    g.connections = g.connections.filter((c) => c.to !== 9);
    expect(() => decode(g, walkSubstrate())).toThrow(/2 outputs/);
  });
});

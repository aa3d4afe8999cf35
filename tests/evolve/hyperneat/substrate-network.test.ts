import { describe, expect, it } from 'vitest';
import { SubstrateNetwork, type Link } from '../../../src/evolve/hyperneat/substrate-network.js';
import { Rng } from '../../../src/core/rng.js';
import { referenceTick as reference } from './reference-network.js';

/** Random links in decoder order (target-major, ascending source), each pair kept with probability p. */
function randomLinks(rng: Rng, p: number): Link[] {
  const links: Link[] = [];
  for (let t = 56; t < 168; t++) for (let s = 0; s < 168; s++) if (rng.chance(p)) links.push([s, t, rng.uniform(-2, 2)]);
  return links;
}

describe('SubstrateNetwork', () => {
  it('matches a hand computation', () => {
    // in0 -> out56 (w 1), out56 -> out56 (w 0.5), out56 -> hid112 (w 2), hid112 -> out57 (w -1)
    const net = SubstrateNetwork.fromLinks([[0, 56, 1], [56, 56, 0.5], [56, 112, 2], [112, 57, -1]],
      { hiddenActivation: 'tanh', outputActivation: 'tanh', passes: 3 });
    const inputs = new Array(56).fill(0);
    inputs[0] = 0.8;
    const out = new Float64Array(56);
    net.tick(inputs, out);
    const o1 = Math.tanh(0.8); // pass 1; hid = tanh(0) = 0, out57 = 0
    const h2 = Math.tanh(2 * o1);
    const o2 = Math.tanh(0.8 + 0.5 * o1); // pass 2; out57 = tanh(-0) = 0
    const o3 = Math.tanh(0.8 + 0.5 * o2);
    const q3 = Math.tanh(-h2);
    expect(out[0]).toBe(o3);
    expect(out[1]).toBe(q3);
    expect(Array.from(out.slice(2)).every((v) => v === 0)).toBe(true);
  });

  it('flushes every tick: the same inputs give the same outputs', () => {
    const net = SubstrateNetwork.fromLinks(randomLinks(new Rng(3), 0.5), { hiddenActivation: 'signed_sigmoid', outputActivation: 'signed_sigmoid' });
    const a = new Float64Array(56);
    const b = new Float64Array(56);
    const x = Array.from({ length: 56 }, (_, i) => Math.sin(i));
    net.tick(x, a);
    net.tick(x.map((v) => -v), b);
    net.tick(x, b);
    expect(Array.from(b)).toEqual(Array.from(a));
  });

  for (const [density, dense] of [[0.5, true], [0.1, false]] as const) {
    for (const act of ['signed_sigmoid', 'tanh', 'linear'] as const) {
      it(`equals MultiNEAT's Activate() bit for bit (${act}, density ${density})`, () => {
        const rng = new Rng(density * 100 + act.length);
        const links = randomLinks(rng, density);
        const net = SubstrateNetwork.fromLinks(links, { hiddenActivation: act, outputActivation: act, passes: 8 });
        expect(net.layout.recurrentDense).toBe(dense && act !== 'linear');
        expect(net.linkCount).toBe(links.length);
        expect(net.links()).toEqual(links);
        const inputs = Array.from({ length: 56 }, () => rng.uniform(-1, 1));
        const out = new Float64Array(56);
        net.tick(inputs, out);
        const want = reference(links, act, act, 8, inputs);
        for (let o = 0; o < 56; o++) expect(out[o] === want[o] || (out[o] === 0 && want[o] === 0)).toBe(true);
      });
    }
  }

  it('runs exactly `passes` passes: a chain longer than that never reaches the output', () => {
    const chain: Link[] = [[0, 112, 1], [112, 113, 1], [113, 114, 1], [114, 56, 1]]; // 4 hops
    const inputs = new Array(56).fill(0);
    inputs[0] = 1;
    const out = new Float64Array(56);
    SubstrateNetwork.fromLinks(chain, { hiddenActivation: 'linear', outputActivation: 'linear', passes: 3 }).tick(inputs, out);
    expect(out[0]).toBe(0);
    SubstrateNetwork.fromLinks(chain, { hiddenActivation: 'linear', outputActivation: 'linear', passes: 4 }).tick(inputs, out);
    expect(out[0]).toBe(1);
  });

  it('rejects links into inputs, unknown neurons and non-finite weights', () => {
    const opts = { hiddenActivation: 'tanh', outputActivation: 'tanh' } as const;
    expect(() => SubstrateNetwork.fromLinks([[56, 3, 1]], opts)).toThrow(/not a hidden or output/);
    expect(() => SubstrateNetwork.fromLinks([[168, 60, 1]], opts)).toThrow(/not a neuron/);
    expect(() => SubstrateNetwork.fromLinks([[1, 60, NaN]], opts)).toThrow(/not finite/);
  });
});

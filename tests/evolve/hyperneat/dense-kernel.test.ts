/**
 * The wasm SIMD kernel for dense blocks (src/evolve/dense-kernel.ts): a network that runs it ticks
 * to exactly the bits of the same network on the JS loops, for the shipped dense controllers and
 * random dense networks of every bounded activation, including while the arena grows under
 * networks already made (their views are re-made).
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { SubstrateNetwork, type Link } from '../../../src/evolve/hyperneat/substrate-network.js';
import { decode } from '../../../src/evolve/hyperneat/decoder.js';
import { parseGenomeFile } from '../../../src/evolve/files/genome-file.js';
import { kernelArena } from '../../../src/evolve/hyperneat/dense-kernel.js';
import { Rng } from '../../../src/core/rng.js';
import type { ActivationName } from '../../../src/evolve/genome/genome-types.js';

/** Ticks both networks on the same varying inputs; true if every output is the same float, sign of zero included. */
function sameBits(a: SubstrateNetwork, b: SubstrateNetwork, ticks: number, seed: number): boolean {
  const rng = new Rng(seed);
  const inputs = new Float64Array(56);
  const oa = new Float64Array(56);
  const ob = new Float64Array(56);
  for (let i = 0; i < ticks; i++) {
    for (let k = 0; k < 56; k++) inputs[k] = rng.uniform(-1.5, 1.5);
    a.tick(inputs, oa);
    b.tick(inputs, ob);
    for (let k = 0; k < 56; k++) if (!Object.is(oa[k], ob[k])) return false;
  }
  return true;
}

const jsTwin = (net: SubstrateNetwork): SubstrateNetwork =>
  new SubstrateNetwork(net.linkArrays(), { hiddenActivation: net.hiddenActivation, outputActivation: net.outputActivation, passes: net.passes, kernel: false });

describe('dense kernel', () => {
  it('is available in Node 20 (wasm SIMD)', () => {
    expect(kernelArena()).not.toBeNull();
  });

  for (const name of ['arachne-walker-rhythm', 'original-walker', 'arachne-turn-left-rhythm']) {
    it(`gives ${name}'s decoded network the JS loops' bits`, () => {
      const file = parseGenomeFile(readFileSync(`public/genomes/${name}.json`, 'utf8'));
      const net = decode(file.cppn.genome, file.substrate);
      expect(net.layout).toEqual({ inputDense: true, recurrentDense: true, kernel: true });
      expect(jsTwin(net).layout.kernel).toBe(false);
      expect(sameBits(net, jsTwin(net), 300, 1)).toBe(true);
    });
  }

  const bounded: ActivationName[] = ['signed_sigmoid', 'tanh', 'signed_gauss', 'signed_sine', 'unsigned_sigmoid', 'tanh_cubic', 'signed_step'];
  it('gives random dense networks of every bounded activation the JS loops\' bits, one dense block or both', () => {
    const rng = new Rng(17);
    for (const act of bounded) {
      for (const [pIn, pRec] of [[0.6, 0.6], [0.6, 0.05], [0.05, 0.6]]) {
        const links: Link[] = [];
        for (let t = 56; t < 168; t++) for (let s = 0; s < 168; s++) if (rng.chance(s < 56 ? pIn : pRec)) links.push([s, t, rng.uniform(-3, 3)]);
        const net = SubstrateNetwork.fromLinks(links, { hiddenActivation: act, outputActivation: 'signed_sigmoid', passes: 8 });
        expect(net.layout.kernel).toBe(true);
        expect(sameBits(net, jsTwin(net), 20, links.length)).toBe(true);
      }
    }
  });

  it('keeps earlier networks right while later ones grow the arena', () => {
    const rng = new Rng(5);
    const make = (): SubstrateNetwork => {
      const links: Link[] = [];
      for (let t = 56; t < 168; t++) for (let s = 0; s < 168; s++) if (rng.chance(0.5)) links.push([s, t, rng.uniform(-2, 2)]);
      return SubstrateNetwork.fromLinks(links, { hiddenActivation: 'signed_sigmoid', outputActivation: 'signed_sigmoid' });
    };
    const first = make();
    const twin = jsTwin(first);
    expect(sameBits(first, twin, 5, 1)).toBe(true);
    const before = kernelArena()!.memory.buffer.byteLength;
    const more = Array.from({ length: 40 }, make); // 40 slots of ~150 kB: the memory grows
    expect(kernelArena()!.memory.buffer.byteLength).toBeGreaterThan(before);
    expect(sameBits(first, twin, 5, 2)).toBe(true);
    expect(sameBits(more[39], jsTwin(more[39]), 5, 3)).toBe(true);
  });
});

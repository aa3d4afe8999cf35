import { describe, expect, it } from 'vitest';
import { ACTIVATIONS, activate, activateRange, ACTIVATION_CODE } from '../../../src/evolve/genome/activations.js';
import { CompiledCppn } from '../../../src/evolve/genome/cppn.js';
import type { ActivationName, CppnGenome, NodeGene } from '../../../src/evolve/genome/genome-types.js';

function node(id: number, kind: NodeGene['kind'], activation: ActivationName = 'linear', slope = 1): NodeGene {
  return { id, kind, activation, slope, shift: 0, splitY: 0 };
}

/**
 * Inputs 1..6, bias 7. Output 8 (linear) = 0.5 x1 + (end of a 9-hop chain of linear nodes that
 * starts at the bias). Output 9 = sin(2 (0.25 g + 0.1 x2)) where g is a signed-gauss node with no
 * incoming links, so g = signed_gauss(0) = +1 from the first pass on.
 */
function handBuilt(): CppnGenome {
  const nodes = [1, 2, 3, 4, 5, 6].map((i) => node(i, 'input'));
  nodes.push(node(7, 'bias'), node(8, 'output'), node(9, 'output', 'signed_sine', 2));
  for (let h = 10; h <= 17; h++) nodes.push(node(h, 'hidden'));
  nodes.push(node(18, 'hidden', 'signed_gauss', 1));
  const conn = (innovation: number, from: number, to: number, weight: number) => ({ innovation, from, to, weight, enabled: true, recurrent: false });
  const connections = [conn(1, 7, 10, 1)];
  for (let h = 10; h < 17; h++) connections.push(conn(h, h, h + 1, 1));
  connections.push(conn(20, 17, 8, 1), conn(21, 1, 8, 0.5), conn(22, 18, 9, 0.25), conn(23, 2, 9, 0.1));
  return { nodes, connections };
}

describe('CompiledCppn (MultiNEAT Flush + 8 synchronous passes)', () => {
  const x = [0.3, -0.6, -1, 0.42, 0.66, 1, 1];

  it('truncates a 9-hop path at 8 passes', () => {
    const out = new Float64Array(2);
    new CompiledCppn(handBuilt()).query(x, out);
    // The bias signal is still one hop short of output 8.
    expect(out[0]).toBe(0.5 * 0.3);
    new CompiledCppn(handBuilt(), 9).query(x, out);
    expect(out[0]).toBe(0.5 * 0.3 + 1);
  });

  it('uses signed_gauss(0) = +1 for a node without inputs', () => {
    const out = new Float64Array(2);
    new CompiledCppn(handBuilt()).query(x, out);
    expect(out[1]).toBeCloseTo(Math.sin(2 * (0.25 * 1 + 0.1 * -0.6)), 15);
    expect(ACTIVATIONS.signed_gauss(0, 4.9, 0)).toBe(1);
  });

  it('flushes between queries (no state carried over)', () => {
    const cppn = new CompiledCppn(handBuilt());
    const a = new Float64Array(2);
    const b = new Float64Array(2);
    cppn.query(x, a);
    cppn.query([9, 9, 9, 9, 9, 9, 1], b);
    cppn.query(x, b);
    expect(Array.from(b)).toEqual(Array.from(a));
  });

  it('activation table and switch agree, with MultiNEAT formulas', () => {
    for (const [name, fn] of Object.entries(ACTIVATIONS)) {
      for (const v of [-1.7, -0.3, 0, 0.2, 2.5]) {
        expect(activate(ACTIVATION_CODE[name as ActivationName], v, 2.5, 0)).toBe(fn(v, 2.5, 0));
      }
    }
    expect(ACTIVATIONS.signed_sigmoid(0.4, 1, 0)).toBeCloseTo(2 / (1 + Math.exp(-0.4)) - 1, 15);
    expect(ACTIVATIONS.tanh_cubic(0.5, 2, 0)).toBeCloseTo(Math.tanh(2 * 0.125), 15);
    expect(ACTIVATIONS.signed_step(0, 1, 0)).toBe(-1);
  });

  it('activateRange gives the bits of activate for every activation', () => {
    const xs = Float64Array.from([-3, -1.7, -0.3, -0, 0, 0.2, 0.5, 2.5, 40]);
    const out = new Float64Array(xs.length - 2);
    for (const code of Object.values(ACTIVATION_CODE)) {
      activateRange(code, xs, 1, xs.length - 1, 1.9, 0.25, out);
      out.forEach((y, k) => expect(Object.is(y, activate(code, xs[k + 1], 1.9, 0.25))).toBe(true));
    }
  });

  it('a batch gives the same bits as single queries, and a settled CPPN stops early without changing them', () => {
    const g = handBuilt();
    // A loop that never settles (x -> -x), next to the feed-forward part.
    g.nodes.push({ id: 19, kind: 'hidden', activation: 'linear', slope: 1, shift: 0, splitY: 0 });
    g.connections.push({ innovation: 30, from: 7, to: 19, weight: 1, enabled: true, recurrent: false },
      { innovation: 31, from: 19, to: 19, weight: -1, enabled: true, recurrent: true },
      { innovation: 32, from: 19, to: 9, weight: 0.01, enabled: true, recurrent: false });
    for (const genome of [g, handBuilt()]) {
      const cppn = new CompiledCppn(genome);
      const n = 5;
      const inputs = new Float64Array(7 * n);
      for (let q = 0; q < n; q++) for (let i = 0; i < 7; i++) inputs[i * n + q] = i === 6 ? 1 : Math.sin(q * 7 + i);
      const out = new Float64Array(2 * n);
      cppn.queryBatch(inputs, n, out);
      for (let q = 0; q < n; q++) {
        const one = new Float64Array(2);
        cppn.query(Array.from({ length: 7 }, (_, i) => inputs[i * n + q]), one);
        expect(out[q]).toBe(one[0]);
        expect(out[n + q]).toBe(one[1]);
      }
    }
    // Feed-forward part only: 8 and 40 passes agree once it has settled (depth 9 < 40, 8 < 9: not settled).
    const ff = handBuilt();
    ff.connections = ff.connections.filter((c) => c.to !== 8 || c.from !== 17);
    const a = new Float64Array(2);
    const b = new Float64Array(2);
    new CompiledCppn(ff, 8).query(x, a);
    new CompiledCppn(ff, 40).query(x, b);
    expect(Array.from(a)).toEqual(Array.from(b));
  });
});

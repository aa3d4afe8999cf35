import { describe, expect, it } from 'vitest';
import { ACTIVATIONS, activate, ACTIVATION_CODE } from '../../src/evolve/activations.js';
import { CompiledCppn } from '../../src/evolve/cppn.js';
import type { ActivationName, CppnGenome, NodeGene } from '../../src/evolve/genome-types.js';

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
});

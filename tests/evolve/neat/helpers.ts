/** Shared fixtures for the NEAT tests: hand-built genomes and the XOR task. */
import { ACTIVATION_NAMES } from '../../../src/evolve/genome/activations.js';
import { CompiledCppn } from '../../../src/evolve/genome/cppn.js';
import type { ActivationName, ConnectionGene, CppnGenome, NodeGene } from '../../../src/evolve/genome/genome-types.js';
import { makeNeatParams, type NeatParams } from '../../../src/evolve/neat/index.js';

export function node(id: number, kind: NodeGene['kind'], activation: ActivationName = 'signed_sigmoid', slope = 1): NodeGene {
  return { id, kind, activation, slope, shift: 0, splitY: kind === 'input' || kind === 'bias' ? 0 : kind === 'output' ? 1 : 0.5 };
}

export function link(innovation: number, from: number, to: number, weight: number): ConnectionGene {
  return { innovation, from, to, weight, enabled: true, recurrent: false };
}

export function genome(nodes: NodeGene[], connections: ConnectionGene[]): CppnGenome {
  return { nodes, connections };
}

export function onlyActivations(...names: ActivationName[]): Record<ActivationName, number> {
  return Object.fromEntries(ACTIVATION_NAMES.map((n) => [n, names.includes(n) ? 1 : 0])) as Record<ActivationName, number>;
}

/**
 * XOR with a 3-input CPPN (x, y, bias) and one signed_sigmoid output, sigmoids only, so a hidden
 * neuron must evolve. Otherwise the standard (walking) defaults: population 150, 10..15 species.
 */
export const XOR_PARAMS: NeatParams = makeNeatParams({
  cppnInputs: 3, cppnOutputs: 1, seedOutputActivation: 'signed_sigmoid', activationProbs: onlyActivations('signed_sigmoid'),
});

const XOR_CASES = [[0, 0, -1], [0, 1, 1], [1, 0, 1], [1, 1, -1]] as const;

/** Fitness (4 - sum err)^2 with err = |out - target| / 2 in [0, 1]; solved = every sign right. */
export function evaluateXor(g: CppnGenome): { fitness: number; solved: boolean } {
  const cppn = new CompiledCppn(g);
  const out = [0];
  let err = 0;
  let solved = true;
  for (const [x, y, target] of XOR_CASES) {
    cppn.query([x, y, 1], out);
    err += Math.abs(out[0] - target) / 2;
    if (Math.sign(out[0]) !== target) solved = false;
  }
  return { fitness: (4 - err) ** 2, solved };
}

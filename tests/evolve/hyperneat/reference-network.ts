/**
 * MultiNEAT's NeuralNetwork::Flush + Input + n x Activate + Output, written the slow, obvious way
 * (signals of all links first, then sums in link order, then every non-input neuron): the
 * reference the fast SubstrateNetwork is checked against.
 */
import { activate, ACTIVATION_CODE } from '../../../src/evolve/genome/activations.js';
import type { ActivationName } from '../../../src/evolve/genome/genome-types.js';
import type { Link } from '../../../src/evolve/hyperneat/substrate-network.js';

export function referenceTick(links: Link[], hidden: ActivationName, output: ActivationName, passes: number, inputs: ArrayLike<number>): number[] {
  const act = new Array(168).fill(0);
  const sum = new Array(168).fill(0);
  for (let i = 0; i < 56; i++) act[i] = inputs[i];
  for (let p = 0; p < passes; p++) {
    const signal = links.map(([s, , w]) => act[s] * w);
    links.forEach(([, t], k) => { sum[t] += signal[k]; });
    for (let i = 56; i < 168; i++) {
      act[i] = activate(ACTIVATION_CODE[i < 112 ? output : hidden], sum[i], 1, 0);
      sum[i] = 0;
    }
  }
  return act.slice(56, 112);
}

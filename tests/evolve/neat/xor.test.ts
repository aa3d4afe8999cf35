import { describe, expect, it } from 'vitest';
import { Rng } from '../../../src/core/rng.js';
import { Population } from '../../../src/evolve/neat/index.js';
import { XOR_PARAMS, evaluateXor } from './helpers.js';

/** Generation (0 = initial population) in which some genome first gets every XOR sign right. */
function solveXor(seed: number, maxGenerations: number): number {
  const pop = Population.create(XOR_PARAMS, new Rng(seed));
  for (let g = 0; g < maxGenerations; g++) {
    const results = pop.ask().map(evaluateXor);
    if (results.some((r) => r.solved)) return g;
    pop.tell(results.map((r) => r.fitness));
  }
  return -1;
}

describe('XOR', () => {
  // Sigmoid-only CPPN, population 150, otherwise the walking defaults.
  // The check: each seed is solved within 60 generations.
  // Golden: the exact generation pins this implementation's trajectory (measured: seed 1 -> 25,
  // seed 2 -> 26, seed 3 -> 26; seeds 4..8: 5, 33, 4, 11, 27). It is not an external reference:
  // regenerate it when NEAT changes intentionally (any change to the random draws moves it).
  // History: 17, 41, 5 (109, 17, 23, 39, 11) before issue 10's NEAT changes (split links disabled,
  // disable inheritance, population stagnation, forced mutation of self-matings and of babies that
  // repeat a parent's network, forward links that never close a cycle).
  it.each([[1, 25], [2, 26], [3, 26]])('seed %i is solved within 60 generations (golden: at generation %i)', (seed, golden) => {
    const g = solveXor(seed, 60);
    expect(g).toBeGreaterThanOrEqual(0);
    expect(g).toBeLessThanOrEqual(60);
    expect(g, 'golden: pins this implementation\'s trajectory, regenerate when NEAT changes intentionally').toBe(golden);
  });
});

/** NEAT's benchmark tasks (src/evolve/neat/benchmarks.ts): the XOR and cart-pole functions, and a few fast runs. */
import { describe, expect, it } from 'vitest';
import {
  DOUBLE_POLE, POLE_BENCH_PARAMS, XOR_BENCH_PARAMS, doublePoleAccelerations, doublePoleFailed, doublePoleStart, doublePoleStep,
  evaluateDoublePole, evaluateXor, runBenchmark, summarize,
} from '../../../src/evolve/neat/benchmarks.js';
import { seedGenome } from '../../../src/evolve/neat/index.js';
import { genome, link, node } from './helpers.js';

describe('XOR task', () => {
  it('the paper\'s fitness and solution test: a 1-hidden-node network solves it, the seed network cannot', () => {
    const n = (id: number, kind: 'input' | 'bias' | 'hidden' | 'output') => node(id, kind, 'unsigned_sigmoid', kind === 'input' || kind === 'bias' ? 1 : 4.9);
    // h ~ x AND y; out ~ x + y - 2h - 0.5 > 0
    const solver = genome([n(1, 'input'), n(2, 'input'), n(3, 'bias'), n(4, 'output'), n(5, 'hidden')], [
      link(1, 1, 4, 1), link(2, 2, 4, 1), link(3, 3, 4, -0.5), link(4, 1, 5, 1), link(5, 2, 5, 1), link(6, 3, 5, -1.5), link(7, 5, 4, -2),
    ]);
    const r = evaluateXor(solver);
    expect(r.solved).toBe(true);
    expect(r.fitness).toBeGreaterThan(10);
    expect(r.fitness).toBeLessThanOrEqual(16);
    const seed = seedGenome(XOR_BENCH_PARAMS); // weights 0: every output 0.5, error 2
    expect(evaluateXor(seed)).toEqual({ fitness: 4, solved: false });
  });
});

describe('double pole (Wieland\'s equations)', () => {
  it('accelerations from rest under 10 N: x\'\' = F / (M + m1/4 + m2/4), theta\'\' = -3 x\'\' / (4 l)', () => {
    const [ddx, dd1, dd2] = doublePoleAccelerations(Float64Array.of(0, 0, 0, 0, 0, 0), 10);
    const expected = 10 / (1 + 0.1 * 0.25 + 0.01 * 0.25);
    expect(ddx).toBeCloseTo(expected, 12);
    expect(dd1).toBeCloseTo((-0.75 * expected) / 0.5, 12);
    expect(dd2).toBeCloseTo((-0.75 * expected) / 0.05, 12);
  });

  it('upright and at rest is an equilibrium; a tilted pole falls its own way; cart friction opposes motion', () => {
    const s = Float64Array.of(0, 0, 0, 0, 0, 0);
    for (let t = 0; t < 1000; t++) doublePoleStep(s, 0);
    expect([...s]).toEqual([0, 0, 0, 0, 0, 0]);
    const [, dd1] = doublePoleAccelerations(Float64Array.of(0, 0, 0.1, 0, 0, 0), 0);
    expect(dd1).toBeGreaterThan(0);
    const [moving] = doublePoleAccelerations(Float64Array.of(0, 1, 0, 0, 0, 0), 0);
    expect(moving).toBeCloseTo(-DOUBLE_POLE.cartFriction / (1 + 0.1 * 0.25 + 0.01 * 0.25), 15);
  });

  it('starts with the long pole at 0.07 rad; without force a pole passes 36 degrees within 2 s; failure bounds', () => {
    const s = doublePoleStart();
    expect([...s]).toEqual([0, 0, 0.07, 0, 0, 0]);
    let steps = 0;
    while (!doublePoleFailed(s) && steps < 1000) { doublePoleStep(s, 0); steps++; }
    expect(steps).toBeGreaterThan(20);
    expect(steps).toBeLessThan(200);
    expect(Math.max(Math.abs(s[2]), Math.abs(s[4]))).toBeGreaterThan(DOUBLE_POLE.failureAngle); // the short pole, knocked by the cart
    expect(doublePoleFailed(Float64Array.of(2.41, 0, 0, 0, 0, 0))).toBe(true);
    expect(doublePoleFailed(Float64Array.of(-2.39, 0, 0, 0, -0.62, 0))).toBe(false);
    // The seed network with zero weights outputs 0.5, i.e. no force: it balances exactly as long as that.
    expect(evaluateDoublePole(seedGenome(POLE_BENCH_PARAMS))).toEqual({ fitness: steps - 1, solved: false });
  });
});

describe('fast benchmark runs (paper parameters, population 150)', () => {
  // Golden: exact evaluations per seed pin this implementation (regenerate when NEAT changes
  // intentionally). The bound is the check: each seed solves XOR well within 100 generations.
  it('XOR: seeds 1-5 solve within 12,000 evaluations', () => {
    const runs = [1, 2, 3, 4, 5].map((seed) => runBenchmark(evaluateXor, XOR_BENCH_PARAMS, seed, 100));
    for (const r of runs) {
      expect(r.solved, `seed ${r.seed}`).toBe(true);
      expect(r.evaluations).toBeLessThanOrEqual(12_000);
      expect(r.evaluations).toBeLessThanOrEqual(r.genomes);
      expect(r.hidden).toBeGreaterThanOrEqual(1); // XOR needs a hidden node
    }
    expect(runs.map((r) => r.evaluations), 'golden').toEqual(XOR_GOLDEN);
    const s = summarize(runs);
    expect(s.failures).toBe(0);
  });

  it('double pole: seeds 1-2 balance 100,000 steps within 100 generations', () => {
    for (const seed of [1, 2]) {
      const r = runBenchmark(evaluateDoublePole, POLE_BENCH_PARAMS, seed, 100);
      expect(r.solved, `seed ${seed}`).toBe(true);
      expect(r.evaluations).toBeLessThanOrEqual(10_000);
    }
  });
});

/** Evaluations to the first solution, seeds 1-5 (golden of this implementation, not the paper's). */
const XOR_GOLDEN = [3743, 4748, 1589, 6648, 5235];

/**
 * Ranking controllers by their fitness over several evaluation seeds.
 *
 * With a perturbed start (SimParams.restNoise > 0) each evaluation is one draw:
 * a run's champion, its best single evaluation ever, is then often the luckiest
 * genome rather than the most robust one. Ranking re-evaluates every candidate
 * on the same seeds and orders them by mean fitness (ties: the better worst
 * case). Pure: requests out, results in; any Evaluator runs them.
 */
import { deriveSeed } from '../../core/rng.js';
import type { EvalRequest, EvalResult } from './eval-context.js';

/** One controller to rank. */
export interface RankCandidate {
  label: string;
  /**
   * Its evaluation on `seed` (the index is set by rankRequests). Per seed, since a lead-in's
   * seconds are drawn from the evaluation seed, as in training (file-request.ts for a genome file).
   */
  request(seed: number): Omit<EvalRequest, 'index'>;
}

export interface RankEntry {
  /** Position in the candidate list. */
  candidate: number;
  label: string;
  mean: number;
  min: number;
  max: number;
  /** Mean forward distance of the candidate's part (units). */
  meanDistance: number;
  falls: number;
  /** Episodes ended by the stall stop. */
  stalls: number;
  /** Fitness per seed, in seed order. */
  fitness: number[];
  /** Results per seed (terms, hash), in seed order. */
  results: EvalResult[];
}

const RANK_TAG = 0x52414e4b; // 'RANK'

/** The n evaluation seeds of a ranking with base seed `seed`. */
export function rankSeeds(seed: number, n: number): number[] {
  if (!(Number.isInteger(n) && n >= 1 && n <= 1000)) throw new RangeError(`seeds must be a whole number in [1, 1000] (got ${n})`);
  return Array.from({ length: n }, (_, k) => deriveSeed(seed, RANK_TAG, k));
}

/** Every (candidate, seed) evaluation, candidate-major: request index = candidate * seeds.length + k. */
export function rankRequests(candidates: readonly RankCandidate[], seeds: readonly number[]): EvalRequest[] {
  return candidates.flatMap((c, ci) => seeds.map((seed, k): EvalRequest => {
    const req = c.request(seed);
    if (req.seed !== seed) throw new Error(`${c.label}: its request for seed ${seed} has seed ${req.seed}`);
    return { ...req, index: ci * seeds.length + k };
  }));
}

/** Entries sorted best first: by mean fitness, then by the worst seed. */
export function rankResults(candidates: readonly RankCandidate[], seeds: readonly number[], results: readonly EvalResult[]): RankEntry[] {
  const n = seeds.length;
  if (results.length !== candidates.length * n) throw new Error(`expected ${candidates.length * n} results, got ${results.length}`);
  const entries = candidates.map((c, ci): RankEntry => {
    const mine = results.slice(ci * n, ci * n + n);
    mine.forEach((r, k) => { if (r.index !== ci * n + k) throw new Error(`result ${ci * n + k} belongs to request ${r.index}`); });
    const fitness = mine.map((r) => r.fitness);
    return {
      candidate: ci,
      label: c.label,
      mean: fitness.reduce((a, b) => a + b, 0) / n,
      min: Math.min(...fitness),
      max: Math.max(...fitness),
      meanDistance: mine.reduce((a, r) => a + r.distance, 0) / n,
      falls: mine.filter((r) => r.fell).length,
      stalls: mine.filter((r) => (r.terms.stalledAt ?? -1) >= 0).length,
      fitness,
      results: [...mine],
    };
  });
  return entries.sort((a, b) => b.mean - a.mean || b.min - a.min || a.candidate - b.candidate);
}

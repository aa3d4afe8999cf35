/**
 * Ranking controllers by their fitness over several evaluation seeds.
 *
 * With a perturbed start (SimParams.restNoise > 0) each evaluation is one draw:
 * a run's champion, its best single evaluation ever, is then often the luckiest
 * genome rather than the most robust one. Ranking re-evaluates every candidate
 * on the same seeds and orders them by mean fitness (ties: the better worst
 * case). Pure: requests out, results in; any Evaluator runs them.
 */
import { deriveSeed } from '../core/rng.js';
import type { SimParams } from '../sim/params.js';
import type { Oscillator } from '../sim/sensors.js';
import type { CppnGenome } from './genome-types.js';
import type { SubstrateSettings } from './substrate.js';
import type { EvalRequest, EvalResult } from './evaluate.js';
import type { TaskName } from './tasks.js';
import { drawLeadSeconds } from './lead.js';

/** One controller to rank, with everything its evaluation needs. */
export interface RankCandidate {
  label: string;
  genome: CppnGenome;
  substrate: SubstrateSettings;
  oscillator: Oscillator;
  task: TaskName;
  sim: Partial<SimParams>;
  seconds: number;
  stallSeconds?: number;
  /** A lead-in, its seconds drawn per seed from the range as in training. */
  lead?: { genome: CppnGenome; substrate: SubstrateSettings; oscillator: Oscillator; secondsRange: readonly [number, number] };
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
  const out: EvalRequest[] = [];
  candidates.forEach((c, ci) => {
    seeds.forEach((seed, k) => {
      out.push({
        index: ci * seeds.length + k,
        genome: c.genome, substrate: c.substrate, oscillator: c.oscillator, task: c.task, sim: c.sim, seconds: c.seconds, seed,
        ...(c.stallSeconds ? { stallSeconds: c.stallSeconds } : {}),
        ...(c.lead ? { lead: { genome: c.lead.genome, substrate: c.lead.substrate, oscillator: c.lead.oscillator, seconds: drawLeadSeconds(seed, c.lead.secondsRange) } } : {}),
      });
    });
  });
  return out;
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

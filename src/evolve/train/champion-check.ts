/**
 * A champion re-evaluated the way `arachne rank` checks a gait: from several starts perturbed by
 * `restNoise`, each from rest with the controller alone (no lead, no stall stop, no kicks), in the
 * physics it was trained in. Its starts are the same for every run and seed (CHECK_SEED): the check
 * is a yardstick, not a draw. `bench --time-to-walker` judges a walker by it, and a recipe stage's
 * `advance.restartUnless` (recipe.ts) decides by it whether a lineage is worth going on with.
 */
import type { Evaluator } from './evaluator.js';
import { rankRequests, rankResults, rankSeeds, type RankCandidate } from './seed-rank.js';
import { runController, type Champion, type TrainConfig } from './trainer.js';

export interface ChampionCheckSpec {
  /** Perturbed starts. */
  starts: number;
  /** Control seconds per start. */
  seconds: number;
  /** restNoise of the starts (rad). */
  noise: number;
}

export interface ChampionCheck {
  /** Mean forward distance, per 10 s of control (units). */
  per10s: number;
  /** Starts that fell. */
  falls: number;
}

/** Base seed of the check's starts: the same starts for every run and seed. */
export const CHECK_SEED = 1;

/** Re-evaluates `champion` (trained under `config`) on the spec's starts. */
export async function checkChampion(evaluator: Evaluator, champion: Champion, config: TrainConfig, c: ChampionCheckSpec): Promise<ChampionCheck> {
  const candidate: RankCandidate = {
    label: 'champion',
    request: (seed) => ({
      ...runController(config), genome: champion.genome, sim: { ...config.sim, restNoise: c.noise }, seconds: c.seconds, seed,
    }),
  };
  const seeds = rankSeeds(CHECK_SEED, c.starts);
  const [entry] = rankResults([candidate], seeds, await evaluator.evaluate(rankRequests([candidate], seeds)));
  return { per10s: (entry.meanDistance * 10) / c.seconds, falls: entry.falls };
}

/**
 * The handoff part of a training run's config (TrainConfig.handoff, episode/handoff.ts): which
 * controllers take over after each candidate, checked at the boundary, and the per-evaluation
 * draws that turn it into a request's handoff: the follower's pick and its seconds, each from the
 * evaluation seed's own stream.
 */
import { MAX_FOLLOWERS, drawHandoffAt, drawHandoffSeconds, handoffProblems, pickFollower, type HandoffRequest } from '../episode/handoff.js';
import { validateGenomeFile } from '../files/genome-file.js';
import { leadSpec } from './file-request.js';
import type { LeadFile } from './lead-config.js';

export interface HandoffConfig {
  /** The followers; each evaluation's is drawn uniformly (a mirrored file runs mirrored). */
  pool: LeadFile[];
  /** Follower seconds, uniform in [lo, hi) per evaluation. */
  seconds: [number, number];
  /** Share of the fitness that depends on the follower, in [0, 1]. */
  weight: number;
  /** Follower speed (units/s) that earns the full score. */
  speed: number;
  /** The handoff time into the candidate's part, uniform in [lo, hi) per evaluation; absent: at its end (episode.ts). */
  at?: [number, number];
}

/** Validates a handoff config at the boundary (the CLI, a checkpoint); throws naming the problem. */
export function checkedHandoff(h: HandoffConfig, episodeSeconds: number): HandoffConfig {
  const pool = Array.isArray(h.pool) ? h.pool : [];
  if (pool.length < 1 || pool.length > MAX_FOLLOWERS) throw new Error(`a handoff pool holds 1-${MAX_FOLLOWERS} followers (got ${pool.length})`);
  const problems = handoffProblems(h, episodeSeconds);
  if (problems.length) throw new Error(problems.join('; '));
  return {
    pool: pool.map((o) => ({ file: validateGenomeFile(o.file), ...(o.path !== undefined ? { path: o.path } : {}) })),
    seconds: [h.seconds[0], h.seconds[1]], weight: h.weight, speed: h.speed,
    ...(h.at ? { at: [h.at[0], h.at[1]] as [number, number] } : {}),
  };
}

/** The follower of the evaluation with seed `seed`. */
export function followerFor(h: HandoffConfig, seed: number): LeadFile {
  return h.pool[pickFollower(seed, h.pool.length)];
}

/** The handoff part of the request with seed `seed`. */
export function handoffRequest(h: HandoffConfig, seed: number): HandoffRequest {
  return {
    ...leadSpec(followerFor(h, seed).file), seconds: drawHandoffSeconds(seed, h.seconds), weight: h.weight, speed: h.speed,
    ...(h.at ? { at: drawHandoffAt(seed, h.at) } : {}),
  };
}

/**
 * The handoff: after the candidate's episode another controller takes over without a reset, as
 * the next key does on the page, and the candidate is scored on how well that controller then
 * does. Why: the drive test's stalls in the turners set were the walker slow to get going after
 * the left turner (and not after its mirror image), so how a controller leaves the spider is part
 * of its job. A lead (lead.ts) trains a controller to take over from others; a handoff trains it
 * to hand over to them.
 *
 * Score: the follower drives `seconds`; it earns s = min(1, d / (speed * seconds)), d the
 * sternum's horizontal displacement over that time, and 0 if it falls. The candidate's fitness is
 * multiplied by 1 - weight + weight * s (a candidate that falls itself earns s = 0). The follower's
 * pick and seconds are drawn from the evaluation seed's own streams, so adding a handoff changes
 * neither the start, the lead nor its chain.
 *
 * Handoff time (`at`, optional): a person holds a key for 0.5-20 s, not for a training episode's
 * whole length, so the follower may take over at a drawn time into the candidate's part (also
 * from its own stream); the candidate is then scored as a rate (episode.ts). Measured why: a turner
 * trained to hand over at the end of 20 s episodes still left the walker stalling after 1-6 s
 * holds (scripts/handover-check.mts, session 12).
 */
import { Rng, deriveSeed } from '../../core/rng.js';
import { MAX_LEADS, drawSeconds, type LeadStep } from './lead.js';

/** What an evaluation request carries about its handoff (the follower and its seconds, already drawn). */
export interface HandoffRequest extends LeadStep {
  /** Share of the fitness that depends on the follower, in [0, 1]. */
  weight: number;
  /** Follower speed (units/s, horizontal) that earns the full score. */
  speed: number;
  /** Seconds into the candidate's part at which the follower takes over (episode.ts); absent: at its end. */
  at?: number;
}

/** How a run draws each evaluation's handoff. */
export interface HandoffDraw {
  /** Follower seconds, uniform in [lo, hi). */
  seconds: readonly [number, number];
  /** @default DEFAULT_HANDOFF_WEIGHT */
  weight: number;
  /** @default DEFAULT_HANDOFF_SPEED */
  speed: number;
  /** The handoff time into the candidate's part, uniform in [lo, hi) (hi at most the episode's seconds); absent: at its end. */
  at?: readonly [number, number];
}

/** Longer than the drive test's stall rule needs (it judges a walk from 2 s after the key). */
export const MAX_HANDOFF_SECONDS = 20;
export const DEFAULT_HANDOFF_SECONDS: readonly [number, number] = [3, 4];
export const DEFAULT_HANDOFF_WEIGHT = 0.5;
/** About two thirds of the page's walker's mean speed (1.44 units/s in the drive test). */
export const DEFAULT_HANDOFF_SPEED = 1;
export const MAX_HANDOFF_SPEED = 10;
/** An earlier handoff would score the candidate on a few ticks, scaled up many times. */
export const MIN_HANDOFF_AT = 0.5;
/** A handoff pool larger than a handover pool is a mistake (each follower is decoded and cached per worker). */
export const MAX_FOLLOWERS = MAX_LEADS;

const PICK_TAG = 0x48504b20; // 'HPK '
const SECONDS_TAG = 0x48534543; // 'HSEC'
const AT_TAG = 0x48415420; // 'HAT '

/** Which of `count` followers takes over in the evaluation with seed `evalSeed` (one: always 0, no draw). */
export function pickFollower(evalSeed: number, count: number): number {
  return count <= 1 ? 0 : new Rng(deriveSeed(evalSeed, PICK_TAG)).int(count);
}

/** The follower's seconds in the evaluation with seed `evalSeed`. */
export function drawHandoffSeconds(evalSeed: number, range: readonly [number, number]): number {
  return drawSeconds(evalSeed, SECONDS_TAG, range);
}

/** The handoff time of the evaluation with seed `evalSeed`. */
export function drawHandoffAt(evalSeed: number, range: readonly [number, number]): number {
  return drawSeconds(evalSeed, AT_TAG, range);
}

/** The follower's score in [0, 1] (see the header). */
export function handoffScore(distance: number, seconds: number, speed: number, fell: boolean): number {
  if (fell || !(distance > 0) || !(seconds > 0)) return 0;
  return Math.min(1, distance / (speed * seconds));
}

/** Problems with a handoff draw or request's numbers ([] when fine). */
export function handoffProblems(d: { seconds?: unknown; weight?: unknown; speed?: unknown; at?: unknown }, episodeSeconds = Infinity): string[] {
  const out: string[] = [];
  const s = d.seconds;
  const pair = Array.isArray(s) && s.length === 2 && s.every((x) => typeof x === 'number' && Number.isFinite(x));
  if (!pair) out.push('handoff seconds must be a pair [lo, hi] of finite numbers');
  else if (!((s[0] as number) > 0 && (s[0] as number) <= (s[1] as number) && (s[1] as number) <= MAX_HANDOFF_SECONDS)) {
    out.push(`handoff seconds must satisfy 0 < lo <= hi <= ${MAX_HANDOFF_SECONDS} (got ${s[0]}, ${s[1]})`);
  }
  if (!(typeof d.weight === 'number' && d.weight >= 0 && d.weight <= 1)) out.push(`handoff weight must be in [0, 1] (got ${String(d.weight)})`);
  if (!(typeof d.speed === 'number' && d.speed > 0 && d.speed <= MAX_HANDOFF_SPEED)) out.push(`handoff speed must be in (0, ${MAX_HANDOFF_SPEED}] units/s (got ${String(d.speed)})`);
  if (d.at !== undefined) {
    const a = d.at;
    const ok = Array.isArray(a) && a.length === 2 && a.every((x) => typeof x === 'number' && Number.isFinite(x)) && (a[0] as number) >= MIN_HANDOFF_AT && (a[0] as number) <= (a[1] as number) && (a[1] as number) <= episodeSeconds;
    if (!ok) out.push(`handoff at must be a pair ${MIN_HANDOFF_AT} <= lo <= hi <= the episode's seconds (${episodeSeconds}) (got ${JSON.stringify(a)})`);
  }
  return out;
}

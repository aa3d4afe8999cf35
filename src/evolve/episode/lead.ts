/**
 * The lead-in: another controller drives the spider before the candidate, so
 * the candidate is evaluated from states where that controller left off
 * (episode.ts runs it). Its length varies per evaluation, drawn from the
 * evaluation seed, so a population sees many handover states and a result
 * still depends on nothing but its request.
 */
import { Rng, deriveSeed } from '../../core/rng.js';
import type { Oscillator } from '../../sim/sensors.js';
import type { CppnGenome } from '../genome/genome-types.js';
import type { SubstrateSettings } from '../hyperneat/substrate.js';

/** What an evaluation request carries about its lead. */
export interface LeadRequest {
  genome: CppnGenome;
  substrate: SubstrateSettings;
  oscillator: Oscillator;
  /** The lead runs mirrored (hyperneat/mirror.ts); absent: false. */
  mirror?: boolean;
  /** Lead-in seconds after the preparation (already drawn). */
  seconds: number;
}

/** Lead-in seconds range when none is given: 2-5 s (0.4-1 of the paper's 5 s switch interval). */
export const DEFAULT_LEAD_SECONDS: readonly [number, number] = [2, 5];
export const MAX_LEAD_SECONDS = 600;

const LEAD_TAG = 0x4c454144; // 'LEAD'
const PICK_TAG = 0x5049434b; // 'PICK'
/** A handover pool larger than this is a mistake (each lead is decoded and cached per worker). */
export const MAX_LEADS = 8;

/** Lead-in seconds of the evaluation with seed `evalSeed`: uniform in [lo, hi) (exactly lo when lo == hi). */
export function drawLeadSeconds(evalSeed: number, range: readonly [number, number]): number {
  const [lo, hi] = range;
  if (lo === hi) return lo;
  return new Rng(deriveSeed(evalSeed, LEAD_TAG)).uniform(lo, hi);
}

/**
 * Which of `count` lead controllers drives the evaluation with seed `evalSeed`: uniform, from
 * its own derived stream, so adding a pool changes neither the lead-in seconds nor the start.
 * One lead: always 0 (no draw, so single-lead runs keep their requests to the bit).
 */
export function pickLead(evalSeed: number, count: number): number {
  if (count <= 1) return 0;
  return new Rng(deriveSeed(evalSeed, PICK_TAG)).int(count);
}

/** Problems with a lead-in range ([] when fine). */
export function leadRangeProblems(range: unknown): string[] {
  if (!Array.isArray(range) || range.length !== 2) return ['lead-in seconds must be a pair [lo, hi]'];
  const [lo, hi] = range as unknown[];
  if (typeof lo !== 'number' || typeof hi !== 'number' || !Number.isFinite(lo) || !Number.isFinite(hi)) return ['lead-in seconds must be finite numbers'];
  if (lo < 0 || hi > MAX_LEAD_SECONDS || lo > hi) return [`lead-in seconds must satisfy 0 <= lo <= hi <= ${MAX_LEAD_SECONDS} (got ${lo}, ${hi})`];
  return [];
}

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

/** One controller of a lead-in and how long it drives. */
export interface LeadStep {
  genome: CppnGenome;
  substrate: SubstrateSettings;
  oscillator: Oscillator;
  /** The lead runs mirrored (hyperneat/mirror.ts); absent: false. */
  mirror?: boolean;
  /** Its commands are blended in over this many seconds when it takes over (hyperneat/soft-start.ts); absent: 0. */
  softStart?: number;
  /** Its joint outputs are offsets from the rest pose (hyperneat/rest-offset.ts); absent: absolute. */
  restOffset?: number;
  /** Seconds it drives (already drawn). */
  seconds: number;
}

/**
 * What an evaluation request carries about its lead. `before` is a chain of earlier controllers
 * that drive first, in order, each handing over to the next without a reset, as a person's
 * earlier key holds do on the page: the lead then hands over from the states a drive session
 * leaves it in, not only from the rest pose (session 7: each controller fell after states the
 * others left that its own training never reached).
 */
export interface LeadRequest extends LeadStep {
  /** Lead-in seconds after the preparation and the `before` chain (already drawn). */
  seconds: number;
  /** Controllers that drive before the lead, in order; absent: none. */
  before?: LeadStep[];
  /**
   * Seconds of the built-in rest pose (every joint held at its rest angle, rest-phenome.ts) after
   * the lead, before the candidate takes over (already drawn); absent or 0: none. What a
   * controller set's bridge via "rest" does on the page (drive/transitions.ts), so a candidate can
   * learn to take over from it.
   */
  rest?: number;
}

/** The longest rest after a lead: a controller set's longest bridge (drive/transitions.ts MAX_BRIDGE_SECONDS). */
export const MAX_REST_SECONDS = 5;
const REST_TAG = 0x52455354; // 'REST'

/** Rest seconds of the evaluation with seed `evalSeed`: uniform in [lo, hi) (exactly lo when lo == hi), from a stream of its own. */
export function drawRestSeconds(evalSeed: number, range: readonly [number, number]): number {
  return drawSeconds(evalSeed, REST_TAG, range);
}

/** Problems with a rest range ([] when fine). */
export function restRangeProblems(range: unknown): string[] {
  if (!Array.isArray(range) || range.length !== 2 || !range.every((x) => typeof x === 'number' && Number.isFinite(x))) return ['rest seconds must be a pair [lo, hi] of finite numbers'];
  const [lo, hi] = range as number[];
  return lo < 0 || hi > MAX_REST_SECONDS || lo > hi ? [`rest seconds must satisfy 0 <= lo <= hi <= ${MAX_REST_SECONDS} (got ${lo}, ${hi})`] : [];
}

/** The longest `before` chain (a chain of drive-test holds; each step is decoded and cached per worker). */
export const MAX_BEFORE = 6;
const BEFORE_TAG = 0x4245464f; // 'BEFO'

/** How a run draws each evaluation's `before` chain: its length, then per step a controller of the pool and its seconds. */
export interface BeforeDraw {
  /** Steps, a whole number uniform in [lo, hi] (both included), 0 <= lo <= hi <= MAX_BEFORE. */
  count: readonly [number, number];
  /** Seconds per step, uniform in [lo, hi). */
  seconds: readonly [number, number];
}

/**
 * The `before` chain of the evaluation with seed `evalSeed`: pool indices and seconds, from a
 * stream of its own, so adding a chain changes neither the lead, its seconds nor the start.
 */
export function drawBefore(evalSeed: number, poolSize: number, draw: BeforeDraw): { index: number; seconds: number }[] {
  const rng = new Rng(deriveSeed(evalSeed, BEFORE_TAG));
  const [lo, hi] = draw.count;
  const n = lo + rng.int(hi - lo + 1);
  return Array.from({ length: n }, () => ({ index: rng.int(poolSize), seconds: draw.seconds[0] === draw.seconds[1] ? draw.seconds[0] : rng.uniform(draw.seconds[0], draw.seconds[1]) }));
}

/** Problems with a `before` draw ([] when fine). */
export function beforeDrawProblems(draw: unknown, poolSize: number): string[] {
  const d = draw as Partial<BeforeDraw> | null;
  if (!d || typeof d !== 'object') return ['before: must be an object with count and seconds'];
  const c = d.count as unknown[] | undefined;
  if (!Array.isArray(c) || c.length !== 2 || !c.every((x) => Number.isInteger(x)) || (c[0] as number) < 0 || (c[0] as number) > (c[1] as number) || (c[1] as number) > MAX_BEFORE) {
    return [`before.count must be whole numbers 0 <= lo <= hi <= ${MAX_BEFORE}`];
  }
  if (!(Number.isInteger(poolSize) && poolSize >= 1 && poolSize <= MAX_LEADS)) return [`before: the pool must hold 1-${MAX_LEADS} controllers (got ${poolSize})`];
  return leadRangeProblems(d.seconds).map((p) => `before: ${p}`);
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
  return drawSeconds(evalSeed, LEAD_TAG, range);
}

/** Uniform in [lo, hi) from the evaluation seed's stream `tag` (exactly lo when lo == hi, no draw). */
export function drawSeconds(evalSeed: number, tag: number, [lo, hi]: readonly [number, number]): number {
  return lo === hi ? lo : new Rng(deriveSeed(evalSeed, tag)).uniform(lo, hi);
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

/**
 * Key schedules for `arachne drive`: what a person at the page presses, as a list of holds
 * (a key and how long until the next one). The page switches on key-down only and a switch
 * holds until the next key (src/ui/drive/keys.ts), so "none" (no key pressed) keeps whatever
 * controller is running; so does a key whose controller is already running or not loaded.
 */
import type { Rng } from '../../core/rng.js';

export type DriveKey = 'W' | 'S' | 'A' | 'D' | 'R' | 'none';

/** The page's bindings (src/ui/drive/keys.ts: W / Up, S / Down / Space, A / Left, D / Right, R). */
export const KEY_CONTROLLER: Readonly<Record<Exclude<DriveKey, 'none'>, string>> = {
  W: 'walk', S: 'stand', A: 'turn_left', D: 'turn_right', R: 'rest',
};

export interface Hold {
  key: DriveKey;
  /** Seconds until the next hold begins. */
  seconds: number;
}

const KEYS: readonly DriveKey[] = ['W', 'S', 'A', 'D', 'R', 'none'];
/** A schedule longer than this is a typo, not a test (and would run for hours). */
export const MAX_SCHEDULE_SECONDS = 3600;

/** "W:6,S:5,none:2" -> holds; keys are case-insensitive, seconds > 0. */
export function parseKeySchedule(text: string): Hold[] {
  const holds: Hold[] = [];
  let total = 0;
  for (const part of text.split(',')) {
    const m = /^\s*([A-Za-z]+)\s*:\s*([0-9]*\.?[0-9]+)\s*$/.exec(part);
    const key = m ? (m[1].toLowerCase() === 'none' ? 'none' : m[1].toUpperCase()) : '';
    if (!m || !(KEYS as readonly string[]).includes(key)) {
      throw new Error(`--keys: expected KEY:SECONDS[,KEY:SECONDS...] with KEY one of W, S, A, D, R, none; got ${JSON.stringify(part)}`);
    }
    const seconds = Number(m[2]);
    if (!(seconds > 0)) throw new Error(`--keys: ${JSON.stringify(part.trim())}: seconds must be > 0`);
    total += seconds;
    holds.push({ key: key as DriveKey, seconds });
  }
  if (total > MAX_SCHEDULE_SECONDS) throw new Error(`--keys: the schedule lasts ${total} s; at most ${MAX_SCHEDULE_SECONDS}`);
  return holds;
}

/** The keys a random session presses (R, the built-in rest pose, is not driving). */
export const RANDOM_KEYS: readonly DriveKey[] = ['W', 'S', 'A', 'D', 'none'];
export const RANDOM_HOLD_SECONDS: readonly [number, number] = [0.5, 20];

/**
 * A random session of `seconds`: holds one after another, each key uniform over W, S, A, D and
 * none (1/5 each), each duration uniform in [lo, hi) s (default [0.5, 20), what `arachne drive
 * --random` plays); the last hold is cut so the session ends at `seconds` exactly (it may be
 * shorter than lo). Draws: key, then duration, per hold.
 */
export function randomSchedule(rng: Rng, seconds: number, [lo, hi]: readonly [number, number] = RANDOM_HOLD_SECONDS): Hold[] {
  const holds: Hold[] = [];
  let t = 0;
  while (seconds - t > 1e-9) { // (not t < seconds: the last cut must not leave a rounding-error hold)
    const key = rng.pick(RANDOM_KEYS);
    const d = Math.min(rng.uniform(lo, hi), seconds - t);
    holds.push({ key, seconds: d });
    t += d;
  }
  return holds;
}

export function scheduleText(holds: readonly Hold[]): string {
  return holds.map((h) => `${h.key}:${+h.seconds.toFixed(2)}`).join(',');
}

/**
 * Bridged switches ("transitions"): a key asking for `to` while `from` runs first runs `via` for
 * `seconds`, then `to`. A controller set (version 2) lists them; DriveSession applies them, so the
 * page and `arachne drive` switch the same way.
 *
 * Why: each controller was trained to take over from some of the others, not from all of them. The
 * drive test found handovers that fall every time (the right turner straight after the left
 * turner, a turner straight after the robust stander), while a second of walking in between is a
 * state both ends were trained on. A bridge routes a switch through such a state instead of
 * retraining a controller for every pair. It changes what runs, never the controllers themselves,
 * and a key pressed during a bridge is a new request as usual (see DriveSession.use).
 *
 * `phase` (set version 6): when `to` takes over at the bridge's end, its clock inputs are set to
 * that phase (cycles of its clock; ControlLoop.alignClock). Why: the walker's start from a stand
 * depends on where its rhythm is when it takes over (session 21, scripts/phase-probe.mts: after
 * 0.75 s of the rest pose, 16 perturbed stands, speed 1.5 within 1.68-2.65 s at phase 0.1,
 * against 1.62-4.17 s with the clock where it happens to be).
 */
import * as v from 'valibot';
import { checkedList } from './checked-list.js';

/** The names a transition may use: the set's slots and the built-in rest pose. */
export const TRANSITION_NAMES = ['walk', 'stand', 'turn_left', 'turn_right', 'rest'] as const;
export type TransitionName = (typeof TRANSITION_NAMES)[number];

/** A bridge longer than this would be the person waiting, not a handover. */
export const MAX_BRIDGE_SECONDS = 5;

export interface Transition {
  from: TransitionName;
  to: TransitionName;
  via: TransitionName;
  /** How long `via` runs before `to` takes over (s, > 0, at most MAX_BRIDGE_SECONDS; whole control ticks, rounded). */
  seconds: number;
  /** The clock phase (cycles, 0 <= phase < 1) `to` starts at when it takes over; absent: the clock runs on. */
  phase?: number;
}

const name = v.picklist(TRANSITION_NAMES);

export const TransitionSchema = v.pipe(
  v.strictObject({
    from: name,
    to: name,
    via: name,
    seconds: v.pipe(v.number(), v.check((s) => Number.isFinite(s) && s > 0 && s <= MAX_BRIDGE_SECONDS, `must be > 0 and at most ${MAX_BRIDGE_SECONDS}`)),
    phase: v.optional(v.pipe(v.number(), v.check((p) => Number.isFinite(p) && p >= 0 && p < 1, 'must be at least 0 and below 1 (cycles)'))),
  }),
  v.check((t) => t.from !== t.to && t.via !== t.from && t.via !== t.to, 'from, to and via must be three different controllers'),
);

/** At most one bridge per (from, to): a second one would be ambiguous. */
export const TransitionListSchema = v.pipe(
  v.array(TransitionSchema),
  v.maxLength(TRANSITION_NAMES.length * (TRANSITION_NAMES.length - 1)),
  v.check((list) => new Set(list.map((t) => `${t.from}>${t.to}`)).size === list.length, 'lists the same from > to twice'),
);

/** Checks a list from outside (a worker message, a set file); throws a message naming the problem. */
export function validateTransitions(raw: unknown): Transition[] {
  return checkedList(TransitionListSchema, raw, 'transitions');
}

export function findTransition(list: readonly Transition[], from: string, to: string): Transition | undefined {
  return list.find((t) => t.from === from && t.to === to);
}

/** "turn_left > turn_right via walk 1 s", for tables and the page. */
export function transitionText(t: Transition): string {
  return `${t.from} > ${t.to} via ${t.via} ${t.seconds} s${t.phase !== undefined ? `, clock at phase ${t.phase}` : ''}`;
}

/**
 * Steered turns: a turning key (turn_left, turn_right) that runs another controller of the set,
 * the walker, with a commanded heading that turns at `rate` rad/s (ControlLoop's heading frame
 * rotates; the walker steers after it), instead of switching to a turner. A controller set
 * (version 3) lists them; DriveSession applies them, so the page and `arachne drive` agree.
 *
 * Why: the drive test's falls were handovers, most of them a turner taking over from the walker or
 * the walker from a turner. The walker holds the heading its input shows (input rule 2): rotating
 * that heading 0.5-2 rad/s turned the handover walker 0.2-0.4 rad/s in 30 s from 3 starts without
 * a fall. Steering it is no handover at all: the same network keeps running (its phenome object is
 * shared, so the frame is not reset on the switch), only its heading input changes.
 */
import * as v from 'valibot';
import { checkedList } from './checked-list.js';
import type { DriverController } from '../episode/driver.js';

export const STEERED_SLOTS = ['turn_left', 'turn_right'] as const;
export type SteeredSlot = (typeof STEERED_SLOTS)[number];
/** Controllers a turn may steer: the set's slots that walk. */
export const STEERABLE = ['walk'] as const;
/** A faster commanded turn only saturates the heading input (sensors.ts HEADING_RANGE). */
export const MAX_STEER_RATE = 4;
/** The largest held lead: beyond about 4 rad the page's walker fell (steer-check --lead). */
export const MAX_STEER_LEAD = 4;

/**
 * A steered turn, one of two ways: `rate` turns the walker's heading frame (version 3 sets), `lead`
 * (version 4) holds its heading input at +-lead rad, beyond what a real heading error shows: the
 * command a walker trained on walk_steer rules 5 (steer-task.ts) follows.
 */
export interface Steering {
  slot: SteeredSlot;
  controller: (typeof STEERABLE)[number];
  /** How fast the commanded heading turns (rad/s, > 0; the slot gives the direction). */
  rate?: number;
  /** Or: the held heading input (rad, > 0; the slot gives the direction). Exactly one of the two (SteeringSchema). */
  lead?: number;
  /**
   * When the key steers (version 5): "always" (absent: the slot runs nothing else); "walking": only
   * a key pressed while the walker runs (or is on its way) steers it, otherwise the key runs the
   * slot's own turner, named in the set's controllers; "moving": the key runs the turner only while
   * the spider stands (the stander or the rest pose runs) and steers the walker otherwise, after the
   * other turner too. Why: a turner turns in place several times faster than the steered walker
   * (1.2 against 0.23 rad/s), but falls taking over from the walker mid-gait, and (measured in
   * session 11) from the other turner even through the rest pose; steering keeps the walker's gait,
   * so each key does what works from where the spider is.
   */
  when?: SteerWhen;
}

export const STEER_WHEN = ['always', 'walking', 'moving'] as const;
export type SteerWhen = (typeof STEER_WHEN)[number];
/** Whether the slot's key shares its slot with a turner ("walking" or "moving"): it steers only sometimes. */
export const sharesTurner = (s: Steering): boolean => s.when === 'walking' || s.when === 'moving';
/** The name the steered walker of a slot that shares its turner runs under in a DriveSession (the slot's own name is its turner). */
export const steeredName = (slot: SteeredSlot): string => `${slot}:steered`;

const positive = (max: number, unit: string) => v.pipe(v.number(), v.check((r) => Number.isFinite(r) && r > 0 && r <= max, `must be > 0 and at most ${max} ${unit}`));

export const SteeringSchema = v.pipe(v.strictObject({
  slot: v.picklist(STEERED_SLOTS),
  controller: v.picklist(STEERABLE),
  rate: v.optional(positive(MAX_STEER_RATE, 'rad/s')),
  lead: v.optional(positive(MAX_STEER_LEAD, 'rad')),
  when: v.optional(v.picklist(STEER_WHEN)),
}), v.check((s) => (s.rate === undefined) !== (s.lead === undefined), 'needs either rate (rad/s) or lead (rad), not both'));

export const SteeringListSchema = v.pipe(
  v.array(SteeringSchema),
  v.maxLength(STEERED_SLOTS.length),
  v.check((list) => new Set(list.map((s) => s.slot)).size === list.length, 'steers the same slot twice'),
);

/** Checks a list from outside (a worker message, a set file); throws a message naming the problem. */
export function validateSteering(raw: unknown): Steering[] {
  return checkedList(SteeringListSchema, raw, 'steering');
}

const signed = (s: Steering, x: number | undefined): number => (x === undefined ? 0 : s.slot === 'turn_left' ? x : -x);
/** Signed steering rate (rad/s, + left) of a steered slot; 0 for a held lead. */
export const steerRate = (s: Steering): number => signed(s, s.rate);
/** Signed held lead (rad, + left) of a steered slot; 0 for a turning frame. */
export const steerLead = (s: Steering): number => signed(s, s.lead);

/**
 * The steered slots as driver controllers: each the steered controller's phenome (the same object,
 * so a switch between them resets nothing) with its rate, named by its slot, or by steeredName for
 * a slot that shares its turner (whose slot name is the turner's). A slot whose controller is not loaded is
 * left out (its key does nothing, as an empty slot).
 */
export function steeredControllers(list: readonly Steering[], controllers: ReadonlyMap<string, DriverController>): Map<string, DriverController> {
  const out = new Map<string, DriverController>();
  for (const s of list) {
    const base = controllers.get(s.controller);
    if (base) out.set(sharesTurner(s) ? steeredName(s.slot) : s.slot, { phenome: base.phenome, oscillator: base.oscillator, steer: steerRate(s), lead: steerLead(s) });
  }
  return out;
}

/** "turn_left steers walk at 1 rad/s", for tables and the page. */
export function steeringText(s: Steering): string {
  const how = s.lead !== undefined ? `${s.slot} steers ${s.controller} with a held lead of ${s.lead} rad` : `${s.slot} steers ${s.controller} at ${s.rate} rad/s`;
  return s.when === 'walking' ? `${how} while walking, else runs its turner` : s.when === 'moving' ? `${how} unless standing, else runs its turner` : how;
}

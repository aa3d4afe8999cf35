/**
 * The controller set, version 7: which genome file drives each of the page's four controllers,
 * in which physics, which switches are bridged and which turns steer the walker. The page reads its defaults from public/genomes/default-set.json and
 * `arachne drive --set FILE` reads any set, so both run the same controllers. JSON:
 *
 *   format       "arachne-controller-set"
 *   version      7, 6 (the same without a stand that holds the rest pose), 5 (without a bridge's clock `phase` either), 4 (without turns that share a turner, "when"), 3 (without steering by a
 *                held lead either), 2 (without steering) or 1
 *                (without transitions either); a newer
 *                version is refused with a message saying so, never misread
 *   description  optional, shown nowhere but kept for people
 *   controllers  { walk?, stand?, turn_left?, turn_right? }: genome file paths relative to the
 *                set file (at least one); a missing one leaves its key doing nothing, as on the page.
 *                Version 7: `"stand": "rest"` makes the stand key hold the built-in rest pose
 *                (episode/rest-phenome.ts, the pose the bridges use) instead of running a stander;
 *                only the stand slot may. Why (session 22): with the default walker it stopped the
 *                spider faster and kept it stiller than every evolved stander measured, and the
 *                walker got going from it 0.6 s sooner (docs/RESULTS.md)
 *   physics      optional: "training" (the default, the page's default: Arachne's training
 *                physics as drivePhysics in drive-session.ts defines it) or "file" (the parameters
 *                recorded in the first genome file, in the order above): the page's two choices
 *
 *   transitions  optional (version 2): bridged switches, transitions.ts; a bridge's `phase` needs version 6
 *   steering     optional (version 3): [{ slot: turn_left | turn_right, controller: "walk", rate }],
 *                a turn that steers the walker at `rate` rad/s instead of running a turner
 *                (steering.ts); or (version 4) `lead` instead of `rate`: the walker's heading input
 *                held at `lead` rad; a steered slot names no file in `controllers`, unless (version
 *                5) its entry says `"when": "walking"` or `"moving"`: then the key steers the walker
 *                only while it walks (or, "moving", unless the spider stands) and runs the slot's
 *                turner otherwise, which the slot must name
 *
 * Parsing only: reading the files the paths name is the caller's (Node or fetch).
 */
import * as v from 'valibot';
import { TransitionListSchema } from './transitions.js';
import { SteeringListSchema, sharesTurner } from './steering.js';

export const CONTROLLER_SET_FORMAT = 'arachne-controller-set';
export const CONTROLLER_SET_VERSION = 7;
/** A slot value naming the built-in rest pose instead of a genome file (version 7; the stand slot only). */
export const REST_POSE = 'rest';
/** The page's controller slots, in the order the page loads them (the first decides "file" physics). */
export const SET_SLOTS = ['walk', 'stand', 'turn_left', 'turn_right'] as const;
export type SetSlot = (typeof SET_SLOTS)[number];

// A path names a file next to (or below) the set: no empty names, no NUL, bounded length.
const path = v.pipe(v.string(), v.minLength(1), v.maxLength(500), v.check((s) => !s.includes('\0'), 'contains a NUL character'));

const ControllerSetSchema = v.pipe(v.strictObject({
  format: v.literal(CONTROLLER_SET_FORMAT),
  version: v.picklist([1, 2, 3, 4, 5, 6, CONTROLLER_SET_VERSION]),
  description: v.optional(v.pipe(v.string(), v.maxLength(2000))),
  controllers: v.pipe(
    v.strictObject({ walk: v.optional(path), stand: v.optional(path), turn_left: v.optional(path), turn_right: v.optional(path) }),
    v.check((c) => Object.keys(c).length > 0, 'names no controller (expected at least one of walk, stand, turn_left, turn_right)'),
  ),
  physics: v.optional(v.picklist(['training', 'file']), 'training'),
  transitions: v.optional(TransitionListSchema, []),
  steering: v.optional(SteeringListSchema, []),
}), v.check((s) => s.version >= 2 || s.transitions.length === 0, 'transitions need version 2'),
v.check((s) => s.version >= 3 || s.steering.length === 0, 'steering needs version 3'),
v.check((s) => s.version >= 4 || s.steering.every((t) => t.lead === undefined), 'steering by a held lead needs version 4'),
v.check((s) => s.version >= 5 || s.steering.every((t) => t.when === undefined), 'steering that shares a turner ("when") needs version 5'),
v.check((s) => s.version >= 6 || s.transitions.every((t) => t.phase === undefined), "a bridge's clock phase needs version 6"),
v.check((s) => s.version >= 7 || s.controllers.stand !== REST_POSE, 'a stand that holds the rest pose ("stand": "rest") needs version 7'),
v.check((s) => SET_SLOTS.every((slot) => slot === 'stand' || s.controllers[slot] !== REST_POSE), 'only the stand slot may be the built-in rest pose ("rest")'),
v.check((s) => s.steering.every((t) => sharesTurner(t) || !s.controllers[t.slot]), 'a steered slot names no file in controllers (it runs the walker), unless it shares a turner ("when")'),
v.check((s) => s.steering.every((t) => !sharesTurner(t) || !!s.controllers[t.slot]), 'a slot that steers only sometimes ("when") names its turner in controllers'));

export type ControllerSet = v.InferOutput<typeof ControllerSetSchema>;

export class ControllerSetError extends Error {
  constructor(message: string) {
    super(`controller set: ${message}`);
    this.name = 'ControllerSetError';
  }
}

/** Validates a parsed value; the first problem is reported with the path of its field. */
export function validateControllerSet(raw: unknown): ControllerSet {
  if (typeof raw !== 'object' || raw === null || Array.isArray(raw)) throw new ControllerSetError('expected a JSON object');
  const { format, version } = raw as Record<string, unknown>;
  if (format !== CONTROLLER_SET_FORMAT) throw new ControllerSetError(`format: expected "${CONTROLLER_SET_FORMAT}", got ${JSON.stringify(format) ?? 'nothing'}`);
  if (typeof version === 'number' && Number.isInteger(version) && version > CONTROLLER_SET_VERSION) {
    throw new ControllerSetError(`version ${version} is newer than this Arachne supports (${CONTROLLER_SET_VERSION}); update Arachne to load it`);
  }
  const r = v.safeParse(ControllerSetSchema, raw);
  if (!r.success) {
    const issue = r.issues[0];
    const at = v.getDotPath(issue);
    throw new ControllerSetError(`${at ? `${at}: ` : ''}${issue.message}`);
  }
  return r.output;
}

export function parseControllerSet(text: string): ControllerSet {
  let raw: unknown;
  try {
    raw = JSON.parse(text);
  } catch (err) {
    throw new ControllerSetError(`not valid JSON: ${(err as Error).message}`);
  }
  return validateControllerSet(raw);
}

/** The set's (slot, genome file path) pairs in the page's loading order (a slot that holds the rest pose is no file). */
export function setEntries(set: ControllerSet): { slot: SetSlot; path: string }[] {
  return SET_SLOTS.flatMap((slot) => {
    const path = set.controllers[slot];
    return path && path !== REST_POSE ? [{ slot, path }] : []; // (the schema lets only the stand be the rest pose)
  });
}

/** The slots whose key holds the built-in rest pose (version 7: the stand slot, `"stand": "rest"`). */
export function restSlots(set: ControllerSet): SetSlot[] {
  return set.controllers.stand === REST_POSE ? ['stand'] : [];
}

/**
 * The live worker's API arguments, checked with valibot at the worker boundary (live-worker.ts):
 * the page (or anything holding the worker) calls it through Comlink, so every number, flag and name
 * is checked before anything changes. A bad value throws, naming the argument and its range, e.g.
 * `live worker step(ticks): ticks must be a whole number in [0, 36000] (got 1e9)`; genome files are
 * checked by validateGenomeFile where they are used.
 */
import * as v from 'valibot';
import { TransitionListSchema } from '../evolve/drive/transitions.js';
import { SteeringListSchema } from '../evolve/drive/steering.js';

/** Longest single step() call: 10 minutes of control at 60 Hz (a bigger one would hang the worker). */
export const MAX_STEP_TICKS = 36_000;
/** Fastest finite speed (x real time); Infinity means as fast as the worker can. */
export const MAX_SPEED = 1000;
/** Longest evaluation episode and automatic-experiment period (s). */
export const MAX_SECONDS = 3600;
/** Controllers one load() or setAuto() may name. */
export const MAX_CONTROLLERS = 16;

const SPEED = `speed must be a number in (0, ${MAX_SPEED}] or Infinity`;
const whole = (lo: number, hi: number, what: string) => {
  const m = `${what} must be a whole number in [${lo}, ${hi}]`;
  return v.pipe(v.number(m), v.integer(m), v.minValue(lo, m), v.maxValue(hi, m));
};
const name = v.pipe(v.string('a controller name must be text'), v.minLength(1, 'a controller name must not be empty'), v.maxLength(64, 'a controller name must be at most 64 characters'));

export const LIVE_ARGS = {
  seed: whole(0, 0xffffffff, 'seed'),
  ticks: whole(0, MAX_STEP_TICKS, 'ticks'),
  speed: v.pipe(
    v.number(SPEED),
    v.check((x) => x === Infinity || (x > 0 && x <= MAX_SPEED), SPEED),
  ),
  period: v.pipe(v.number('period must be a number of seconds'), v.finite('period must be finite'),
    v.minValue(0.1, `period must be in [0.1, ${MAX_SECONDS}] s`), v.maxValue(MAX_SECONDS, `period must be in [0.1, ${MAX_SECONDS}] s`)),
  seconds: v.pipe(v.number('seconds must be a number'), v.finite('seconds must be finite'),
    v.gtValue(0, `seconds must be in (0, ${MAX_SECONDS}]`), v.maxValue(MAX_SECONDS, `seconds must be in (0, ${MAX_SECONDS}]`)),
  flag: v.boolean('expected true or false'),
  name,
  names: v.pipe(v.array(name, 'expected a list of controller names'), v.maxLength(MAX_CONTROLLERS, `at most ${MAX_CONTROLLERS} controllers`)),
  optionalName: v.optional(name),
  transitions: TransitionListSchema,
  steering: SteeringListSchema,
  /** Slots whose key holds the built-in rest pose (a set's `"stand": "rest"`, controller-set.ts). */
  restSlots: v.pipe(v.array(v.picklist(['stand'], 'only the stand slot may hold the rest pose'), 'expected a list of slot names'), v.maxLength(1, 'at most one slot holds the rest pose')),
  specs: v.pipe(
    v.array(v.object({ name, file: v.unknown() }), 'expected a list of {name, file}'),
    v.maxLength(MAX_CONTROLLERS, `at most ${MAX_CONTROLLERS} controllers`),
  ),
  wasmModule: v.custom<WebAssembly.Module>(
    (x) => typeof WebAssembly !== 'undefined' && x instanceof WebAssembly.Module,
    'expected a compiled WebAssembly.Module',
  ),
} as const;

export type LiveArg = keyof typeof LIVE_ARGS;

/** `value` as argument `arg` of API call `call`, checked; throws a clear error otherwise. */
export function liveArg<K extends LiveArg>(call: string, arg: string, kind: K, value: unknown): v.InferOutput<(typeof LIVE_ARGS)[K]> {
  const r = v.safeParse(LIVE_ARGS[kind], value);
  if (r.success) return r.output as v.InferOutput<(typeof LIVE_ARGS)[K]>;
  const issue = r.issues[0];
  const path = v.getDotPath(issue);
  throw new Error(`live worker ${call}(${arg}): ${path ? `${path}: ` : ''}${issue.message} (got ${shown(value)})`);
}

function shown(x: unknown): string {
  if (typeof x === 'number') return String(x);
  if (typeof x === 'string') return JSON.stringify(x.length > 40 ? `${x.slice(0, 40)}...` : x);
  if (x === null || x === undefined || typeof x === 'boolean') return String(x);
  return Array.isArray(x) ? `a list of ${x.length}` : typeof x;
}

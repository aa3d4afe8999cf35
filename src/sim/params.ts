/**
 * Simulation parameters: one typed object, every field with its meaning, unit, default and range
 * written once, in SIM_PARAM_SPECS. `defaultSimParams()` is the paper's arachnoid; `ORIGINAL_SIM_PARAMS` is what the
 * original code ran (needed to replay its champions).
 */
export type MassPreset = 'paper' | 'original';
/**
 * Order in which bodies and hinges enter the Bullet world (its solver is order-sensitive):
 * 'json' the order of spider_physics.json (what Arachne did first); 'original' the original
 * code's: bodies alphabetically by name (a std::map), each hinge after its child body.
 */
export type InsertionOrder = 'json' | 'original';
export const INSERTION_ORDERS: readonly InsertionOrder[] = ['json', 'original'];
/**
 * When the spider counts as fallen: 'vital' when a vital part touches the ground (or it tips past
 * fallUpright), which ends a training episode; 'never' as the original's Walking08 (the paper's
 * walking champion: "not punished for touching the ground"), which has no collision check at all.
 * Vital contact is still recorded either way (SpiderWorld.touchedAtTick).
 */
export type FallRule = 'vital' | 'never';
export const FALL_RULES: readonly FallRule[] = ['vital', 'never'];
export const MASS_PRESETS: readonly MassPreset[] = ['paper', 'original'];

/** A parameter that takes one of a few names. */
interface ChoiceSpec<T extends string> { kind: 'choice'; def: T; values: readonly T[] }
/** A number in [min, max] (whole if `integer`), in `unit` ('' for a plain ratio or coefficient). */
interface NumberSpec { kind: 'number'; def: number; unit: string; min: number; max: number; integer: boolean }
type SimParamSpec = ChoiceSpec<string> | NumberSpec;

function choice<T extends string>(def: T, values: readonly T[]): ChoiceSpec<T> {
  return { kind: 'choice', def, values };
}
function real(def: number, unit: string, min: number, max: number): NumberSpec {
  return { kind: 'number', def, unit, min, max, integer: false };
}
function int(def: number, unit: string, min: number, max: number): NumberSpec {
  return { kind: 'number', def, unit, min, max, integer: true };
}

/**
 * Every parameter, once: its meaning (the comment), default, unit and range or names. The
 * SimParams type, defaultSimParams(), the validator and STRING_SIM_KEYS all come from this table,
 * so a parameter cannot be added in one place and forgotten in another. The order is the order of
 * the fields in every params object, and so in the genome files written (keep it).
 */
export const SIM_PARAM_SPECS = {
  /** Body masses: 'paper' (sternum 10, abdomen 8, head 5, others 1 kg; paper 2.1) or 'original' (5, 10, 2.5, 1). */
  massPreset: choice<MassPreset>('paper', MASS_PRESETS),
  /**
   * Insertion order of bodies and hinges (see InsertionOrder). Measured: in the original's order
   * the paper's walker walks 17.6 units in 10 s and its stander stays up 25.8 s; in JSON order they
   * go backwards and fall at 0.5 s. A file that records no order was run in 'json'.
   */
  insertionOrder: choice<InsertionOrder>('json', INSERTION_ORDERS),
  /** What counts as a fall (see FallRule). */
  fallRule: choice<FallRule>('vital', FALL_RULES),
  /**
   * Proportional gain of the joint motors: velocity = gain x (target - angle).
   * The paper's rule is 1. Measured here (25 iterations, JSON order): at gain 1
   * the rest pose sags and collapses ~0.45 s after preparation with either mass
   * preset; at 16 (the preparation's own gain) it stands for 60 s. A controller
   * cannot hold the body up at gain 1, so the default is 16.
   */
  motorGain: real(16, '1/s', 0, 1000),
  /**
   * Clamp on the commanded joint velocity; 0 means no clamp (the original).
   * At gain 16 an unclamped joint is commanded up to ~50 rad/s, and with an
   * impulse cap of 16 per substep (~1900 N m) evolution learns to kick the body
   * 9 units into the air and cartwheel forward. New training runs therefore use
   * TRAINING_SIM_PARAMS (4.8 rad/s).
   */
  maxMotorVelocity: real(0, 'rad/s', 0, 1000),
  /**
   * The spider also counts as fallen when the world y of the sternum's up axis
   * drops below this (0: tipped past 90 degrees, e.g. on its back or
   * cartwheeling in the air with no vital part on the ground). -1 disables it:
   * the paper's rule, a vital part touching the ground, only.
   */
  fallUpright: real(-1, 'world y of the up axis', -1, 1),
  /** Max motor impulse per substep for controlled and held joints. */
  maxMotorImpulse: real(16, 'N m s', 0, 1000),
  /** Gravity along y. */
  gravity: real(-9.81, 'm/s^2', -100, 100),
  /** Control ticks per second. */
  controlHz: int(60, 'Hz', 1, 1000),
  /** Fixed physics substeps per control tick (the default: 1/120 s each). */
  substeps: int(2, 'substeps', 1, 64),
  /** Sequential-impulse solver iterations. */
  solverIterations: int(25, 'iterations', 1, 1000),
  /** Joint error reduction (solver m_erp). */
  jointErp: real(0.8, '', 0, 1),
  /** Global constraint force mixing. */
  globalCfm: real(1e-5, '', 0, 1),
  /** Friction of every spider part and of the ground. */
  friction: real(0.84, '', 0, 10),
  /** Preparation ticks before the controller is asked (the original's 1 s loop runs 61). */
  prepTicks: int(61, 'control ticks', 0, 6000),
  /** Preparation motors: velocity = clamp(rest - angle, +-prepClamp) x prepGain, impulse prepImpulse. */
  prepGain: real(16, '1/s', 0, 1000),
  prepClamp: real(1, 'rad', 0, 100),
  prepImpulse: real(5, 'N m s', 0, 1000),
  /** Held (passive) joints: velocity = clamp(rest - angle, +-heldClamp) x heldGain, impulse maxMotorImpulse. */
  heldGain: real(16, '1/s', 0, 1000),
  heldClamp: real(0.3, 'rad', 0, 100),
  /** Seeded uniform noise on the preparation's rest targets; 0 gives identical starts. */
  restNoise: real(0, 'rad', 0, 1),
} satisfies Record<string, SimParamSpec>;

type SimParamName = keyof typeof SIM_PARAM_SPECS;
type SpecValue<S> = S extends ChoiceSpec<infer T> ? T : number;

/** Every simulation parameter; see SIM_PARAM_SPECS for each one's meaning, unit, default and range. */
export type SimParams = { -readonly [K in SimParamName]: SpecValue<(typeof SIM_PARAM_SPECS)[K]> };

const SPEC_ENTRIES = Object.entries(SIM_PARAM_SPECS) as [SimParamName, SimParamSpec][];

export function defaultSimParams(): SimParams {
  return Object.fromEntries(SPEC_ENTRIES.map(([key, spec]) => [key, spec.def])) as SimParams;
}

/** The original code's settings: its masses, its insertion order and the paper's gain of 1. */
export const ORIGINAL_SIM_PARAMS: Readonly<SimParams> = Object.freeze({
  ...defaultSimParams(),
  massPreset: 'original',
  insertionOrder: 'original',
  motorGain: 1,
});

/**
 * What new training runs use on top of the defaults (recorded in every genome
 * file they write, so files trained before keep their own physics). 4.8 rad/s
 * is the bound the original put on its held joints (0.3 x 16). Measured with
 * the session-1 walkers (trained unclamped): unclamped they throw the sternum
 * to a height of 9.9-10.1 and tumble (up axis to -1.0); clamped, at most 1.5.
 * Tipping past 90 degrees is a fall.
 */
export const JSON_ORDER_TRAINING_SIM_PARAMS: Readonly<Partial<SimParams>> = Object.freeze({
  maxMotorVelocity: 4.8,
  fallUpright: 0,
});

/**
 * Since session 4 new runs also use the original's insertion order. Measured (walk task from
 * NEAT's seed, 60 genomes, 15 generations, 10 s episodes, seeds 1-3): champions of fitness 3.14,
 * 1.80, 2.82 (3.5, 1.8, 3.7 units) in the original order against 1.06, 0.84, 0.89 (1.3, 0.9, 1.1
 * units) in JSON order; and the rest pose stands higher (sternum 0.93 against 0.79 at gain 16).
 * Files trained before record JSON_ORDER_TRAINING_SIM_PARAMS (no insertionOrder: 'json').
 */
export const TRAINING_SIM_PARAMS: Readonly<Partial<SimParams>> = Object.freeze({
  ...JSON_ORDER_TRAINING_SIM_PARAMS,
  insertionOrder: 'original',
});

/** Names of the parameters whose values are strings (for parsers such as `--sim key=value`). */
export const STRING_SIM_KEYS: ReadonlySet<string> = new Set(SPEC_ENTRIES.filter(([, spec]) => spec.kind === 'choice').map(([key]) => key));

/** Checks a partial or full parameter record; returns every error found, not just the first. */
export function validateSimParams(input: unknown): { ok: true; params: SimParams } | { ok: false; errors: string[] } {
  const errors: string[] = [];
  if (typeof input !== 'object' || input === null || Array.isArray(input)) return { ok: false, errors: ['sim params: expected an object'] };
  const params = defaultSimParams() as unknown as Record<string, number | string>;
  for (const [key, value] of Object.entries(input)) {
    // Own keys only: a key such as "constructor" or "__proto__" is unknown, not Object.prototype's.
    const spec: SimParamSpec | undefined = Object.hasOwn(SIM_PARAM_SPECS, key) ? SIM_PARAM_SPECS[key as SimParamName] : undefined;
    const problem = spec ? valueProblem(spec, value) : 'unknown parameter';
    if (problem) errors.push(`sim.${key}: ${problem}`);
    else params[key] = value as number | string;
  }
  return errors.length ? { ok: false, errors } : { ok: true, params: params as unknown as SimParams };
}

/** What is wrong with `value` for a parameter of this spec (null: nothing). */
function valueProblem(spec: SimParamSpec, value: unknown): string | null {
  if (spec.kind === 'choice') {
    return spec.values.includes(value as string) ? null : `expected ${spec.values.map((c) => JSON.stringify(c)).join(' or ')}, got ${JSON.stringify(value)}`;
  }
  if (typeof value !== 'number' || !Number.isFinite(value)) return 'expected a finite number';
  if (value < spec.min || value > spec.max) return `${value} outside [${spec.min}, ${spec.max}]`;
  if (spec.integer && !Number.isInteger(value)) return 'expected an integer';
  return null;
}

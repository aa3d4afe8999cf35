/**
 * Simulation parameters: one typed object, every field with its unit and default.
 * `defaultSimParams()` is the paper's arachnoid; `ORIGINAL_SIM_PARAMS` is what the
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

export interface SimParams {
  /** Body masses: 'paper' (sternum 10, abdomen 8, head 5, others 1 kg; paper 2.1) or 'original' (5, 10, 2.5, 1). @default 'paper' */
  massPreset: MassPreset;
  /**
   * Insertion order of bodies and hinges (see InsertionOrder). Measured: in the original's order
   * the paper's walker walks 17.6 units in 10 s and its stander stays up 25.8 s; in JSON order they
   * go backwards and fall at 0.5 s. A file that records no order was run in 'json'. @default 'json'
   */
  insertionOrder: InsertionOrder;
  /** What counts as a fall (see FallRule). @default 'vital' */
  fallRule: FallRule;
  /**
   * Proportional gain of the joint motors (1/s): velocity = gain x (target - angle).
   * The paper's rule is 1. Measured here (25 iterations, JSON order): at gain 1
   * the rest pose sags and collapses ~0.45 s after preparation with either mass
   * preset; at 16 (the preparation's own gain) it stands for 60 s. A controller
   * cannot hold the body up at gain 1, so the default is 16. @default 16
   */
  motorGain: number;
  /**
   * Clamp on the commanded joint velocity (rad/s); 0 means no clamp (the original).
   * At gain 16 an unclamped joint is commanded up to ~50 rad/s, and with an
   * impulse cap of 16 per substep (~1900 N m) evolution learns to kick the body
   * 9 units into the air and cartwheel forward. New training runs therefore use
   * TRAINING_SIM_PARAMS (4.8 rad/s). @default 0
   */
  maxMotorVelocity: number;
  /**
   * The spider also counts as fallen when the world y of the sternum's up axis
   * drops below this (0: tipped past 90 degrees, e.g. on its back or
   * cartwheeling in the air with no vital part on the ground). -1 disables it:
   * the paper's rule, a vital part touching the ground, only. @default -1
   */
  fallUpright: number;
  /** Max motor impulse per substep for controlled and held joints (N m s). @default 16 */
  maxMotorImpulse: number;
  /** Gravity along y (m/s^2). @default -9.81 */
  gravity: number;
  /** Control ticks per second (Hz). @default 60 */
  controlHz: number;
  /** Fixed physics substeps per control tick. @default 2 (1/120 s each) */
  substeps: number;
  /** Sequential-impulse solver iterations. @default 25 */
  solverIterations: number;
  /** Joint error reduction (solver m_erp). @default 0.8 */
  jointErp: number;
  /** Global constraint force mixing. @default 1e-5 */
  globalCfm: number;
  /** Friction of every spider part and of the ground. @default 0.84 */
  friction: number;
  /** Preparation ticks before the controller is asked (the original's 1 s loop runs 61). @default 61 */
  prepTicks: number;
  /** Preparation motors: velocity = clamp(rest - angle, +-prepClamp) x prepGain, impulse prepImpulse. @default 16, 1, 5 */
  prepGain: number;
  prepClamp: number;
  prepImpulse: number;
  /** Held (passive) joints: velocity = clamp(rest - angle, +-heldClamp) x heldGain, impulse maxMotorImpulse. @default 16, 0.3 */
  heldGain: number;
  heldClamp: number;
  /** Seeded uniform noise on the preparation's rest targets (rad); 0 gives identical starts. @default 0 */
  restNoise: number;
}

export function defaultSimParams(): SimParams {
  return {
    massPreset: 'paper',
    insertionOrder: 'json',
    fallRule: 'vital',
    motorGain: 16,
    maxMotorVelocity: 0,
    fallUpright: -1,
    maxMotorImpulse: 16,
    gravity: -9.81,
    controlHz: 60,
    substeps: 2,
    solverIterations: 25,
    jointErp: 0.8,
    globalCfm: 1e-5,
    friction: 0.84,
    prepTicks: 61,
    prepGain: 16,
    prepClamp: 1,
    prepImpulse: 5,
    heldGain: 16,
    heldClamp: 0.3,
    restNoise: 0,
  };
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

/** The parameters that take one of a few names, and those names; every other parameter is a number in RANGES. */
const CHOICES = { massPreset: ['paper', 'original'], insertionOrder: INSERTION_ORDERS, fallRule: FALL_RULES } as const satisfies Record<string, readonly string[]>;
/** Names of the parameters whose values are strings (for parsers such as `--sim key=value`). */
export const STRING_SIM_KEYS: ReadonlySet<string> = new Set(Object.keys(CHOICES));

const RANGES: Record<Exclude<keyof SimParams, keyof typeof CHOICES>, [number, number]> = {
  motorGain: [0, 1000], maxMotorVelocity: [0, 1000], fallUpright: [-1, 1], maxMotorImpulse: [0, 1000], gravity: [-100, 100],
  controlHz: [1, 1000], substeps: [1, 64], solverIterations: [1, 1000], jointErp: [0, 1],
  globalCfm: [0, 1], friction: [0, 10], prepTicks: [0, 6000], prepGain: [0, 1000], prepClamp: [0, 100],
  prepImpulse: [0, 1000], heldGain: [0, 1000], heldClamp: [0, 100], restNoise: [0, 1],
};
const INTEGER_KEYS = new Set(['controlHz', 'substeps', 'solverIterations', 'prepTicks']);

/** Checks a partial or full parameter record; returns every error found, not just the first. */
export function validateSimParams(input: unknown): { ok: true; params: SimParams } | { ok: false; errors: string[] } {
  const errors: string[] = [];
  if (typeof input !== 'object' || input === null || Array.isArray(input)) return { ok: false, errors: ['sim params: expected an object'] };
  const params = defaultSimParams();
  for (const [key, value] of Object.entries(input)) {
    const choices = (CHOICES as Record<string, readonly string[]>)[key];
    if (choices) {
      if (choices.includes(value as string)) (params as unknown as Record<string, string>)[key] = value as string;
      else errors.push(`sim.${key}: expected ${choices.map((c) => JSON.stringify(c)).join(' or ')}, got ${JSON.stringify(value)}`);
      continue;
    }
    const range = (RANGES as Record<string, [number, number]>)[key];
    if (!range) { errors.push(`sim.${key}: unknown parameter`); continue; }
    if (typeof value !== 'number' || !Number.isFinite(value)) { errors.push(`sim.${key}: expected a finite number`); continue; }
    if (value < range[0] || value > range[1]) { errors.push(`sim.${key}: ${value} outside [${range[0]}, ${range[1]}]`); continue; }
    if (INTEGER_KEYS.has(key) && !Number.isInteger(value)) { errors.push(`sim.${key}: expected an integer`); continue; }
    (params as unknown as Record<string, number>)[key] = value;
  }
  return errors.length ? { ok: false, errors } : { ok: true, params };
}

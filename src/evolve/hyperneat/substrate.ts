/**
 * The paper's HyperNEAT substrate: three 7x8 grids of neurons, inputs at z = -1, hidden at z = 0,
 * outputs at z = +1, sharing one (x, y) layout. Coordinates are exactly the original's
 * (`Experiment::createDefaultSubstrate`, confirmed in champions/*.substrate): the paper's
 * "inputs at z = 1" is a typo in the paper, the code used -1.
 *
 * Columns (x), the same in every row; the sign is the side, |x| runs front (1) to back (0.14):
 *   L1 -1.00  L2 -0.71  L3 -0.42  L4 -0.14  R1 +1.00  R2 +0.71  R3 +0.42  R4 +0.14
 *
 * The 56 slots (index = row * 8 + column; inputs and outputs share the table):
 *
 * | index | row        |   y   | input (sensor)                                 | output (actuator)        |
 * |-------|------------|-------|------------------------------------------------|--------------------------|
 * | 0     | Misc       |  1.00 | sternum attitude (roll about forward), rad     | unused                   |
 * | 1     | Misc       |  1.00 | sternum bank (pitch), rad; about -pi/2 at rest | unused                   |
 * | 2     | Misc       |  1.00 | sternum heading (yaw), rad                     | unused                   |
 * | 3     | Misc       |  1.00 | walk: sin(2t); stand: 1                        | unused                   |
 * | 4-6   | Misc       |  1.00 | walk: previous outputs 4-6; stand: 1           | walk: feedback memory    |
 * | 7     | Misc       |  1.00 | walk: cos(2t); stand: 1                        | unused                   |
 * | 8-15  | Touch      |  0.66 | tarsus ground contact L1..L4, R1..R4 (1/0)     | unused                   |
 * | 16-23 | Femur      | -0.66 | femur angle, normalised to about [-1, 1]       | femur target angle       |
 * | 24-31 | Patella    | -0.33 | patella angle                                  | patella target angle     |
 * | 32-39 | Tarsus     |  0.33 | tarsus angle                                   | tarsus target angle      |
 * | 40-47 | Tibia      |  0.00 | tibia angle                                    | tibia target angle       |
 * | 48-55 | Trochanter | -1.00 | trochanter angle                               | trochanter target angle  |
 *
 * Rows 2..6 follow the original's alphabetical std::map order of the parts, which is why y is not
 * monotonic in the index. Outputs are in (-1, 1); a joint output o maps to the target angle
 * mid + o * halfRange of that joint's effective limits.
 */
import type { ActivationName } from '../genome/genome-types.js';

export const GRID_COLUMNS = 8;
export const GRID_ROWS = 7;
/** Neurons per layer (inputs, hidden and outputs each have one per slot). */
export const SLOT_COUNT = GRID_ROWS * GRID_COLUMNS;

/** x per column, in index order L1..L4, R1..R4. */
export const COLUMN_X: readonly number[] = [-1, -0.71, -0.42, -0.14, 1, 0.71, 0.42, 0.14];
export const COLUMN_NAMES: readonly string[] = ['L1', 'L2', 'L3', 'L4', 'R1', 'R2', 'R3', 'R4'];

/** Rows in index order, with their y. */
export const ROWS: readonly { name: string; y: number }[] = [
  { name: 'misc', y: 1 },
  { name: 'touch', y: 0.66 },
  { name: 'femur', y: -0.66 },
  { name: 'patella', y: -0.33 },
  { name: 'tarsus', y: 0.33 },
  { name: 'tibia', y: 0 },
  { name: 'trochanter', y: -1 },
];

export const LAYER_Z = { input: -1, hidden: 0, output: 1 } as const;
export type Layer = keyof typeof LAYER_Z;

/**
 * MultiNEAT's neuron numbering in the decoded network: [56 inputs][56 outputs][56 hidden].
 * `Output()` reads neurons OUTPUT_OFFSET..OUTPUT_OFFSET+55.
 */
export const INPUT_OFFSET = 0;
export const OUTPUT_OFFSET = SLOT_COUNT;
export const HIDDEN_OFFSET = 2 * SLOT_COUNT;
export const NEURON_COUNT = 3 * SLOT_COUNT;

/** A readable name per slot, e.g. "misc.3", "touch.L1", "femur.R4". */
export const SLOT_NAMES: readonly string[] = ROWS.flatMap((row, r) =>
  COLUMN_NAMES.map((c, k) => (r === 0 ? `misc.${k}` : `${row.name}.${c}`)),
);

/** (x, y) of a slot. */
export function slotXY(slot: number): [number, number] {
  if (!Number.isInteger(slot) || slot < 0 || slot >= SLOT_COUNT) throw new RangeError(`slot ${slot} is not in 0..55`);
  return [COLUMN_X[slot % GRID_COLUMNS], ROWS[Math.floor(slot / GRID_COLUMNS)].y];
}

/** The 56 coordinates of one layer, [x, y, z] per slot (the original's m_*_coords). */
export function layerCoords(layer: Layer): [number, number, number][] {
  const z = LAYER_Z[layer];
  return Array.from({ length: SLOT_COUNT }, (_, s) => [...slotXY(s), z] as [number, number, number]);
}

/**
 * Coordinates of all 168 neurons in MultiNEAT numbering, flat [x0, y0, z0, x1, ...]; the decoder
 * reads these so it never builds arrays per query.
 */
export function neuronCoords(): Float64Array {
  const out = new Float64Array(NEURON_COUNT * 3);
  const layers: [Layer, number][] = [['input', INPUT_OFFSET], ['output', OUTPUT_OFFSET], ['hidden', HIDDEN_OFFSET]];
  for (const [layer, offset] of layers) {
    layerCoords(layer).forEach((c, s) => out.set(c, (offset + s) * 3));
  }
  return out;
}

/** Which candidate links the decoder queries (MultiNEAT's m_allow_* flags). */
export interface ConnectionFlags {
  inputHidden: boolean;
  inputOutput: boolean;
  hiddenHidden: boolean;
  hiddenOutput: boolean;
  outputHidden: boolean;
  outputOutput: boolean;
  /** Self loops on hidden neurons; independent of hiddenHidden, as in MultiNEAT. */
  loopedHidden: boolean;
  /** Self loops on output neurons; independent of outputOutput. */
  loopedOutput: boolean;
}

export interface SubstrateSettings {
  /** Link weight = CPPN weight output x maxWeight (m_max_weight_and_bias). @default 2 (walk), 4 (stand) */
  maxWeight: number;
  /** Activation of hidden neurons, slope 1, no shift. @default 'signed_sigmoid' (walk), 'tanh' (stand) */
  hiddenActivation: ActivationName;
  /** Activation of output neurons. @default as hiddenActivation */
  outputActivation: ActivationName;
  /** @default all true: 112 targets x 168 sources incl. self loops = 18,816 queries */
  links: ConnectionFlags;
  /** Synchronous activation passes per control tick, after a Flush (numActivates). @default 8 */
  passesPerTick: number;
}

/** The original's scheme: every hidden and output neuron queried from all 168 neurons. */
export const ALL_LINKS: Readonly<ConnectionFlags> = Object.freeze({
  inputHidden: true,
  inputOutput: true,
  hiddenHidden: true,
  hiddenOutput: true,
  outputHidden: true,
  outputOutput: true,
  loopedHidden: true,
  loopedOutput: true,
});

export const SUBSTRATE_PASSES = 8;

/** The walking champion's substrate (Walking08). */
export function walkSubstrate(): SubstrateSettings {
  return { maxWeight: 2, hiddenActivation: 'signed_sigmoid', outputActivation: 'signed_sigmoid', links: { ...ALL_LINKS }, passesPerTick: SUBSTRATE_PASSES };
}

/** The standing champion's substrate (Standing0304). */
export function standSubstrate(): SubstrateSettings {
  return { maxWeight: 4, hiddenActivation: 'tanh', outputActivation: 'tanh', links: { ...ALL_LINKS }, passesPerTick: SUBSTRATE_PASSES };
}


/** The number of CPPN queries these flags cause (18,816 for ALL_LINKS). */
export function candidateLinkCount(flags: ConnectionFlags): number {
  const n = SLOT_COUNT;
  const loops = (allowedPair: boolean, looped: boolean): number => (allowedPair ? n * (n - 1) : 0) + (looped ? n : 0);
  return (flags.inputHidden ? n * n : 0) + (flags.inputOutput ? n * n : 0)
    + loops(flags.hiddenHidden, flags.loopedHidden) + (flags.hiddenOutput ? n * n : 0)
    + (flags.outputHidden ? n * n : 0) + loops(flags.outputOutput, flags.loopedOutput);
}

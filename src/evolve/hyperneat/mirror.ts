/**
 * A controller's mirror image: the arachnoid is left-right symmetric (each right leg is its left
 * twin at -x, with the same limits and rest angles, and hinge frames that make the same angle the
 * mirrored motion), so running a controller on the mirrored body state and mirroring its commands
 * back gives the mirrored behaviour: a left turner becomes a right turner.
 *
 * The mirror M, on the 56 inputs and the 56 outputs alike (src/sim/sensors.ts):
 * - every per-leg slot (contacts 8-15, joints 16-55, legs in the order L1..L4, R1..R4) swaps
 *   Li with Ri, sign unchanged;
 * - inputs 0 (attitude, the roll about forward) and 2 (heading) change sign; 1 (the pitch) does not;
 * - 3-7 (clock or constants, feedback) are left alone: the mirror keeps time.
 *
 * Measured, not assumed (scripts/mirror-check.mts): from the rest pose, the first tick's inputs
 * of the mirrored controller are M of the original's to 1e-2 (the rest pose is symmetric to that),
 * and they agree to 4e-2 for 5 ticks, before the run's chaos makes contacts differ. Bullet itself
 * is not exactly symmetric (insertion order), so a mirrored controller is judged by its own runs.
 */
import type { Phenome } from './phenome.js';
import { LEGS } from '../../sim/model.js';
import { FOOT_SLOT, GRID_SIZE } from '../../sim/sensors.js';

/** The slot a slot's value goes to under the mirror (an involution). */
export function mirrorSlot(i: number): number {
  if (i < FOOT_SLOT) return i;
  const k = (i - FOOT_SLOT) % LEGS.length;
  return i - k + ((k + LEGS.length / 2) % LEGS.length);
}

/** mirrorSlot for every slot, computed once: the tick only looks it up. */
const MIRROR = Uint8Array.from({ length: GRID_SIZE }, (_, i) => mirrorSlot(i));

/** Input slots whose sign the mirror flips (a roll and a yaw change sign in a mirror). */
export const MIRROR_NEGATED_INPUTS: readonly number[] = [0, 2];

export class MirroredPhenome implements Phenome {
  private readonly inputs = new Float64Array(GRID_SIZE);
  private readonly outputs = new Float64Array(GRID_SIZE);

  constructor(readonly inner: Phenome) {}

  tick(inputs: Float64Array, outputs: Float64Array): void {
    const mi = this.inputs;
    const mo = this.outputs;
    for (let i = 0; i < GRID_SIZE; i++) mi[MIRROR[i]] = inputs[i];
    for (const i of MIRROR_NEGATED_INPUTS) mi[i] = -inputs[i];
    // The inner controller sees its own last outputs in its own frame (a phenome may keep some).
    for (let i = 0; i < GRID_SIZE; i++) mo[MIRROR[i]] = outputs[i];
    this.inner.tick(mi, mo);
    for (let i = 0; i < GRID_SIZE; i++) outputs[MIRROR[i]] = mo[i];
  }
}

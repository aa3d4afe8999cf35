/**
 * The evolved rhythm of the 'rhythm' IO scheme (sensors.ts): each of the 40 joint outputs gets
 * amplitude x sin(RHYTHM_OMEGA t + phase) added to what the substrate network commands, with the
 * amplitude and phase queried from the same CPPN at the output neuron's own substrate position.
 *
 * Why: the reflex walkers evolved on the original scheme lost the clock inputs (decoded weights
 * of 0), so their gait is a chaotic reflex loop that stops at a roughly constant rate into a stable
 * standing posture (issue 9's diagnosis). A rhythm in the actuators cannot stop, and HyperNEAT
 * still shapes it by geometry: the query is a link from a pattern-generator layer at
 * z = RHYTHM_LAYER_Z directly above each output, (x, y, 2) -> (x, y, 1), so left/right and
 * front/back phase relations come from the CPPN's symmetry like the network's weights do.
 *   CPPN out[0] -> amplitude RHYTHM_MIN + (RHYTHM_MAX - RHYTHM_MIN) x min(1, |out[0]|), in units of
 *                  the joint's half range (the floor keeps the rhythm from being evolved away);
 *   CPPN out[1] -> phase pi x clamp(out[1], -1, 1).
 * The rhythm reads its clock from inputs 3 / 7 (sin / cos of RHYTHM_OMEGA t), so a phenome tick
 * stays a function of its inputs: sin(wt + p) = sin(wt) cos(p) + cos(wt) sin(p).
 */
import type { CompiledCppn } from '../genome/cppn.js';
import type { Phenome } from './phenome.js';
import { JOINT_SLOT } from '../../sim/sensors.js';
import { ACTUATED_JOINTS } from '../../sim/model.js';
import { slotXY, LAYER_Z } from './substrate.js';
import { cos, sin } from '../../core/det-math.js';

export const RHYTHM_LAYER_Z = 2;
export const RHYTHM_MIN = 0.1;
export const RHYTHM_MAX = 0.5;
export const RHYTHM_JOINTS = ACTUATED_JOINTS;

export interface JointRhythm {
  /** Per joint, in units of the joint's half range. */
  amplitude: Float64Array;
  /** Per joint, radians. */
  phase: Float64Array;
}

/** The 40 joints' amplitude and phase from the CPPN (one query each, inputs as the decoder's). */
export function decodeRhythm(cppn: CompiledCppn): JointRhythm {
  const amplitude = new Float64Array(RHYTHM_JOINTS);
  const phase = new Float64Array(RHYTHM_JOINTS);
  const inputs = new Float64Array(cppn.inputCount);
  const out = new Float64Array(cppn.outputCount);
  for (let j = 0; j < RHYTHM_JOINTS; j++) {
    const [x, y] = slotXY(JOINT_SLOT + j);
    inputs.fill(0);
    inputs[0] = x; inputs[1] = y; inputs[2] = RHYTHM_LAYER_Z;
    inputs[3] = x; inputs[4] = y; inputs[5] = LAYER_Z.output;
    inputs[cppn.inputCount - 1] = 1;
    cppn.query(inputs, out);
    const a = Math.min(1, Math.abs(out[0]));
    const p = Math.max(-1, Math.min(1, out[1]));
    if (!Number.isFinite(a) || !Number.isFinite(p)) throw new RangeError(`CPPN gave a non-finite rhythm for joint ${j}`);
    amplitude[j] = RHYTHM_MIN + (RHYTHM_MAX - RHYTHM_MIN) * a;
    phase[j] = Math.PI * p;
  }
  return { amplitude, phase };
}

/** A substrate network with the rhythm added to its joint outputs (clamped to [-1, 1]). */
export class RhythmPhenome implements Phenome {
  private readonly ac: Float64Array;
  private readonly as: Float64Array;
  constructor(readonly inner: Phenome, readonly rhythm: JointRhythm) {
    this.ac = rhythm.amplitude.map((a, j) => a * cos(rhythm.phase[j]));
    this.as = rhythm.amplitude.map((a, j) => a * sin(rhythm.phase[j]));
  }
  tick(inputs: Float64Array, outputs: Float64Array): void {
    this.inner.tick(inputs, outputs);
    const s = inputs[3];
    const c = inputs[7];
    for (let j = 0; j < RHYTHM_JOINTS; j++) {
      const o = outputs[JOINT_SLOT + j] + this.ac[j] * s + this.as[j] * c;
      outputs[JOINT_SLOT + j] = o > 1 ? 1 : o < -1 ? -1 : o;
    }
  }
}

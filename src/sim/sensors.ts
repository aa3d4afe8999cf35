/**
 * The 56-value input grid, built exactly as the original builds it
 * (Walking08.cpp / Standing0304.cpp; original-implementation.md section 3).
 * The vector starts as a copy of the previous tick's 56 network outputs, then
 * these slots are overwritten; whatever is not overwritten feeds back.
 *
 * | index | meaning                                   | range          | unit |
 * |-------|-------------------------------------------|----------------|------|
 * | 0     | sternum attitude (roll about forward z)   | [-pi/2, pi/2]  | rad  |
 * | 1     | sternum bank (pitch); -pi/2 standing level| [-pi, pi]      | rad  |
 * | 2     | sternum heading (yaw about up y)          | [-pi, pi]      | rad  |
 * | 3     | sin(2t) ('sincos') or 1 ('constant')      | [-1, 1]        | -    |
 * | 4-6   | previous outputs 4-6 ('sincos') or 1      | [-1, 1]        | -    |
 * | 7     | cos(2t) ('sincos') or 1 ('constant')      | [-1, 1]        | -    |
 * | 8-15  | tarsus ground contact L1..L4, R1..R4      | {0, 1}         | -    |
 * | 16-23 | femur angle, normalised, L1..R4           | ~[-1, 1]       | -    |
 * | 24-31 | patella angle, normalised                 | ~[-1, 1]       | -    |
 * | 32-39 | tarsus angle, normalised                  | ~[-1, 1]       | -    |
 * | 40-47 | tibia angle, normalised                   | ~[-1, 1]       | -    |
 * | 48-55 | trochanter angle, normalised              | ~[-1, 1]       | -    |
 *
 * t is seconds since the end of preparation as the original counts it: its
 * first control tick sees t = 2/60 (duration is 1/60 after the preparation
 * loop and is advanced before the inputs are read).
 *
 * IO schemes (`Oscillator`, recorded per genome file as controller.oscillator):
 *   'sincos'   Walking08, as above.
 *   'constant' Standing0304, as above.
 *   'rhythm'   Arachne's walkers and turners (input rule 2): slots 3 / 7 are sin / cos of
 *              RHYTHM_OMEGA t, slots 4-6 feed back; the controller adds an evolved per-joint
 *              rhythm to its outputs (evolve/hyperneat/rhythm.ts), which reads its clock from slots 3 / 7.
 *   'steady'   Arachne's standers (input rule 2): slots 3-7 are 1, as 'constant'.
 * Input rule 2 (rhythm, steady) changes two inputs that trapped the original's gaits:
 *   slot 2     heading relative to a frame the control loop keeps (HeadingFrame): 0 when the
 *              controller takes over, following the heading within +-HEADING_RANGE and dragged
 *              along beyond it, so it is continuous and a turner sees a constant, not a jump at pi;
 *   16-55      joint angles normalised without the original's 2 pi wrap (a joint just past its
 *              limit read about -8 there), clamped to +-JOINT_INPUT_CLAMP: continuous at the limits.
 */
import type { SpiderWorld } from './world.js';
import { POSE_FLOATS } from './world.js';
import { asin, atan2, cos, sin } from '../core/det-math.js';

export const GRID_SIZE = 56;
export const JOINT_SLOT = 16;
export const FOOT_SLOT = 8;
export type Oscillator = 'sincos' | 'constant' | 'rhythm' | 'steady';
export const OSCILLATORS: readonly Oscillator[] = ['sincos', 'constant', 'rhythm', 'steady'];
/**
 * Clock of the 'rhythm' scheme (rad/s): 2 pi x 1.2 Hz. Measured: the paper's walker steps at
 * 1.16 Hz (every joint's dominant frequency over 20 s in the original's order), far from its
 * 0.32 Hz sin(2t) input.
 */
export const RHYTHM_OMEGA = 2 * Math.PI * 1.2;
/** Relative heading saturates here (rad); beyond, the frame is dragged along (input rule 2). */
export const HEADING_RANGE = Math.PI / 2;
/** Joint inputs are clamped to +- this under input rule 2. */
export const JOINT_INPUT_CLAMP = 1.5;

/** Whether a scheme uses input rule 2 (relative heading, continuous joint normalisation). */
export function usesInputRule2(o: Oscillator): boolean {
  return o === 'rhythm' || o === 'steady';
}

/** The heading reference of input rule 2; owned by the control loop, reset when a controller takes over. */
export interface HeadingFrame {
  ref: number;
  set: boolean;
}

export interface ObserveOptions {
  oscillator: Oscillator;
  /** Previous tick's 56 outputs (zeros before the first tick). */
  previousOutputs: ArrayLike<number>;
  /** Input rule 2's heading frame (updated here); required by 'rhythm' and 'steady'. */
  headingFrame?: HeadingFrame;
  /** Seconds added to the control time the clock inputs read (ControlLoop.alignClock); default 0. */
  clockShift?: number;
}

/** The clock's angular frequency (rad/s) of a scheme with clock inputs, or null (constant inputs instead). */
export function clockOmega(o: Oscillator): number | null {
  return o === 'sincos' ? 2 : o === 'rhythm' ? RHYTHM_OMEGA : null;
}

/** Seconds since the end of preparation at the current control tick, as the original counts it. */
export function controlTime(world: SpiderWorld): number {
  return (world.controlTicks + 2) / world.params.controlHz;
}

export function observe(world: SpiderWorld, out: Float64Array | Float32Array, opts: ObserveOptions): void {
  const m = world.model;
  for (let i = 0; i < GRID_SIZE; i++) out[i] = opts.previousOutputs[i] ?? 0;
  const pose = world.poses;
  const s = m.sternum * POSE_FLOATS;
  eulerAngles(pose[s + 3], pose[s + 4], pose[s + 5], pose[s + 6], out);
  const osc = opts.oscillator;
  const w = clockOmega(osc);
  if (w !== null) {
    const t = controlTime(world) + (opts.clockShift ?? 0);
    out[3] = sin(w * t);
    out[7] = cos(w * t);
  } else {
    for (let i = 3; i <= 7; i++) out[i] = 1;
  }
  const rule2 = usesInputRule2(osc);
  if (rule2) {
    if (!opts.headingFrame) throw new Error(`observe: the '${osc}' scheme needs a heading frame`);
    out[2] = relativeHeading(out[2], opts.headingFrame);
  }
  const contacts = world.contacts;
  for (let l = 0; l < m.feet.length; l++) out[FOOT_SLOT + l] = contacts[m.feet[l]] !== 0 ? 1 : 0;
  const angles = world.angles;
  for (let j = 0; j < m.actuated.length; j++) {
    const a = angles[m.actuated[j]];
    out[JOINT_SLOT + j] = rule2
      ? continuousJointAngle(a, m.jointLower[j], m.jointUpper[j], m.jointMid[j])
      : normalizeJointAngle(a, m.jointLower[j], m.jointUpper[j], m.jointMid[j]);
  }
}

/** Input rule 2's slot 2: heading relative to the frame, within +-HEADING_RANGE; the frame follows beyond. */
export function relativeHeading(heading: number, frame: HeadingFrame): number {
  if (!frame.set) { frame.ref = heading; frame.set = true; }
  let rel = wrapAngle(heading - frame.ref);
  if (rel > HEADING_RANGE || rel < -HEADING_RANGE) {
    rel = rel > 0 ? HEADING_RANGE : -HEADING_RANGE;
    frame.ref = wrapAngle(heading - rel);
  }
  return rel;
}

/** Input rule 2's joint input: the original's piecewise-linear map without its 2 pi wrap, clamped. */
export function continuousJointAngle(angle: number, lo: number, hi: number, mid: number): number {
  const v = angle >= mid ? (angle - mid) / (hi - mid) : -(angle - mid) / (lo - mid);
  return v > JOINT_INPUT_CLAMP ? JOINT_INPUT_CLAMP : v < -JOINT_INPUT_CLAMP ? -JOINT_INPUT_CLAMP : v;
}

function wrapAngle(a: number): number {
  const twoPi = 2 * Math.PI;
  let x = a % twoPi;
  if (x > Math.PI) x -= twoPi;
  else if (x < -Math.PI) x += twoPi;
  return x;
}

/** ExpUtil::normalizeAngle: wrap into [lo, hi] by 2 pi, then piecewise-linear to [-1, 1]. */
export function normalizeJointAngle(angle: number, lo: number, hi: number, mid: number): number {
  let a = angle;
  if (a < lo) a += 2 * Math.PI;
  if (a > hi) a -= 2 * Math.PI;
  return a >= mid ? (a - mid) / (hi - mid) : -(a - mid) / (lo - mid);
}

/**
 * ExpUtil::getEulerAngles (euclideanspace heading/attitude/bank) of a quaternion
 * (x, y, z, w): out[0] attitude, out[1] bank, out[2] heading, in radians.
 */
export function eulerAngles(x: number, y: number, z: number, w: number, out: Float64Array | Float32Array | number[]): void {
  const test = x * y + z * w;
  if (test > 0.499) {
    out[0] = Math.PI / 2; out[1] = 0; out[2] = 2 * atan2(x, w);
    return;
  }
  if (test < -0.499) {
    out[0] = -Math.PI / 2; out[1] = 0; out[2] = -2 * atan2(x, w);
    return;
  }
  out[0] = asin(2 * test);
  out[1] = atan2(2 * x * w - 2 * y * z, -x * x + y * y - z * z + w * w);
  out[2] = atan2(2 * y * w - 2 * x * z, x * x - y * y - z * z + w * w);
}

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
 */
import type { SpiderWorld } from './world.js';
import { POSE_FLOATS } from './world.js';

export const GRID_SIZE = 56;
export const JOINT_SLOT = 16;
export const FOOT_SLOT = 8;
export type Oscillator = 'sincos' | 'constant';

export interface ObserveOptions {
  oscillator: Oscillator;
  /** Previous tick's 56 outputs (zeros before the first tick). */
  previousOutputs: ArrayLike<number>;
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
  if (opts.oscillator === 'sincos') {
    const t = controlTime(world);
    out[3] = Math.sin(2 * t);
    out[7] = Math.cos(2 * t);
  } else {
    for (let i = 3; i <= 7; i++) out[i] = 1;
  }
  const contacts = world.contacts;
  for (let l = 0; l < m.feet.length; l++) out[FOOT_SLOT + l] = contacts[m.feet[l]] !== 0 ? 1 : 0;
  const angles = world.angles;
  for (let j = 0; j < m.actuated.length; j++) {
    out[JOINT_SLOT + j] = normalizeJointAngle(angles[m.actuated[j]], m.jointLower[j], m.jointUpper[j], m.jointMid[j]);
  }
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
    out[0] = Math.PI / 2; out[1] = 0; out[2] = 2 * Math.atan2(x, w);
    return;
  }
  if (test < -0.499) {
    out[0] = -Math.PI / 2; out[1] = 0; out[2] = -2 * Math.atan2(x, w);
    return;
  }
  out[0] = Math.asin(2 * test);
  out[1] = Math.atan2(2 * x * w - 2 * y * z, -x * x + y * y - z * z + w * w);
  out[2] = Math.atan2(2 * y * w - 2 * x * z, x * x - y * y - z * z + w * w);
}

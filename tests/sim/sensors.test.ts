/**
 * The 56-slot input grid (src/sim/sensors.ts) checked slot by slot on a real SpiderWorld, each
 * against an expectation computed here another way: the sternum's Euler angles from its rotation
 * matrix (not the quaternion formulas sensors.ts uses), foot contact from the tarsus box's lowest
 * corner above the ground plane (not Bullet's manifolds), joint angles from the two bodies' poses
 * and the hinge frames by Bullet's getHingeAngle formula (not Bullet's own call), normalised with
 * the paper's Table 1 limits in degrees, and the slot layout typed out from the table in the
 * sensors.ts header (not the model's index tables).
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';
import type { AmmoModule } from '../../src/sim/ammo-types.js';
import { POSE_FLOATS, SpiderWorld } from '../../src/sim/world.js';
import { GRID_SIZE, eulerAngles, normalizeJointAngle, observe, type Oscillator } from '../../src/sim/sensors.js';

const DEG = Math.PI / 180;
/** The sensors.ts table: slot -> meaning. */
const LEG_ORDER = ['L1', 'L2', 'L3', 'L4', 'R1', 'R2', 'R3', 'R4'];
const JOINT_BLOCKS: [number, string][] = [[16, 'Femur'], [24, 'Patella'], [32, 'Tarsus'], [40, 'Tibia'], [48, 'Trochanter']];
/** The paper's Table 1, degrees [lower, upper] (see tests/sim/model.test.ts). */
const TABLE_1: Record<string, [number, number]> = {
  Trochanter: [-60, 60], Femur: [-20, 60], Patella: [-100, 5], Tibia: [-100, 5], Tarsus: [-35, 35],
};
const SENTINEL = 123.25;

type Mat = number[][];

/** Rotation matrix of a unit quaternion (x, y, z, w), rows. */
function matrix(x: number, y: number, z: number, w: number): Mat {
  return [
    [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
  ];
}
const mul = (a: Mat, b: readonly (readonly number[])[]): Mat => a.map((r) => [0, 1, 2].map((j) => r[0] * b[0][j] + r[1] * b[1][j] + r[2] * b[2][j]));
const column = (a: Mat, j: number): number[] => [a[0][j], a[1][j], a[2][j]];
const dot = (a: number[], b: number[]): number => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

/**
 * euclideanspace.com's matrix-to-Euler (heading about y, attitude about z, bank about x, applied
 * heading first): [attitude, bank, heading], the order of slots 0-2.
 */
function eulerFromMatrix(m: Mat): [number, number, number] {
  if (m[1][0] > 0.998) return [Math.PI / 2, 0, Math.atan2(m[0][2], m[2][2])];
  if (m[1][0] < -0.998) return [-Math.PI / 2, 0, Math.atan2(m[0][2], m[2][2])];
  return [Math.asin(m[1][0]), Math.atan2(-m[1][2], m[1][1]), Math.atan2(-m[2][0], m[0][0])];
}

/** Quaternion (x, y, z, w) of heading h about y, then attitude a about z, then bank b about x: q = qy qz qx. */
function fromEuler(h: number, a: number, b: number): [number, number, number, number] {
  const qm = (p: number[], q: number[]): number[] => [ // Hamilton product, (x, y, z, w)
    p[3] * q[0] + p[0] * q[3] + p[1] * q[2] - p[2] * q[1],
    p[3] * q[1] - p[0] * q[2] + p[1] * q[3] + p[2] * q[0],
    p[3] * q[2] + p[0] * q[1] - p[1] * q[0] + p[2] * q[3],
    p[3] * q[3] - p[0] * q[0] - p[1] * q[1] - p[2] * q[2],
  ];
  const q = qm(qm([0, Math.sin(h / 2), 0, Math.cos(h / 2)], [0, 0, Math.sin(a / 2), Math.cos(a / 2)]), [Math.sin(b / 2), 0, 0, Math.cos(b / 2)]);
  return q as [number, number, number, number];
}

/** ExpUtil::normalizeAngle as the original describes it: wrap by 2 pi once each way, then [lo, mid, hi] -> [-1, 0, 1]. */
function expectedNormalized(angle: number, loDeg: number, hiDeg: number): number {
  const lo = loDeg * DEG;
  const hi = hiDeg * DEG;
  const mid = (lo + hi) / 2;
  let a = angle;
  if (a < lo) a += 2 * Math.PI;
  if (a > hi) a -= 2 * Math.PI;
  return (a - mid) / ((hi - lo) / 2); // both sides of the middle span half the range
}

let ammo: AmmoModule;
beforeAll(async () => { ammo = await loadAmmoNode(); });

describe('normalizeJointAngle', () => {
  it('maps lower, middle and upper limit to -1, 0, 1, linearly on each side', () => {
    const [lo, hi] = [-100 * DEG, 5 * DEG];
    const mid = (lo + hi) / 2;
    expect(normalizeJointAngle(lo, lo, hi, mid)).toBeCloseTo(-1, 15);
    expect(normalizeJointAngle(mid, lo, hi, mid)).toBe(0);
    expect(normalizeJointAngle(hi, lo, hi, mid)).toBeCloseTo(1, 15);
    expect(normalizeJointAngle(0, lo, hi, mid)).toBeCloseTo((0 - mid) / (hi - mid), 15);
    expect(normalizeJointAngle(-75 * DEG, lo, hi, mid)).toBeCloseTo(-(27.5 / 52.5), 14);
    // An asymmetric range around the middle: the two sides have their own scale (here the same half range).
    const [l2, h2, m2] = [-20 * DEG, 60 * DEG, 20 * DEG];
    expect(normalizeJointAngle(0, l2, h2, m2)).toBeCloseTo(-0.5, 15);
    expect(normalizeJointAngle(40 * DEG, l2, h2, m2)).toBeCloseTo(0.5, 15);
  });

  it('wraps an angle given a turn away back into the range', () => {
    const [lo, hi, mid] = [-60 * DEG, 60 * DEG, 0];
    for (const a of [-59, -30, 0, 12, 59].map((d) => d * DEG)) {
      const want = a / (60 * DEG);
      expect(normalizeJointAngle(a + 2 * Math.PI, lo, hi, mid)).toBeCloseTo(want, 12);
      expect(normalizeJointAngle(a - 2 * Math.PI, lo, hi, mid)).toBeCloseTo(want, 12);
    }
    // Past the upper limit (a limit overshoot) it wraps to far below the range, as the original's does.
    expect(normalizeJointAngle(70 * DEG, lo, hi, mid)).toBeCloseTo(-290 / 60, 12);
  });
});

describe('eulerAngles', () => {
  it('recovers heading (about up y), attitude (about z), bank (about x) into out[2], out[0], out[1]', () => {
    const out = [0, 0, 0];
    for (const [h, a, b] of [[0.3, 0, 0], [0, 0.4, 0], [0, 0, -0.7], [2.5, -0.6, 1.2], [-3, 1.1, -2.9], [1, 0.2, -Math.PI / 2]]) {
      eulerAngles(...fromEuler(h, a, b), out);
      expect(out[0]).toBeCloseTo(a, 12);
      expect(out[1]).toBeCloseTo(b, 12);
      expect(out[2]).toBeCloseTo(h, 12);
      // The same from the rotation matrix.
      const m = eulerFromMatrix(matrix(...fromEuler(h, a, b)));
      expect(m[0]).toBeCloseTo(a, 12);
      expect(m[1]).toBeCloseTo(b, 12);
      expect(m[2]).toBeCloseTo(h, 12);
    }
  });

  it('at the poles (attitude +-90 degrees) puts all of heading and bank into heading', () => {
    const out = [0, 0, 0];
    eulerAngles(...fromEuler(0.5, Math.PI / 2, 0), out);
    expect(out[0]).toBeCloseTo(Math.PI / 2, 12);
    expect(out[1]).toBe(0);
    expect(out[2]).toBeCloseTo(0.5, 12);
    eulerAngles(...fromEuler(-0.25, -Math.PI / 2, 0), out);
    expect(out[0]).toBeCloseTo(-Math.PI / 2, 12);
    expect(out[1]).toBe(0);
    expect(out[2]).toBeCloseTo(-0.25, 12);
  });
});

describe('observe() on a real SpiderWorld', () => {
  /** Checks every slot of one observation against the expectations computed here. */
  function checkGrid(world: SpiderWorld, controlTicks: number, oscillator: Oscillator, seen: { grids: number; touching: number; lifted: number; joints: number; atUpperLimit: number }): Float64Array {
    const out = new Float64Array(GRID_SIZE);
    observe(world, out, { oscillator, previousOutputs: new Float64Array(GRID_SIZE).fill(SENTINEL) });
    seen.grids++;
    const m = world.model;
    const pose = world.poses;
    const body = (name: string): number => {
      const i = m.bodies.findIndex((b) => b.name === name);
      expect(i, name).toBeGreaterThanOrEqual(0);
      return i;
    };
    const rotation = (b: number): Mat => {
      const s = b * POSE_FLOATS;
      return matrix(pose[s + 3], pose[s + 4], pose[s + 5], pose[s + 6]);
    };

    // 0-2: the sternum's attitude, bank, heading (float32 quaternion: 1e-5).
    const euler = eulerFromMatrix(rotation(body('Sternum')));
    for (let k = 0; k < 3; k++) expect(out[k], `slot ${k}`).toBeCloseTo(euler[k], 5);

    // 3 and 7: sin(2t), cos(2t) at t = (control ticks + 2) / 60; or 1. 4-6: the previous outputs, or 1.
    const t = (controlTicks + 2) / 60;
    expect(out[3]).toBeCloseTo(oscillator === 'sincos' ? Math.sin(2 * t) : 1, 14);
    expect(out[7]).toBeCloseTo(oscillator === 'sincos' ? Math.cos(2 * t) : 1, 14);
    for (const k of [4, 5, 6]) expect(out[k]).toBe(oscillator === 'sincos' ? SENTINEL : 1);
    // Nothing else keeps the previous output.
    for (let k = 0; k < GRID_SIZE; k++) if (k < 4 || k > 6) expect(out[k], `slot ${k}`).not.toBe(SENTINEL);

    // 8-15: ground contact of tarsus L1..R4, against the height of the tarsus box's lowest corner above
    // the plane y = 0. Bullet finds contacts at the start of the tick's last substep, before the bodies
    // move by their (final) velocities for one substep: so the corners are taken back by that much, and
    // only clear cases are judged: above 3 cm is no contact, into the ground by 1 mm is contact.
    const dt = 1 / (world.params.controlHz * world.params.substeps);
    LEG_ORDER.forEach((leg, l) => {
      const b = body(`Tarsus${leg}`);
      const shape = m.bodies[b].shape;
      if (shape.type !== 'box') throw new Error('tarsus is a box');
      const r = rotation(b);
      const vel = world.velocities.subarray(6 * b, 6 * b + 6);
      let lowest = Infinity;
      for (const sx of [-1, 1]) for (const sy of [-1, 1]) for (const sz of [-1, 1]) {
        const local = [sx * shape.halfExtents[0], sy * shape.halfExtents[1], sz * shape.halfExtents[2]];
        const [rx, ry, rz] = [0, 1, 2].map((i) => dot(r[i], local));
        const vy = vel[1] + vel[5] * rx - vel[3] * rz; // y of v + omega x r
        lowest = Math.min(lowest, pose[b * POSE_FLOATS + 1] + ry - vy * dt);
      }
      expect([0, 1]).toContain(out[8 + l]);
      if (lowest > 0.03) { expect(out[8 + l], `slot ${8 + l}, ${leg} ${lowest.toFixed(3)} above`).toBe(0); seen.lifted++; }
      if (lowest < -0.001) { expect(out[8 + l], `slot ${8 + l}, ${leg} ${lowest.toFixed(3)} below`).toBe(1); seen.touching++; }
    });

    // 16-55: joint angles from the poses: angle = atan2(swingB . refA0, swingB . refA1) with refA0/1 the
    // hinge frame's x/y axes on the child and swingB the frame's y axis on the parent (getHingeAngle).
    for (const [start, kind] of JOINT_BLOCKS) {
      LEG_ORDER.forEach((leg, l) => {
        const slot = start + l;
        const h = m.hinges.findIndex((x) => x.bodyA === kind + leg);
        const hd = m.hinges[h];
        const ra = mul(rotation(body(hd.bodyA)), hd.frameA.basisRows);
        const rb = mul(rotation(body(hd.bodyB)), hd.frameB.basisRows);
        const swing = column(rb, 1);
        const angle = Math.atan2(dot(swing, column(ra, 0)), dot(swing, column(ra, 1)));
        const [lo, hi] = TABLE_1[kind];
        const label = `slot ${slot} (${kind}${leg}, ${(angle / DEG).toFixed(4)} deg)`;
        seen.joints++;
        if (Math.abs(angle - hi * DEG) < 1e-4) {
          // At the upper limit the original's wrap jumps (see normalizeJointAngle), and float32 decides the side.
          const sides = [expectedNormalized(hi * DEG - 1e-9, lo, hi), expectedNormalized(hi * DEG + 1e-9, lo, hi)];
          expect(Math.min(...sides.map((v) => Math.abs(out[slot] - v))), label).toBeLessThan(1e-3);
          seen.atUpperLimit++;
          return;
        }
        expect(out[slot], label).toBeCloseTo(expectedNormalized(angle, lo, hi), 4);
      });
    }
    return out;
  }

  it('standing after the preparation, lifting legs, then flailing: every slot as expected', () => {
    const world = new SpiderWorld(ammo);
    const seen = { grids: 0, touching: 0, lifted: 0, joints: 0, atUpperLimit: 0 };
    try {
      world.reset(1);
      checkGrid(world, 0, 'sincos', seen); // before any tick: t counts as at the first control tick
      world.prepare();
      const standing = checkGrid(world, 0, 'sincos', seen);
      // Standing level: bank -pi/2 (the model's local z is up), little attitude, heading about 0; all feet down.
      expect(standing[1]).toBeCloseTo(-Math.PI / 2, 0);
      expect(Math.abs(standing[0])).toBeLessThan(0.1);
      expect(Math.abs(standing[2])).toBeLessThan(0.1);
      expect(Array.from(standing.slice(8, 16))).toEqual([1, 1, 1, 1, 1, 1, 1, 1]);
      checkGrid(world, 0, 'constant', seen);
      const m = world.model;
      const hold = Float64Array.from(m.actuated, (h, j) => (m.restRad[h] - m.jointMid[j]) / m.jointHalf[j]);
      let ticks = 0;
      for (let k = 0; k < 40; k++) {
        hold[0] = -1; hold[3] = 1; // femur L1 down, femur L4 up: the body tilts and some feet leave the ground
        world.step(hold);
        ticks++;
        if (k % 5 === 4) checkGrid(world, ticks, k % 10 === 4 ? 'sincos' : 'constant', seen);
      }
      for (let k = 0; k < 60; k++) {
        world.step(Float64Array.from({ length: 40 }, (_, j) => Math.sin(k / 10 + j)));
        ticks++;
        if (k % 10 === 9) checkGrid(world, ticks, 'sincos', seen);
      }
    } finally {
      world.dispose();
    }
    // The clear cases covered both contact states, and every joint of every grid was compared.
    console.log(`sensors: ${seen.grids} grids; ${seen.touching} feet clearly down, ${seen.lifted} clearly up; ${seen.atUpperLimit} joints at an upper limit`);
    expect(seen.grids).toBe(17);
    expect(seen.touching).toBeGreaterThan(10);
    expect(seen.lifted).toBeGreaterThan(10);
    expect(seen.joints).toBe(40 * seen.grids);
  });

  it('upside down: bank +pi/2, heading pi, and no foot on the ground', () => {
    const world = new SpiderWorld(ammo);
    const seen = { grids: 0, touching: 0, lifted: 0, joints: 0, atUpperLimit: 0 };
    try {
      world.reset(1, { upsideDown: true });
      world.prepare();
      const out = checkGrid(world, 0, 'sincos', seen);
      expect(out[1]).toBeCloseTo(Math.PI / 2, 0);
      expect(Math.abs(Math.abs(out[2]) - Math.PI)).toBeLessThan(0.1);
      expect(Array.from(out.slice(8, 16))).toEqual([0, 0, 0, 0, 0, 0, 0, 0]);
    } finally {
      world.dispose();
    }
  });

  it('writes a Float32Array grid as the float32 of the same values', () => {
    const world = new SpiderWorld(ammo);
    try {
      world.reset(3);
      world.prepare();
      const prev = Array.from({ length: GRID_SIZE }, (_, i) => i / 7);
      const a = new Float64Array(GRID_SIZE);
      const b = new Float32Array(GRID_SIZE);
      observe(world, a, { oscillator: 'sincos', previousOutputs: prev });
      observe(world, b, { oscillator: 'sincos', previousOutputs: prev });
      expect(Array.from(b)).toEqual(Array.from(a, Math.fround));
    } finally {
      world.dispose();
    }
  });
});

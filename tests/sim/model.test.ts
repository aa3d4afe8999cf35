/**
 * The arachnoid model: 45 bodies, 44 hinges, 40 actuated joints (5 per leg,
 * 8 legs) with the limits of the paper's Table 1, 4 held joints; and Bullet
 * enforces exactly the limits the model reports (btAngularLimit's float32
 * normalisation, checked on a real hinge of our build).
 */
import { describe, expect, it, beforeAll } from 'vitest';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';
import type { AmmoModule } from '../../src/sim/ammo-types.js';
import { createSpiderModel, JOINT_KINDS, LEGS } from '../../src/sim/model.js';
import { readOriginal } from '../fixtures/original.js';

/**
 * Table 1 of the paper ("Limits of the joints of the character's legs in
 * degrees"). Its header reads "Upper limit, Lower limit", but every row lists
 * the smaller value first, so the columns are read as [lower, upper].
 */
const TABLE_1: Record<(typeof JOINT_KINDS)[number], [number, number]> = {
  Trochanter: [-60, 60],
  Femur: [-20, 60],
  Patella: [-100, 5],
  Tibia: [-100, 5],
  Tarsus: [-35, 35],
};
const DEG = 180 / Math.PI;

let ammo: AmmoModule;
beforeAll(async () => {
  ammo = await loadAmmoNode();
});

describe('arachnoid model', () => {
  const m = createSpiderModel('paper');

  it('has 45 bodies, 44 hinges, 40 actuated and 4 held joints', () => {
    expect(m.bodies).toHaveLength(45);
    expect(m.hinges).toHaveLength(44);
    expect(m.actuated).toHaveLength(40);
    expect(new Set(m.actuated).size).toBe(40);
    expect(m.held).toHaveLength(4);
    expect(m.hinges.filter((h) => h.active)).toHaveLength(40);
    expect(new Set(m.bodies.map((b) => b.name)).size).toBe(45);
    // Every hinge joins two distinct bodies of the model.
    for (const [a, b] of m.hingeBodies) expect(a).not.toBe(b);
  });

  it('has the paper masses: sternum 10, abdomen 8, head 5, every other part 1', () => {
    const mass = (n: string): number => m.bodies.find((b) => b.name === n)!.mass;
    expect([mass('Sternum'), mass('Abdomin'), mass('Eye')]).toEqual([10, 8, 5]);
    expect(m.bodies.filter((b) => !['Sternum', 'Abdomin', 'Eye'].includes(b.name)).every((b) => b.mass === 1)).toBe(true);
  });

  it("gives every actuated joint the limits of the paper's Table 1", () => {
    for (let k = 0; k < JOINT_KINDS.length; k++) {
      for (let l = 0; l < LEGS.length; l++) {
        const j = k * LEGS.length + l;
        const h = m.hinges[m.actuated[j]];
        expect(h.bodyA).toBe(JOINT_KINDS[k] + LEGS[l]);
        expect(h.limitEffective).toBe(true);
        const [lo, hi] = TABLE_1[JOINT_KINDS[k]];
        expect(h.lowerRad * DEG).toBeCloseTo(lo, 4);
        expect(h.upperRad * DEG).toBeCloseTo(hi, 4);
        expect(m.jointLower[j] * DEG).toBeCloseTo(lo, 4);
        expect(m.jointUpper[j] * DEG).toBeCloseTo(hi, 4);
        expect(m.jointMid[j]).toBeCloseTo((m.jointLower[j] + m.jointUpper[j]) / 2, 9);
        expect(m.jointHalf[j]).toBeCloseTo((m.jointUpper[j] - m.jointLower[j]) / 2, 9);
        // The rest angle lies inside the limits.
        expect(m.restRad[m.actuated[j]]).toBeGreaterThanOrEqual(m.jointLower[j]);
        expect(m.restRad[m.actuated[j]]).toBeLessThanOrEqual(m.jointUpper[j]);
      }
    }
  });

  it('uses the table as printed in the paper (tests/fixtures/original/paper-table-1.txt)', () => {
    const text = readOriginal('paper-table-1.txt');
    expect(text.startsWith('Table 1. Limits of the joints')).toBe(true);
    for (const kind of JOINT_KINDS) {
      const row = new RegExp(`^${kind}\\s+(-?\\d+)\\s+(-?\\d+)\\s*$`, 'm').exec(text);
      expect(row, kind).not.toBeNull();
      expect([Number(row![1]), Number(row![2])]).toEqual(TABLE_1[kind]);
    }
  });

  it('reports the limits that Bullet enforces', () => {
    const A = ammo as unknown as Record<string, new (...args: unknown[]) => Record<string, (...a: unknown[]) => number>> & { destroy(o: unknown): void };
    const shape = new A.btSphereShape(0.1);
    const inertia = new A.btVector3(1, 1, 1);
    const t = new A.btTransform();
    t.setIdentity();
    const mk = (): [unknown, unknown] => {
      const ms = new A.btDefaultMotionState(t);
      const ci = new A.btRigidBodyConstructionInfo(1, ms, shape, inertia);
      const rb = new A.btRigidBody(ci);
      A.destroy(ci);
      return [rb, ms];
    };
    const [a, ma] = mk();
    const [b, mb] = mk();
    for (let j = 0; j < m.actuated.length; j++) {
      const h = m.hinges[m.actuated[j]];
      const c = new A.btHingeConstraint(a, b, t, t, false);
      c.setLimit(h.lowerRad, h.upperRad, h.softness, h.biasFactor, h.relaxation);
      expect(c.hasLimit()).toBeTruthy();
      expect(c.getLowerLimit()).toBe(m.jointLower[j]);
      expect(c.getUpperLimit()).toBe(m.jointUpper[j]);
      A.destroy(c);
    }
    for (const o of [a, b, ma, mb, t, inertia, shape]) A.destroy(o);
  });
});

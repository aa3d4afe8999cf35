/**
 * Joint limits. An action of +1 / -1 targets the upper / lower limit (mid +-
 * halfRange); the hinge limit (softness 0.9, bias 0.3, relaxation 1, as the
 * model has them) must stop the joint there.
 *
 * 1. Each actuated joint alone: its two bodies with the model's shapes, masses,
 *    frames and limit, the parent fixed, no gravity, no collisions, driven by
 *    SpiderWorld's law (velocity = gain x (target - angle), max impulse 16 per
 *    substep, 2 substeps of 1/120 s). It reaches the limit within REACH_TOL
 *    inside 1 s and never passes it by more than FREE_TOL.
 *    Measured here: worst overshoot 0.000 deg; all within 0.5 deg by tick 18 (0.3 s).
 * 2. Each actuated joint driven alone in the standing spider (gravity, ground,
 *    the other legs holding the rest pose): it never passes its limit by more
 *    than LOADED_TOL. Measured: worst 2.05 deg (a patella pressed by the body's
 *    weight; Bullet's limits are soft). Many joints cannot reach their limit
 *    there (a leg pushing into the ground, a trochanter blocked by the next
 *    leg), so reaching is checked in part 1. Driving all eight legs' femurs
 *    down at once overshoots by ~17 deg under the whole body weight: the limit
 *    is a soft constraint, not a hard stop, which this test does not hide.
 */
import { describe, expect, it, beforeAll } from 'vitest';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';
import type { AmmoModule, AmmoObject } from '../../src/sim/ammo-types.js';
import { SpiderWorld } from '../../src/sim/world.js';
import { createSpiderModel } from '../../src/sim/model.js';
import type { FrameData, ShapeData } from '../../src/sim/model-types.js';
import { defaultSimParams } from '../../src/sim/params.js';
import { restPoseActions } from '../../src/sim/rest-pose.js';
import { makeDynamicsWorld, makeShape, makeTransform } from '../../src/sim/ammo-objects.js';

const DEG = Math.PI / 180;
const REACH_TOL = 0.5 * DEG;
const FREE_TOL = 0.5 * DEG;
const LOADED_TOL = 3 * DEG;

let ammo: AmmoModule;
beforeAll(async () => {
  ammo = await loadAmmoNode();
});

// eslint-disable-next-line @typescript-eslint/no-explicit-any
type Any = any;

/** One hinge of the model in a world of its own: returns the angle trace while driven toward `dir` x limit. */
function isolatedJoint(j: number, dir: 1 | -1, ticks: number): number[] {
  const A = ammo as Any;
  const m = createSpiderModel('paper');
  const p = defaultSimParams();
  const h = m.actuated[j];
  const hinge = m.hinges[h];
  const [ci, pi] = m.hingeBodies[h];
  const own: AmmoObject[] = [];
  const keep = <T extends AmmoObject>(o: T): T => (own.push(o), o);
  const world = makeDynamicsWorld(A, p, 0, own) as Any; // no gravity: the joint alone
  const transform = (f: FrameData): Any => makeTransform(A, f);
  const shape = (sd: ShapeData): Any => makeShape(A, sd);
  const body = (index: number, mass: number): Any => {
    const b = m.bodies[index];
    const s = keep(shape(b.shape));
    const t = transform(b);
    const motion = keep(new A.btDefaultMotionState(t));
    A.destroy(t);
    const inertia = new A.btVector3(0, 0, 0);
    if (mass > 0) s.calculateLocalInertia(mass, inertia);
    const cinfo = new A.btRigidBodyConstructionInfo(mass, motion, s, inertia);
    const rb = keep(new A.btRigidBody(cinfo));
    A.destroy(cinfo);
    A.destroy(inertia);
    rb.setActivationState(4);
    world.addRigidBody(rb, 1, 0); // collides with nothing
    return rb;
  };
  const child = body(ci, m.bodies[ci].mass);
  const parent = body(pi, 0);
  const ta = transform(hinge.frameA);
  const tb = transform(hinge.frameB);
  const c = keep(new A.btHingeConstraint(child, parent, ta, tb, false));
  A.destroy(ta);
  A.destroy(tb);
  c.setLimit(hinge.lowerRad, hinge.upperRad, hinge.softness, hinge.biasFactor, hinge.relaxation);
  world.addConstraint(c, false);
  const target = m.jointMid[j] + dir * m.jointHalf[j];
  const trace: number[] = [];
  const dt = 1 / (p.controlHz * p.substeps);
  for (let t = 0; t < ticks; t++) {
    c.enableAngularMotor(true, Math.fround(p.motorGain * (target - c.getHingeAngle())), p.maxMotorImpulse);
    for (let k = 0; k < p.substeps; k++) world.stepSimulation(dt, 0, dt);
    trace.push(c.getHingeAngle());
  }
  world.removeConstraint(c);
  world.removeRigidBody(child);
  world.removeRigidBody(parent);
  for (let i = own.length - 1; i >= 0; i--) A.destroy(own[i]);
  return trace;
}

describe('joint limits', () => {
  it('each joint alone reaches its limit at +1 and -1 and does not pass it', () => {
    const m = createSpiderModel('paper');
    let worstOver = -Infinity;
    let worstReach = 0;
    for (let j = 0; j < m.actuated.length; j++) {
      for (const dir of [1, -1] as const) {
        const limit = dir > 0 ? m.jointUpper[j] : m.jointLower[j];
        const trace = isolatedJoint(j, dir, 60);
        const over = Math.max(...trace.map((a) => dir * (a - limit)));
        const reachedAt = trace.findIndex((a) => Math.abs(a - limit) <= REACH_TOL);
        const settled = trace.slice(-10).every((a) => Math.abs(a - limit) <= REACH_TOL);
        worstOver = Math.max(worstOver, over);
        worstReach = Math.max(worstReach, reachedAt < 0 ? Infinity : reachedAt + 1);
        expect(reachedAt, `joint ${j} at ${dir}`).toBeGreaterThanOrEqual(0);
        expect(settled, `joint ${j} at ${dir} stays at its limit`).toBe(true);
        expect(over, `joint ${j} at ${dir}`).toBeLessThanOrEqual(FREE_TOL);
      }
    }
    console.log(`isolated joints: worst overshoot ${(worstOver / DEG).toFixed(3)} deg, all within ${REACH_TOL / DEG} deg by tick ${worstReach}`);
  });

  it('in the standing spider, no joint driven alone passes its limit by more than 3 deg', () => {
    const w = new SpiderWorld(ammo);
    const m = w.model;
    let worst = -Infinity;
    let worstAt = '';
    let reached = 0;
    try {
      for (let j = 0; j < m.actuated.length; j++) {
        w.reset(0);
        w.prepare();
        const a = restPoseActions(m);
        const h = m.actuated[j];
        // +1 for 0.5 s, then -1 for 0.75 s, in one episode.
        for (const [dir, ticks] of [[1, 30], [-1, 45]] as const) {
          a[j] = dir;
          const limit = dir > 0 ? m.jointUpper[j] : m.jointLower[j];
          let hit = false;
          for (let t = 0; t < ticks; t++) {
            w.step(a);
            const over = dir * (w.angles[h] - limit);
            if (over > worst) { worst = over; worstAt = `joint ${j} at ${dir}`; }
            if (Math.abs(over) <= 1 * DEG) hit = true;
          }
          if (hit) reached++;
        }
      }
    } finally {
      w.dispose();
    }
    console.log(`standing spider: worst overshoot ${(worst / DEG).toFixed(2)} deg (${worstAt}); ${reached}/80 joint-directions came within 1 deg of the limit`);
    expect(worst).toBeLessThanOrEqual(LOADED_TOL);
  });
});

/**
 * SpiderWorld: one Bullet world holding one arachnoid. It owns every ammo
 * object it creates and frees them all in dispose(); reset() rebuilds the
 * per-episode objects (world, bodies, hinges) so that no solver cache, contact
 * manifold or warm-start impulse leaks from one episode into the next.
 *
 * A control tick: motor commands from the last state -> ArachneIO.applyMotors
 * -> `substeps` fixed steps -> ArachneIO.readState (poses, velocities, hinge
 * angles, ground contacts into heap buffers read here as typed arrays).
 */
import type { AmmoModule, ArachneIOObject, AmmoObject, BtCollisionShape, BtDiscreteDynamicsWorld, BtHingeConstraint, BtRigidBody } from './ammo-types.js';
import { createSpiderModel, type SpiderModel } from './model.js';
import type { FrameData } from './model-types.js';
import { makeDynamicsWorld, makeShape, makeTransform } from './ammo-objects.js';
import { defaultSimParams, validateSimParams, type InsertionOrder, type SimParams } from './params.js';
import { Rng } from '../core/rng.js';

const DISABLE_DEACTIVATION = 4;
const STATIC_FILTER = 2;
/** Floats per body in a frame: position x,y,z then quaternion x,y,z,w. */
export const POSE_FLOATS = 7;
/** Floats per body in `velocities`: linear (x, y, z) then angular (x, y, z). */
export const VELOCITY_FLOATS = 6;

/**
 * World y of a body's local z axis, the arachnoid's "up" (1 = level, < 0 = past 90 degrees):
 * R[1][2] = 2(yz - wx) of the quaternion (x, y, z, w).
 */
export function upAxisY(x: number, y: number, z: number, w: number): number {
  return 2 * (y * z - w * x);
}

export interface ResetOptions {
  /** Start the spider upside down (rotated 180 deg about the forward axis): for fall-detection checks. */
  upsideDown?: boolean;
}

export class SimInputError extends Error {
  override name = 'SimInputError';
}

interface Episode {
  objects: AmmoObject[]; // everything to destroy, in creation order
  world: BtDiscreteDynamicsWorld;
  bodies: BtRigidBody[];
  hinges: BtHingeConstraint[];
  ground: BtRigidBody;
  io: ArachneIOObject;
}

export class SpiderWorld {
  readonly model: SpiderModel;
  readonly params: Readonly<SimParams>;
  /** Ticks run in the current episode: preparation first, then control. */
  prepTicks = 0;
  controlTicks = 0;
  /** Set when a vital part touches the ground during the control phase (never, under fallRule 'never'). */
  fell = false;
  fellAtTick = -1;
  /** Set when the physics produced a non-finite state; the episode is then void. */
  nan = false;
  /** Whether a vital part touches the ground now (fell latches; this does not). */
  vitalContact = false;
  /** Control tick of the first vital-part contact, whatever the fall rule (-1: none yet). */
  touchedAtTick = -1;

  private readonly shapes: BtCollisionShape[];
  private readonly groundShape: BtCollisionShape;
  private episode: Episode | null = null;
  private heap: ArrayBufferLike | null = null;
  private posesView: Float32Array<ArrayBufferLike> = new Float32Array(0);
  private velocitiesView: Float32Array<ArrayBufferLike> = new Float32Array(0);
  private anglesView: Float32Array<ArrayBufferLike> = new Float32Array(0);
  private contactsView: Int32Array<ArrayBufferLike> = new Int32Array(0);
  private motorsView: Float32Array<ArrayBufferLike> = new Float32Array(0);
  private readonly restTarget: Float64Array;
  private disposed = false;

  constructor(private readonly ammo: AmmoModule, params: Partial<SimParams> = {}) {
    const checked = validateSimParams({ ...defaultSimParams(), ...params });
    if (!checked.ok) throw new SimInputError(`invalid sim params: ${checked.errors.join('; ')}`);
    this.params = Object.freeze(checked.params);
    this.model = createSpiderModel(this.params.massPreset);
    this.shapes = this.model.bodies.map((b) => makeShape(ammo, b.shape));
    const normal = new ammo.btVector3(0, 1, 0);
    this.groundShape = new ammo.btStaticPlaneShape(normal, 1);
    ammo.destroy(normal);
    this.restTarget = Float64Array.from(this.model.restRad);
  }

  get bodyCount(): number { return this.model.bodies.length; }
  get inControl(): boolean { return this.prepTicks >= this.params.prepTicks; }
  /** Seconds of simulated time since the episode began (preparation included). */
  get time(): number { return (this.prepTicks + this.controlTicks) / this.params.controlHz; }

  /** Builds a fresh episode at the initial pose. `seed` drives the optional rest-target noise. */
  reset(seed = 0, options: ResetOptions = {}): void {
    this.assertLive();
    this.freeEpisode();
    const rng = new Rng(seed);
    const noise = this.params.restNoise;
    this.model.restRad.forEach((r, i) => (this.restTarget[i] = noise > 0 ? r + rng.uniform(-noise, noise) : r));
    this.prepTicks = 0;
    this.controlTicks = 0;
    this.fell = false;
    this.fellAtTick = -1;
    this.nan = false;
    this.vitalContact = false;
    this.touchedAtTick = -1;
    this.episode = this.buildEpisode(options);
    this.episode.io.readState();
    this.refreshViews();
  }

  /** Runs the remaining preparation ticks (the original's 1 s posing phase). */
  prepare(): void {
    while (!this.inControl) this.step(null);
  }

  /**
   * One control tick. During preparation `actions` is ignored and the motors
   * pose every joint toward its rest angle. Afterwards `actions[j]` in [-1, 1]
   * sets actuated joint j's target (mid + a x halfRange); values outside are
   * clamped to the range, non-finite values are rejected before reaching Bullet.
   */
  step(actions: ArrayLike<number> | null): void {
    const ep = this.requireEpisode();
    const p = this.params;
    const m = this.model;
    this.refreshViews();
    const angle = this.anglesView;
    const motor = this.motorsView;
    if (!this.inControl) {
      for (let h = 0; h < m.hinges.length; h++) {
        motor[2 * h] = clamp(this.restTarget[h] - angle[h], p.prepClamp) * p.prepGain;
        motor[2 * h + 1] = p.prepImpulse;
      }
    } else {
      if (!actions || actions.length < m.actuated.length) {
        throw new SimInputError(`step: expected ${m.actuated.length} actions, got ${actions ? actions.length : 'none'}`);
      }
      for (const h of m.held) {
        motor[2 * h] = clamp(m.restRad[h] - angle[h], p.heldClamp) * p.heldGain;
        motor[2 * h + 1] = p.maxMotorImpulse;
      }
      for (let j = 0; j < m.actuated.length; j++) {
        const a = actions[j];
        if (!Number.isFinite(a)) throw new SimInputError(`step: action ${j} is ${a}; actions must be finite numbers in [-1, 1]`);
        const h = m.actuated[j];
        const target = m.jointMid[j] + Math.max(-1, Math.min(1, a)) * m.jointHalf[j];
        let v = p.motorGain * (target - angle[h]);
        if (p.maxMotorVelocity > 0) v = clamp(v, p.maxMotorVelocity);
        motor[2 * h] = v;
        motor[2 * h + 1] = p.maxMotorImpulse;
      }
    }
    ep.io.applyMotors();
    ep.io.step(p.substeps, 1 / (p.controlHz * p.substeps));
    ep.io.readState();
    this.refreshViews();
    if (this.inControl) this.controlTicks++;
    else this.prepTicks++;
    this.checkState();
  }

  /** Body poses (7 floats per body, model order); a live view, valid until the next step. */
  get poses(): Float32Array<ArrayBufferLike> { this.refreshViews(); return this.posesView; }
  /** Linear then angular velocity (VELOCITY_FLOATS per body). Live view. */
  get velocities(): Float32Array<ArrayBufferLike> { this.refreshViews(); return this.velocitiesView; }
  /** Hinge angles (rad, hinge order). Live view. */
  get angles(): Float32Array<ArrayBufferLike> { this.refreshViews(); return this.anglesView; }
  /** 1 where a body touches the ground. Live view. */
  get contacts(): Int32Array<ArrayBufferLike> { this.refreshViews(); return this.contactsView; }

  /** A copy of all body poses, for rendering (transferable). */
  frame(out = new Float32Array(this.bodyCount * POSE_FLOATS)): Float32Array {
    out.set(this.poses.subarray(0, this.bodyCount * POSE_FLOATS));
    return out;
  }

  /** 64-bit FNV-1a of the physical state (transforms and velocities, raw float bits), as 16 hex digits. */
  hash(): string {
    const io = this.requireEpisode().io;
    io.computeHash();
    const hex = (n: number): string => (n >>> 0).toString(16).padStart(8, '0');
    return hex(io.hashHi()) + hex(io.hashLo());
  }

  /** Frees every ammo object this world created. The world cannot be used afterwards. */
  dispose(): void {
    if (this.disposed) return;
    this.freeEpisode();
    for (const s of this.shapes) this.ammo.destroy(s);
    this.ammo.destroy(this.groundShape);
    this.disposed = true;
  }

  private checkState(): void {
    const pose = this.posesView;
    const s = this.model.sternum * POSE_FLOATS;
    for (let k = 0; k < POSE_FLOATS; k++) {
      if (!Number.isFinite(pose[s + k])) { this.nan = true; break; }
    }
    if (!this.inControl) return;
    const contacts = this.contactsView;
    let touching = false;
    for (const b of this.model.vital) {
      if (contacts[b] !== 0) { touching = true; break; }
    }
    this.vitalContact = touching;
    if (touching && this.touchedAtTick < 0) this.touchedAtTick = this.controlTicks;
    if (this.params.fallRule === 'never') return;
    const tipped = upAxisY(pose[s + 3], pose[s + 4], pose[s + 5], pose[s + 6]) < this.params.fallUpright;
    if ((touching || tipped) && !this.fell) {
      this.fell = true;
      this.fellAtTick = this.controlTicks;
    }
  }

  private buildEpisode(options: ResetOptions): Episode {
    const A = this.ammo;
    const p = this.params;
    const m = this.model;
    const objects: AmmoObject[] = [];
    const own = <T extends AmmoObject>(o: T): T => (objects.push(o), o);
    const world = makeDynamicsWorld(A, p, p.gravity, objects);

    const ground = own(this.makeBody(0, this.groundShape, { origin: [0, -1, 0], basisRows: IDENTITY }, objects));
    world.addRigidBody(ground, STATIC_FILTER, -1 ^ STATIC_FILTER);

    const flip = options.upsideDown === true;
    // Objects are created in model order (ArachneIO reads them in that order); only the order in
    // which they enter the world follows `insertionOrder`, since that is what the solver sees.
    const bodies = m.bodies.map((b, i) => {
      const frame = flip ? flipAboutForward(b) : b;
      const body = own(this.makeBody(b.mass, this.shapes[i], frame, objects));
      body.setActivationState(DISABLE_DEACTIVATION);
      return body;
    });
    const hinges = m.hinges.map((h, i) => {
      const [a, b] = m.hingeBodies[i];
      const ta = makeTransform(this.ammo, h.frameA);
      const tb = makeTransform(this.ammo, h.frameB);
      const hinge = own(new A.btHingeConstraint(bodies[a], bodies[b], ta, tb, false));
      A.destroy(ta);
      A.destroy(tb);
      if (h.limitEffective) hinge.setLimit(h.lowerRad, h.upperRad, h.softness, h.biasFactor, h.relaxation);
      return hinge;
    });
    const order = insertionOrderOf(m, p.insertionOrder);
    for (const i of order.bodies) world.addRigidBody(bodies[i], m.bodies[i].group, m.bodies[i].mask);
    // The original's copies lose disableCollisionsBetweenLinkedBodies; the masks decide.
    for (const i of order.hinges) world.addConstraint(hinges[i], false);
    const io = own(new A.ArachneIO(world, bodies.length, hinges.length));
    bodies.forEach((b) => io.addBody(b));
    hinges.forEach((h) => io.addHinge(h));
    io.setGround(ground);
    return { objects, world, bodies, hinges, ground, io };
  }

  private makeBody(mass: number, shape: BtCollisionShape, frame: FrameData, objects: AmmoObject[]): BtRigidBody {
    const A = this.ammo;
    const t = makeTransform(this.ammo, frame);
    const motion = new A.btDefaultMotionState(t);
    A.destroy(t);
    objects.push(motion);
    const inertia = new A.btVector3(0, 0, 0);
    if (mass > 0) shape.calculateLocalInertia(mass, inertia);
    const ci = new A.btRigidBodyConstructionInfo(mass, motion, shape, inertia);
    ci.set_m_friction(this.params.friction);
    ci.set_m_restitution(0);
    ci.set_m_linearDamping(0);
    ci.set_m_angularDamping(0);
    const body = new A.btRigidBody(ci);
    A.destroy(ci);
    A.destroy(inertia);
    return body;
  }

  private refreshViews(): void {
    // The views point into memory dispose() freed: the getters throw rather than hand it out.
    this.assertLive();
    const ep = this.episode;
    const heap = this.ammo.HEAPF32.buffer;
    if (!ep || heap === this.heap) return;
    // Growable memory replaces the heap's ArrayBuffer; views must be rebuilt then.
    const n = ep.bodies.length;
    const k = ep.hinges.length;
    this.posesView = new Float32Array(heap, ep.io.poses(), n * POSE_FLOATS);
    this.velocitiesView = new Float32Array(heap, ep.io.velocities(), n * VELOCITY_FLOATS);
    this.anglesView = new Float32Array(heap, ep.io.angles(), k);
    this.contactsView = new Int32Array(heap, ep.io.contacts(), n);
    this.motorsView = new Float32Array(heap, ep.io.motors(), 2 * k);
    this.heap = heap;
  }

  private freeEpisode(): void {
    const ep = this.episode;
    if (!ep) return;
    for (let i = ep.hinges.length - 1; i >= 0; i--) ep.world.removeConstraint(ep.hinges[i]);
    for (let i = ep.bodies.length - 1; i >= 0; i--) ep.world.removeRigidBody(ep.bodies[i]);
    ep.world.removeRigidBody(ep.ground);
    for (let i = ep.objects.length - 1; i >= 0; i--) this.ammo.destroy(ep.objects[i]);
    this.episode = null;
    this.heap = null;
  }

  private requireEpisode(): Episode {
    this.assertLive();
    if (!this.episode) throw new Error('SpiderWorld: call reset() before stepping or observing');
    return this.episode;
  }

  private assertLive(): void {
    if (this.disposed) throw new Error('SpiderWorld: used after dispose()');
  }
}

const IDENTITY = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];

/**
 * Body and hinge indices in the order they enter the world. 'original': the original held its
 * parts in a std::map keyed by name (bytewise order, as JS compares ASCII strings) and
 * World::addObject added each part's hinge right after the part, its child body (bodyA); the
 * bodies' and the constraints' arrays are separate in Bullet, so that is bodies by name and hinges
 * by their child's name. Checked against the original's pinned Bullet loading spider.bullet.
 */
export function insertionOrderOf(m: SpiderModel, order: InsertionOrder): { bodies: number[]; hinges: number[] } {
  const bodies = m.bodies.map((_, i) => i);
  const hinges = m.hinges.map((_, i) => i);
  if (order === 'json') return { bodies, hinges };
  const byName = (a: string, b: string): number => (a < b ? -1 : a > b ? 1 : 0);
  bodies.sort((a, b) => byName(m.bodies[a].name, m.bodies[b].name));
  hinges.sort((a, b) => byName(m.hinges[a].bodyA, m.hinges[b].bodyA));
  return { bodies, hinges };
}

function clamp(v: number, limit: number): number {
  return v < -limit ? -limit : v > limit ? limit : v;
}

/** The body's initial frame rotated 180 deg about the world forward axis (z) through (0, 1, 0). */
function flipAboutForward(b: FrameData): FrameData {
  const [x, y, z] = b.origin;
  const rows = b.basisRows.map((r, i) => (i === 2 ? [...r] : r.map((v) => -v)));
  return { origin: [-x, 2 - y, z], basisRows: rows };
}

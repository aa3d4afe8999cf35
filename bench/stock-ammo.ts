/**
 * The arachnoid scene in the stock npm ammo.js build (ammojs-typed, its wasm
 * flavour), driven through its bindings as an ordinary ammo.js user would:
 * per tick, every body's transform (origin + rotation) and velocities, every
 * hinge angle and the ground contacts are read through binding calls, every
 * motor is set with enableAngularMotor, then two stepSimulation(1/120, 0, 1/120).
 *
 * Same scene as SpiderWorld.buildEpisode (ground first, bodies and hinges in
 * the model's order, groups/masks, setLimit where effective, no sleeping,
 * friction 0.84, 25 iterations). The stock build is an older Bullet (2.8x:
 * its btContactSolverInfoData has no deformable fields) and its bindings expose
 * neither btContactSolverInfo.m_erp nor m_globalCfm; hinge setParam(ERP) is
 * ignored by that Bullet (the spider then stands at ~0.55 as with ERP 0.2). So
 * ERP 0.8 and CFM 1e-5 are written once, at set-up, straight into the solver
 * info in the heap (float slots 8 and 10, checked against the known defaults
 * before writing). Per-tick work stays binding calls only. Other defaults are
 * the stock build's own (e.g. contact m_erp2 0.8 where 3.24 has 0.2).
 */
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { createSpiderModel } from '../src/sim/model.js';
import type { FrameData, ShapeData } from '../src/sim/model-types.js';
import { defaultSimParams, type SimParams } from '../src/sim/params.js';
import { restPoseActions } from '../src/sim/rest-pose.js';

const require = createRequire(import.meta.url);
// eslint-disable-next-line @typescript-eslint/no-explicit-any
type Ammo = any;

/** Float slots of m_numIterations, m_erp, m_globalCfm in the stock build's btContactSolverInfoData. */
const SLOT_ITERATIONS = 5;
const SLOT_ERP = 8;
const SLOT_GLOBAL_CFM = 10;
const DISABLE_DEACTIVATION = 4;
const STATIC_FILTER = 2;

let cached: Promise<Ammo> | null = null;

/** Loads the stock build once per thread; null (with the reason) when ammojs-typed is not installed. */
export function loadStockAmmo(): Promise<Ammo> {
  cached ??= (async () => {
    const factory = require('ammojs-typed/wasm') as (o: object) => Promise<Ammo>;
    const wasmBinary = readFileSync(require.resolve('ammojs-typed/ammo.wasm.wasm'));
    return factory({ wasmBinary, print: () => {}, printErr: () => {} });
  })();
  return cached;
}

export interface StockResult {
  ticks: number;
  reps: number;
  ticks_per_s: number;
  best_ticks_per_s: number;
  rates: number[];
  /** Ticks per CPU-second of this process, per rep. */
  cpu_rates: number[];
  sternum_after_prep: number;
  sternum_height: number;
  fell: boolean;
  heap_bytes: number;
}

/** One stock-ammo episode of the arachnoid. `destroy()` frees everything it made. */
class StockScene {
  private readonly A: Ammo;
  private readonly p: SimParams;
  private readonly m = createSpiderModel();
  private readonly objects: unknown[] = [];
  private readonly world: Ammo;
  private readonly dispatcher: Ammo;
  private readonly ground: Ammo;
  private readonly bodies: Ammo[] = [];
  private readonly hinges: Ammo[] = [];
  private readonly bodyByPtr = new Map<number, number>();
  private readonly groundPtr: number;
  // State as a user keeps it in JS: filled through binding calls each tick.
  readonly poses: Float64Array;
  readonly velocities: Float64Array;
  readonly angles: Float64Array;
  readonly contacts: Uint8Array;
  prepTicks = 0;
  fell = false;

  constructor(A: Ammo, shapes: Ammo[], groundShape: Ammo, params: SimParams) {
    this.A = A;
    this.p = params;
    const m = (this.m = createSpiderModel(params.massPreset));
    const own = <T>(o: T): T => (this.objects.push(o), o);
    const config = own(new A.btDefaultCollisionConfiguration());
    this.dispatcher = own(new A.btCollisionDispatcher(config));
    const broadphase = own(new A.btDbvtBroadphase());
    const solver = own(new A.btSequentialImpulseConstraintSolver());
    this.world = own(new A.btDiscreteDynamicsWorld(this.dispatcher, broadphase, solver, config));
    const g = new A.btVector3(0, params.gravity, 0);
    this.world.setGravity(g);
    A.destroy(g);
    const info = this.world.getSolverInfo();
    info.set_m_numIterations(params.solverIterations);
    setErpAndCfm(A, info, params.jointErp, params.globalCfm);

    this.ground = own(this.makeBody(0, groundShape, { origin: [0, -1, 0], basisRows: [[1, 0, 0], [0, 1, 0], [0, 0, 1]] }));
    this.world.addRigidBody(this.ground, STATIC_FILTER, -1 ^ STATIC_FILTER);
    this.groundPtr = A.getPointer(this.ground);
    m.bodies.forEach((b, i) => {
      const body = own(this.makeBody(b.mass, shapes[i], b));
      body.setActivationState(DISABLE_DEACTIVATION);
      this.world.addRigidBody(body, b.group, b.mask);
      this.bodies.push(body);
      this.bodyByPtr.set(A.getPointer(body), i);
    });
    m.hinges.forEach((h, i) => {
      const [a, b] = m.hingeBodies[i];
      const ta = this.makeTransform(h.frameA);
      const tb = this.makeTransform(h.frameB);
      const hinge = own(new A.btHingeConstraint(this.bodies[a], this.bodies[b], ta, tb, false));
      A.destroy(ta);
      A.destroy(tb);
      if (h.limitEffective) hinge.setLimit(h.lowerRad, h.upperRad, h.softness, h.biasFactor, h.relaxation);
      this.world.addConstraint(hinge, false);
      this.hinges.push(hinge);
    });
    this.poses = new Float64Array(m.bodies.length * 7);
    this.velocities = new Float64Array(m.bodies.length * 6);
    this.angles = new Float64Array(m.hinges.length);
    this.contacts = new Uint8Array(m.bodies.length);
    this.readState();
  }

  get inControl(): boolean { return this.prepTicks >= this.p.prepTicks; }

  step(actions: ArrayLike<number>): void {
    const { m, p, angles } = this;
    if (!this.inControl) {
      for (let h = 0; h < m.hinges.length; h++) {
        this.hinges[h].enableAngularMotor(true, clamp(m.restRad[h] - angles[h], p.prepClamp) * p.prepGain, p.prepImpulse);
      }
    } else {
      for (const h of m.held) {
        this.hinges[h].enableAngularMotor(true, clamp(m.restRad[h] - angles[h], p.heldClamp) * p.heldGain, p.maxMotorImpulse);
      }
      for (let j = 0; j < m.actuated.length; j++) {
        const h = m.actuated[j];
        const target = m.jointMid[j] + Math.max(-1, Math.min(1, actions[j])) * m.jointHalf[j];
        let v = p.motorGain * (target - angles[h]);
        if (p.maxMotorVelocity > 0) v = clamp(v, p.maxMotorVelocity);
        this.hinges[h].enableAngularMotor(true, v, p.maxMotorImpulse);
      }
    }
    const dt = 1 / (p.controlHz * p.substeps);
    for (let k = 0; k < p.substeps; k++) this.world.stepSimulation(dt, 0, dt);
    this.readState();
    if (!this.inControl) this.prepTicks++;
    else if (!this.fell) for (const b of m.vital) if (this.contacts[b]) { this.fell = true; break; }
  }

  private readState(): void {
    const { poses, velocities } = this;
    for (let i = 0; i < this.bodies.length; i++) {
      const body = this.bodies[i];
      const t = body.getWorldTransform();
      const o = t.getOrigin();
      const q = t.getRotation();
      poses[7 * i] = o.x(); poses[7 * i + 1] = o.y(); poses[7 * i + 2] = o.z();
      poses[7 * i + 3] = q.x(); poses[7 * i + 4] = q.y(); poses[7 * i + 5] = q.z(); poses[7 * i + 6] = q.w();
      const lv = body.getLinearVelocity();
      velocities[6 * i] = lv.x(); velocities[6 * i + 1] = lv.y(); velocities[6 * i + 2] = lv.z();
      const av = body.getAngularVelocity();
      velocities[6 * i + 3] = av.x(); velocities[6 * i + 4] = av.y(); velocities[6 * i + 5] = av.z();
    }
    for (let h = 0; h < this.hinges.length; h++) this.angles[h] = this.hinges[h].getHingeAngle();
    this.contacts.fill(0);
    const A = this.A;
    const n = this.dispatcher.getNumManifolds();
    for (let k = 0; k < n; k++) {
      const pm = this.dispatcher.getManifoldByIndexInternal(k);
      if (pm.getNumContacts() === 0) continue;
      const a = A.getPointer(pm.getBody0());
      const b = A.getPointer(pm.getBody1());
      const other = a === this.groundPtr ? b : b === this.groundPtr ? a : -1;
      const idx = other < 0 ? undefined : this.bodyByPtr.get(other);
      if (idx !== undefined) this.contacts[idx] = 1;
    }
  }

  sternumHeight(): number { return this.poses[this.m.sternum * 7 + 1]; }

  destroy(): void {
    for (let i = this.hinges.length - 1; i >= 0; i--) this.world.removeConstraint(this.hinges[i]);
    for (let i = this.bodies.length - 1; i >= 0; i--) this.world.removeRigidBody(this.bodies[i]);
    this.world.removeRigidBody(this.ground);
    for (let i = this.objects.length - 1; i >= 0; i--) this.A.destroy(this.objects[i]);
  }

  private makeBody(mass: number, shape: Ammo, frame: FrameData): Ammo {
    const A = this.A;
    const t = this.makeTransform(frame);
    const motion = new A.btDefaultMotionState(t);
    A.destroy(t);
    this.objects.push(motion);
    const inertia = new A.btVector3(0, 0, 0);
    if (mass > 0) shape.calculateLocalInertia(mass, inertia);
    const ci = new A.btRigidBodyConstructionInfo(mass, motion, shape, inertia);
    ci.set_m_friction(this.p.friction);
    ci.set_m_restitution(0);
    ci.set_m_linearDamping(0);
    ci.set_m_angularDamping(0);
    const body = new A.btRigidBody(ci);
    A.destroy(ci);
    A.destroy(inertia);
    return body;
  }

  private makeTransform(frame: FrameData): Ammo {
    const A = this.A;
    const t = new A.btTransform();
    t.setIdentity();
    const o = new A.btVector3(frame.origin[0], frame.origin[1], frame.origin[2]);
    t.setOrigin(o);
    A.destroy(o);
    // The stock btMatrix3x3 binding has no setValue: the basis goes in as a quaternion.
    const [x, y, z, w] = quaternionOfRows(frame.basisRows);
    const q = new A.btQuaternion(x, y, z, w);
    t.setRotation(q);
    A.destroy(q);
    return t;
  }
}

/** Rotation matrix (rows) -> quaternion [x, y, z, w], as btMatrix3x3::getRotation computes it. */
function quaternionOfRows(m: readonly (readonly number[])[]): [number, number, number, number] {
  const trace = m[0][0] + m[1][1] + m[2][2];
  const q = [0, 0, 0, 0];
  if (trace > 0) {
    let s = Math.sqrt(trace + 1);
    q[3] = s * 0.5;
    s = 0.5 / s;
    q[0] = (m[2][1] - m[1][2]) * s;
    q[1] = (m[0][2] - m[2][0]) * s;
    q[2] = (m[1][0] - m[0][1]) * s;
  } else {
    const i = m[0][0] < m[1][1] ? (m[1][1] < m[2][2] ? 2 : 1) : m[0][0] < m[2][2] ? 2 : 0;
    const j = (i + 1) % 3;
    const k = (i + 2) % 3;
    let s = Math.sqrt(m[i][i] - m[j][j] - m[k][k] + 1);
    q[i] = s * 0.5;
    s = 0.5 / s;
    q[3] = (m[k][j] - m[j][k]) * s;
    q[j] = (m[j][i] + m[i][j]) * s;
    q[k] = (m[k][i] + m[i][k]) * s;
  }
  return [q[0], q[1], q[2], q[3]];
}

function makeShape(A: Ammo, shape: ShapeData): Ammo {
  switch (shape.type) {
    case 'box': {
      const h = new A.btVector3(shape.halfExtents[0], shape.halfExtents[1], shape.halfExtents[2]);
      const s = new A.btBoxShape(h);
      A.destroy(h);
      s.setMargin(shape.margin);
      return s;
    }
    case 'sphere':
      return new A.btSphereShape(shape.radius);
    case 'coneZ': {
      const s = new A.btConeShapeZ(shape.radius, shape.height);
      s.setMargin(shape.margin);
      return s;
    }
  }
}

/** Writes m_erp and m_globalCfm, which the stock bindings do not expose, after checking the layout. */
function setErpAndCfm(A: Ammo, info: Ammo, erp: number, cfm: number): void {
  const base = A.getPointer(info) >> 2;
  const f32 = A.HEAPF32 as Float32Array;
  const i32 = A.HEAP32 as Int32Array;
  const layoutOk = i32[base + SLOT_ITERATIONS] === info.get_m_numIterations() &&
    Math.abs(f32[base + SLOT_ERP] - 0.2) < 1e-6 && f32[base + SLOT_GLOBAL_CFM] === 0 && Math.abs(f32[base] - 0.6) < 1e-6;
  if (!layoutOk) throw new Error('stock ammo: unexpected btContactSolverInfo layout; cannot set ERP/CFM');
  f32[base + SLOT_ERP] = erp;
  f32[base + SLOT_GLOBAL_CFM] = cfm;
}

function clamp(v: number, limit: number): number {
  return v < -limit ? -limit : v > limit ? limit : v;
}

/** `reps` fresh episodes: build, preparation, then `ticks` timed control ticks holding the rest pose. */
export async function runStockAmmo(ticks: number, reps: number, params: SimParams = defaultSimParams()): Promise<StockResult> {
  const A = await loadStockAmmo();
  const model = createSpiderModel(params.massPreset);
  const shapes = model.bodies.map((b) => makeShape(A, b.shape));
  const normal = new A.btVector3(0, 1, 0);
  const groundShape = new A.btStaticPlaneShape(normal, 1);
  A.destroy(normal);
  const actions = restPoseActions(model);
  const rates: number[] = [];
  const cpuRates: number[] = [];
  let afterPrep = 0;
  let height = 0;
  let fell = false;
  for (let r = 0; r < reps; r++) {
    const scene = new StockScene(A, shapes, groundShape, params);
    while (!scene.inControl) scene.step(actions);
    afterPrep = scene.sternumHeight();
    const c0 = process.cpuUsage();
    const t0 = performance.now();
    for (let t = 0; t < ticks; t++) scene.step(actions);
    rates.push(ticks / ((performance.now() - t0) / 1000));
    const c = process.cpuUsage(c0);
    cpuRates.push(ticks / ((c.user + c.system) / 1e6));
    height = scene.sternumHeight();
    fell = scene.fell;
    scene.destroy();
  }
  for (const s of shapes) A.destroy(s);
  A.destroy(groundShape);
  const sorted = [...rates].sort((a, b) => a - b);
  return {
    ticks,
    reps,
    ticks_per_s: sorted[Math.floor(sorted.length / 2)],
    best_ticks_per_s: sorted[sorted.length - 1],
    rates,
    cpu_rates: cpuRates,
    sternum_after_prep: afterPrep,
    sternum_height: height,
    fell,
    heap_bytes: A.HEAPF32.buffer.byteLength,
  };
}

/**
 * Types for the project's own Bullet build (wasm/arachne.idl). Only what the
 * IDL binds is declared; every object created from JS must be passed to
 * `destroy` by its owner.
 */
export interface AmmoObject { readonly ptr?: number }
export interface BtVector3 extends AmmoObject { x(): number; y(): number; z(): number; setValue(x: number, y: number, z: number): void }
export interface BtQuaternion extends AmmoObject { x(): number; y(): number; z(): number; w(): number; setValue(x: number, y: number, z: number, w: number): void }
export interface BtMatrix3x3 extends AmmoObject { setValue(...m: [number, number, number, number, number, number, number, number, number]): void }
export interface BtTransform extends AmmoObject {
  setIdentity(): void;
  setOrigin(v: BtVector3): void;
  setRotation(q: BtQuaternion): void;
  getOrigin(): BtVector3;
  getBasis(): BtMatrix3x3;
  getRotation(): BtQuaternion;
}
export interface BtCollisionShape extends AmmoObject {
  setMargin(m: number): void;
  getMargin(): number;
  calculateLocalInertia(mass: number, inertia: BtVector3): void;
}
export interface BtRigidBodyConstructionInfo extends AmmoObject {
  m_linearDamping: number; m_angularDamping: number; m_friction: number; m_rollingFriction: number; m_restitution: number;
  get_m_friction(): number; set_m_friction(v: number): void;
  set_m_restitution(v: number): void; set_m_linearDamping(v: number): void; set_m_angularDamping(v: number): void;
}
export interface BtRigidBody extends AmmoObject {
  setActivationState(s: number): void;
  setDeactivationTime(t: number): void;
  setFriction(f: number): void;
  setRestitution(r: number): void;
  setDamping(lin: number, ang: number): void;
  getWorldTransform(): BtTransform;
  getLinearVelocity(): BtVector3;
  getAngularVelocity(): BtVector3;
  getFlags(): number;
  setFlags(f: number): void;
}
export interface BtHingeConstraint extends AmmoObject {
  setLimit(lo: number, hi: number, softness: number, bias: number, relaxation: number): void;
  enableAngularMotor(on: boolean, velocity: number, maxImpulse: number): void;
  getHingeAngle(): number;
  getLowerLimit(): number;
  getUpperLimit(): number;
  hasLimit(): boolean;
}
export interface BtContactSolverInfo extends AmmoObject {
  set_m_numIterations(v: number): void; get_m_numIterations(): number;
  set_m_erp(v: number): void; set_m_erp2(v: number): void; set_m_globalCfm(v: number): void;
  set_m_splitImpulse(v: number): void; set_m_minimumSolverBatchSize(v: number): void;
}
export interface BtDiscreteDynamicsWorld extends AmmoObject {
  setGravity(g: BtVector3): void;
  addRigidBody(b: BtRigidBody, group: number, mask: number): void;
  removeRigidBody(b: BtRigidBody): void;
  addConstraint(c: BtHingeConstraint, disableCollisionsBetweenLinkedBodies?: boolean): void;
  removeConstraint(c: BtHingeConstraint): void;
  stepSimulation(dt: number, maxSubSteps?: number, fixedDt?: number): number;
  getSolverInfo(): BtContactSolverInfo;
}
export interface ArachneIOObject extends AmmoObject {
  addBody(b: BtRigidBody): number;
  addHinge(h: BtHingeConstraint): number;
  setGround(g: BtRigidBody): void;
  bodyCount(): number;
  hingeCount(): number;
  poses(): number;
  velocities(): number;
  angles(): number;
  contacts(): number;
  motors(): number;
  readState(): void;
  applyMotors(): void;
  step(substeps: number, fixedDt: number): void;
  computeHash(): void;
  hashLo(): number;
  hashHi(): number;
}

type Ctor<A extends unknown[], T> = new (...args: A) => T;

export interface AmmoModule {
  btVector3: Ctor<[number, number, number], BtVector3>;
  btQuaternion: Ctor<[number, number, number, number], BtQuaternion>;
  btTransform: Ctor<[], BtTransform>;
  btDefaultMotionState: Ctor<[BtTransform], AmmoObject>;
  btBoxShape: Ctor<[BtVector3], BtCollisionShape>;
  btSphereShape: Ctor<[number], BtCollisionShape>;
  btConeShapeZ: Ctor<[number, number], BtCollisionShape>;
  btStaticPlaneShape: Ctor<[BtVector3, number], BtCollisionShape>;
  btRigidBodyConstructionInfo: Ctor<[number, AmmoObject, BtCollisionShape, BtVector3], BtRigidBodyConstructionInfo>;
  btRigidBody: Ctor<[BtRigidBodyConstructionInfo], BtRigidBody>;
  btHingeConstraint: Ctor<[BtRigidBody, BtRigidBody, BtTransform, BtTransform, boolean], BtHingeConstraint>;
  btDefaultCollisionConfiguration: Ctor<[], AmmoObject>;
  btCollisionDispatcher: Ctor<[AmmoObject], AmmoObject>;
  btDbvtBroadphase: Ctor<[], AmmoObject>;
  btSequentialImpulseConstraintSolver: Ctor<[], AmmoObject>;
  btDiscreteDynamicsWorld: Ctor<[AmmoObject, AmmoObject, AmmoObject, AmmoObject], BtDiscreteDynamicsWorld>;
  ArachneIO: Ctor<[BtDiscreteDynamicsWorld, number, number], ArachneIOObject>;
  destroy(obj: AmmoObject): void;
  HEAPF32: Float32Array;
  HEAP32: Int32Array;
}

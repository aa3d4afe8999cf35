/**
 * Plain model data -> new ammo objects. The caller owns what is returned and
 * must destroy it; temporaries are destroyed here.
 */
import type { AmmoModule, AmmoObject, BtCollisionShape, BtDiscreteDynamicsWorld, BtTransform } from './ammo-types.js';
import type { SimParams } from './params.js';
import type { FrameData, ShapeData } from './model-types.js';

export function makeTransform(A: AmmoModule, frame: FrameData): BtTransform {
  const t = new A.btTransform();
  t.setIdentity();
  const o = new A.btVector3(frame.origin[0], frame.origin[1], frame.origin[2]);
  t.setOrigin(o);
  A.destroy(o);
  const r = frame.basisRows;
  t.getBasis().setValue(r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2]);
  return t;
}

export function makeShape(A: AmmoModule, shape: ShapeData): BtCollisionShape {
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

/**
 * A dynamics world with the original's solver settings (iterations, joint ERP, CFM). Everything it
 * creates is pushed onto `owned`, in creation order, for the caller to destroy in reverse.
 */
export function makeDynamicsWorld(
  A: AmmoModule,
  p: Pick<SimParams, 'solverIterations' | 'jointErp' | 'globalCfm'>,
  gravity: number,
  owned: AmmoObject[],
): BtDiscreteDynamicsWorld {
  const config = new A.btDefaultCollisionConfiguration();
  const dispatcher = new A.btCollisionDispatcher(config);
  const broadphase = new A.btDbvtBroadphase();
  const solver = new A.btSequentialImpulseConstraintSolver();
  const world = new A.btDiscreteDynamicsWorld(dispatcher, broadphase, solver, config);
  owned.push(config, dispatcher, broadphase, solver, world);
  const g = new A.btVector3(0, gravity, 0);
  world.setGravity(g);
  A.destroy(g);
  const info = world.getSolverInfo();
  info.set_m_numIterations(p.solverIterations);
  info.set_m_erp(p.jointErp);
  info.set_m_globalCfm(p.globalCfm);
  info.set_m_minimumSolverBatchSize(128);
  return world;
}

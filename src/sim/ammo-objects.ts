/**
 * Plain model data -> new ammo objects. The caller owns what is returned and
 * must destroy it; temporaries are destroyed here.
 */
import type { AmmoModule, BtCollisionShape, BtTransform } from './ammo-types.js';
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

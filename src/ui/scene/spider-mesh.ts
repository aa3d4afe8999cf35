/**
 * The spider's meshes, built from the model's own collision shapes so that what
 * is drawn is what Bullet simulates (no artist's model drifting from physics).
 * A robotic look: gunmetal body plates, brushed-steel leg segments with orange
 * joint caps, and a glowing red sensor eye.
 */
import * as THREE from 'three';
import type { SpiderModel } from '../../sim/model.js';
import type { ShapeData } from '../../sim/model-types.js';
import { POSE_FLOATS } from '../../sim/world.js';

const PALETTE = {
  body: new THREE.MeshStandardMaterial({ color: 0x3a4048, metalness: 0.85, roughness: 0.32 }),
  abdomen: new THREE.MeshStandardMaterial({ color: 0x2b3038, metalness: 0.9, roughness: 0.25 }),
  legUpper: new THREE.MeshStandardMaterial({ color: 0x9aa3ad, metalness: 0.8, roughness: 0.35 }),
  legLower: new THREE.MeshStandardMaterial({ color: 0x737c86, metalness: 0.8, roughness: 0.4 }),
  accent: new THREE.MeshStandardMaterial({ color: 0xff7a1a, metalness: 0.4, roughness: 0.45 }),
  eye: new THREE.MeshStandardMaterial({ color: 0x330000, emissive: 0xff2020, emissiveIntensity: 1.6, metalness: 0.2, roughness: 0.2 }),
  foot: new THREE.MeshStandardMaterial({ color: 0x1c1f24, metalness: 0.3, roughness: 0.8 }),
};

function geometryOf(shape: ShapeData): THREE.BufferGeometry {
  switch (shape.type) {
    case 'box': {
      const [x, y, z] = shape.halfExtents;
      return new THREE.BoxGeometry(2 * x, 2 * y, 2 * z);
    }
    case 'sphere':
      return new THREE.SphereGeometry(shape.radius, 32, 20);
    case 'coneZ': {
      // three's cone points along +y; Bullet's btConeShapeZ along +z, both centred on half height.
      const g = new THREE.ConeGeometry(shape.radius, shape.height, 24);
      g.rotateX(Math.PI / 2);
      return g;
    }
  }
}

function materialFor(name: string): THREE.Material {
  if (name === 'Eye') return PALETTE.eye;
  if (name.startsWith('Abdomin')) return PALETTE.abdomen;
  if (name.startsWith('Tarsus')) return PALETTE.foot;
  if (name.startsWith('Trochanter') || name.startsWith('Patella')) return PALETTE.accent;
  if (name.startsWith('Femur')) return PALETTE.legUpper;
  if (name.startsWith('Tibia')) return PALETTE.legLower;
  return PALETTE.body;
}

/** Thin panel lines on box parts: edges read as machined plates rather than clay. */
function edgeLines(geometry: THREE.BufferGeometry): THREE.LineSegments {
  const lines = new THREE.LineSegments(new THREE.EdgesGeometry(geometry), new THREE.LineBasicMaterial({ color: 0x111418, transparent: true, opacity: 0.55 }));
  lines.raycast = () => {};
  return lines;
}

export class SpiderMesh {
  readonly group = new THREE.Group();
  private readonly parts: THREE.Object3D[] = [];

  constructor(model: SpiderModel) {
    for (const body of model.bodies) {
      const geometry = geometryOf(body.shape);
      const mesh = new THREE.Mesh(geometry, materialFor(body.name));
      mesh.castShadow = true;
      mesh.receiveShadow = true;
      mesh.name = body.name;
      const part = new THREE.Group();
      part.add(mesh);
      if (body.shape.type === 'box') part.add(edgeLines(geometry));
      // Initial pose straight from the model, so the spider shows before the first frame arrives.
      const r = body.basisRows;
      const m = new THREE.Matrix4().set(r[0][0], r[0][1], r[0][2], 0, r[1][0], r[1][1], r[1][2], 0, r[2][0], r[2][1], r[2][2], 0, 0, 0, 0, 1);
      part.quaternion.setFromRotationMatrix(m);
      part.position.set(body.origin[0], body.origin[1], body.origin[2]);
      part.matrixAutoUpdate = true;
      this.parts.push(part);
      this.group.add(part);
    }
  }

  /** Applies one physics frame: 7 floats per body (position, quaternion x y z w). */
  apply(poses: Float32Array): void {
    const n = Math.min(this.parts.length, Math.floor(poses.length / POSE_FLOATS));
    for (let i = 0; i < n; i++) {
      const o = i * POSE_FLOATS;
      const p = this.parts[i];
      p.position.set(poses[o], poses[o + 1], poses[o + 2]);
      p.quaternion.set(poses[o + 3], poses[o + 4], poses[o + 5], poses[o + 6]);
    }
  }
}

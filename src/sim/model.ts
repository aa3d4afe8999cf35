/**
 * The arachnoid as an immutable model: the original's 45 bodies and 44 hinges
 * (arachnoid-data.ts), a mass preset, and the index tables that sensors,
 * actuators and fall detection use. Building a model touches no physics.
 */
import { ARACHNOID_BODIES, ARACHNOID_HINGES } from './arachnoid-data.js';
import type { BodyData, HingeData } from './model-types.js';
import type { MassPreset } from './params.js';

/** Actuated joints: 8 legs x 5 hinges (trochanter, femur, patella, tibia, tarsus); sensor slots 16..55. */
export const ACTUATED_JOINTS = 40;

export const LEGS = ['L1', 'L2', 'L3', 'L4', 'R1', 'R2', 'R3', 'R4'] as const;
/** Joint kinds in the original's sensor order (alphabetical std::map order). */
export const JOINT_KINDS = ['Femur', 'Patella', 'Tarsus', 'Tibia', 'Trochanter'] as const;
/** Parts whose contact with the ground counts as a fall (original-implementation.md section 2). */
const VITAL_PREFIXES = ['Abdomin', 'Sternum', 'Eye', 'Hip', 'Neck', 'Trochanter', 'Femur', 'Patella'];

/** Masses in kg of the core parts per preset; every other part is 1 kg. */
const MASSES: Record<MassPreset, Record<string, number>> = {
  paper: { Sternum: 10, Abdomin: 8, Eye: 5 },
  original: { Sternum: 5, Abdomin: 10, Eye: 2.5 },
};

export interface BodyDef extends BodyData {
  readonly mass: number;
}

export interface SpiderModel {
  readonly massPreset: MassPreset;
  readonly bodies: readonly BodyDef[];
  readonly hinges: readonly HingeData[];
  /** Hinge index -> [child body index, parent body index]. */
  readonly hingeBodies: readonly (readonly [number, number])[];
  readonly sternum: number;
  /** Tarsus bodies, L1..L4 then R1..R4 (sensor slots 8..15). */
  readonly feet: readonly number[];
  /** Bodies whose ground contact is a fall. */
  readonly vital: readonly number[];
  /** Hinge index of actuated joint j (0..39), in sensor order: slot 16 + j. */
  readonly actuated: readonly number[];
  /** Hinges held at their rest angle (hip, neck, abdomen, head). */
  readonly held: readonly number[];
  /** Per actuated joint: limit midpoint and half range (rad), as Bullet's effective limits give them. */
  readonly jointMid: Float64Array;
  readonly jointHalf: Float64Array;
  readonly jointLower: Float64Array;
  readonly jointUpper: Float64Array;
  /** Rest angle per hinge (rad). */
  readonly restRad: Float64Array;
}

export function createSpiderModel(massPreset: MassPreset = 'paper'): SpiderModel {
  const bodies = ARACHNOID_BODIES.map((b) => ({ ...b, mass: MASSES[massPreset][b.name] ?? 1 }));
  const names = new Map(bodies.map((b, i) => [b.name, i]));
  const idx = (n: string): number => {
    const i = names.get(n);
    if (i === undefined) throw new Error(`arachnoid has no body named ${n}`);
    return i;
  };
  const hinges = ARACHNOID_HINGES;
  const hingeOfChild = new Map(hinges.map((h, i) => [h.bodyA, i]));
  const actuated: number[] = [];
  for (const kind of JOINT_KINDS) {
    for (const leg of LEGS) {
      const h = hingeOfChild.get(kind + leg);
      if (h === undefined || !hinges[h].active) throw new Error(`arachnoid lacks actuated joint ${kind}${leg}`);
      actuated.push(h);
    }
  }
  const n = actuated.length;
  if (n !== ACTUATED_JOINTS) throw new Error(`arachnoid has ${n} actuated joints, expected ${ACTUATED_JOINTS}`);
  const jointMid = new Float64Array(n);
  const jointHalf = new Float64Array(n);
  const jointLower = new Float64Array(n);
  const jointUpper = new Float64Array(n);
  actuated.forEach((h, j) => {
    const [lo, hi] = effectiveLimits(hinges[h]);
    jointLower[j] = lo;
    jointUpper[j] = hi;
    jointMid[j] = (lo + hi) / 2;
    jointHalf[j] = (hi - lo) / 2;
  });
  return Object.freeze({
    massPreset,
    bodies,
    hinges,
    hingeBodies: hinges.map((h) => [idx(h.bodyA), idx(h.bodyB)] as const),
    sternum: idx('Sternum'),
    feet: LEGS.map((leg) => idx('Tarsus' + leg)),
    vital: bodies.flatMap((b, i) => (VITAL_PREFIXES.some((p) => b.name.startsWith(p)) ? [i] : [])),
    actuated,
    held: hinges.flatMap((h, i) => (h.active ? [] : [i])),
    jointMid,
    jointHalf,
    jointLower,
    jointUpper,
    restRad: Float64Array.from(hinges, (h) => (h.restDeg * Math.PI) / 180),
  });
}

/**
 * Bullet's btAngularLimit: halfRange = (hi - lo) / 2, centre = normalize(lo + halfRange);
 * getLower/UpperLimit = normalize(centre -/+ halfRange). Computed in float32 like Bullet.
 */
export function effectiveLimits(h: HingeData): [number, number] {
  const f = Math.fround;
  const half = f(f(h.upperRad - h.lowerRad) / 2);
  const centre = normalizeAngle(f(h.lowerRad + half));
  return [normalizeAngle(f(centre - half)), normalizeAngle(f(centre + half))];
}

function normalizeAngle(a: number): number {
  const twoPi = 2 * Math.PI;
  let x = a % twoPi;
  if (x < -Math.PI) x += twoPi;
  else if (x > Math.PI) x -= twoPi;
  return Math.fround(x);
}

/** Plain data describing the arachnoid, as imported from the original model. */
export type Vec3 = readonly [number, number, number] | readonly number[];
export type Rows3 = readonly (readonly number[])[];

export type ShapeData =
  | { readonly type: 'box'; readonly halfExtents: Vec3; readonly margin: number }
  | { readonly type: 'sphere'; readonly radius: number }
  /** Cone along the body's local z (btConeShapeZ), centred on its bounding box. */
  | { readonly type: 'coneZ'; readonly radius: number; readonly height: number; readonly margin: number };

export interface BodyData {
  readonly name: string;
  readonly shape: ShapeData;
  /** Mass the original code used (kg). Mass presets override it. */
  readonly originalMass: number;
  readonly friction: number;
  /** World position of the centre of mass at the initial pose (engine frame, m). */
  readonly origin: Vec3;
  /** World rotation at the initial pose, as matrix rows (engine frame). */
  readonly basisRows: Rows3;
  /** Bullet collision group and mask (16-bit). */
  readonly group: number;
  readonly mask: number;
}

export interface FrameData {
  readonly origin: Vec3;
  readonly basisRows: Rows3;
}

export interface HingeData {
  /** Child body. */
  readonly bodyA: string;
  /** Parent body. */
  readonly bodyB: string;
  readonly frameA: FrameData;
  readonly frameB: FrameData;
  readonly lowerRad: number;
  readonly upperRad: number;
  /** Whether Bullet really enforces the limit (false when lo > hi: a free hinge). */
  readonly limitEffective: boolean;
  readonly softness: number;
  readonly biasFactor: number;
  readonly relaxation: number;
  /** Angle the preparation phase poses, and held parts keep (deg). */
  readonly restDeg: number;
  /** Driven by the controller (the 40 leg joints) or held at rest (hip, neck, abdomen, head). */
  readonly active: boolean;
}

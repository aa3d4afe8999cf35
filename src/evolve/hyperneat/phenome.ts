/**
 * What a decoded controller is to everything that runs it (the control loop, episodes, the
 * driver): SharpNEAT's phenome, a black box from the 56 substrate inputs to the 56 outputs.
 * It lives here, beside the decoders that make phenomes, so that hyperneat/ needs nothing from
 * the episode room above it.
 */
/** A controller as a black box (SharpNEAT's phenome): 56 inputs in, 56 outputs out. */
export interface Phenome {
  /** One control tick: reads inputs[0..55], writes outputs[0..55]. */
  tick(inputs: Float64Array, outputs: Float64Array): void;
  /** Seconds over which its commands are blended in after it takes over (soft-start.ts); absent: 0. */
  readonly softStart?: number;
  /** Its joint outputs are offsets from the rest pose, scaled by this (rest-offset.ts); absent: absolute commands. */
  readonly restOffset?: number;
}

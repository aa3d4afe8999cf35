/**
 * A soft start: for its first `softStart` seconds after it takes over, a controller's joint
 * commands are blended from the commands in force when it took over (the rest pose at an
 * episode's start, the previous controller's last commands at a switch) to its own, linearly
 * (control-loop.ts applies it; the network itself runs unchanged from the first tick).
 *
 * Why (session 14, issue 10): a rhythm walker that walks 20 units in 10 s from the rest pose
 * fell within 3 s from 13 of 16 starts perturbed by 0.01 rad, at the jolt of its first
 * commands; the same controller with a 1 s blend fell from 1 of them (`arachne rank
 * --soft-start 1`, docs/RESULTS.md, session 14). Evolving with the blend lets selection shape a gait
 * that begins gently instead of one that survives a lucky start.
 *
 * The blend is part of what a genome file's controller is (genome-schema.ts `controller.softStart`;
 * absent: 0, none), so files from before it replay exactly as recorded.
 */
import type { Phenome } from './phenome.js';

/** Longest soft start a file may ask for (s). */
export const MAX_SOFT_START = 5;

/** `inner`, marked with its soft start; the tick is inner's (stateless, so it may be cached). */
export class SoftStartPhenome implements Phenome {
  constructor(readonly inner: Phenome, readonly softStart: number) {
    if (!(softStart > 0 && softStart <= MAX_SOFT_START)) throw new RangeError(`softStart must be in (0, ${MAX_SOFT_START}] s (got ${softStart})`);
  }

  get restOffset(): number | undefined {
    return this.inner.restOffset;
  }

  tick(inputs: Float64Array, outputs: Float64Array): void {
    this.inner.tick(inputs, outputs);
  }
}

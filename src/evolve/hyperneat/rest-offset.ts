/**
 * Commands measured from the rest pose: a controller marked with `restOffset` S has each joint
 * output o (in [-1, 1]) read as the command rest + S x o (in units of the joint's half range,
 * clamped to [-1, 1]), where the plain scheme reads o itself. So a network that outputs 0 holds
 * the standing pose, and S bounds how far it may move from it. The control loop applies it
 * (control-loop.ts); the network itself runs unchanged.
 *
 * Why (session 22, issue 9): the rest pose stops the walker faster than any evolved stander
 * (scripts/stop-probe.mts: p50 / p95 0.97 / 1.93 s against 1.37 / 2.37) and, held, keeps it still
 * (settled speed 0.009 against 0.05), but standers evolved on absolute commands never found that
 * stance: their zero is each joint's mid-range. Actions as offsets from a nominal pose are the
 * usual practice in learning legged control (residual policies), and keep the stander evolved.
 *
 * Part of what a genome file's controller is (genome-schema.ts `controller.restOffset`; absent:
 * none, commands are absolute), so files from before it replay exactly as recorded.
 */
import type { Phenome } from './phenome.js';

/** The largest offset scale a file may ask for (units of the joints' half ranges). */
export const MAX_REST_OFFSET = 1;

export function checkedRestOffset(s: number): number {
  if (!(Number.isFinite(s) && s > 0 && s <= MAX_REST_OFFSET)) throw new RangeError(`restOffset must be in (0, ${MAX_REST_OFFSET}] (got ${s})`);
  return s;
}

/** `inner`, marked to command offsets from the rest pose; the tick is inner's (stateless, so it may be cached). */
export class RestOffsetPhenome implements Phenome {
  readonly restOffset: number;
  constructor(readonly inner: Phenome, restOffset: number) {
    this.restOffset = checkedRestOffset(restOffset);
  }

  get softStart(): number | undefined {
    return this.inner.softStart;
  }

  tick(inputs: Float64Array, outputs: Float64Array): void {
    this.inner.tick(inputs, outputs);
  }
}

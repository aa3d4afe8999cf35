/**
 * A controller: what a genome file describes, made runnable. The genome's CPPN
 * is decoded on the substrate into a flat network (the phenome); the IO
 * settings say how the 56 inputs are filled (oscillator or constants).
 */
import { decode } from './decoder.js';
import { CompiledCppn } from '../genome/cppn.js';
import { RhythmPhenome, decodeRhythm } from './rhythm.js';
import type { CppnGenome } from '../genome/genome-types.js';
import type { SubstrateSettings } from './substrate.js';
import type { Phenome } from './phenome.js';
import type { Oscillator } from '../../sim/sensors.js';
import { MirroredPhenome } from './mirror.js';
import { SoftStartPhenome } from './soft-start.js';
import { RestOffsetPhenome } from './rest-offset.js';

export interface ControllerSpec {
  genome: CppnGenome;
  substrate: SubstrateSettings;
  oscillator: Oscillator;
  /** Run the controller's mirror image (mirror.ts: left and right legs swapped): a left turner turns right. */
  mirror?: boolean;
  /** Blend its commands in over this many seconds after it takes over (soft-start.ts); absent: 0. */
  softStart?: number;
  /** Its joint outputs are offsets from the rest pose, scaled by this (rest-offset.ts); absent: absolute commands. */
  restOffset?: number;
}

/** What makes two specs the same phenome (a cache key, with the math rule in force added by the caller). */
export function phenomeKey(spec: ControllerSpec): unknown[] {
  return [spec.genome, spec.substrate, spec.oscillator, spec.mirror === true, spec.softStart ?? 0, ...(spec.restOffset ? [spec.restOffset] : [])];
}

export function buildPhenome(spec: ControllerSpec): Phenome {
  const p = plainPhenome(spec);
  const q = spec.mirror ? new MirroredPhenome(p) : p;
  const r = spec.restOffset ? new RestOffsetPhenome(q, spec.restOffset) : q;
  return spec.softStart ? new SoftStartPhenome(r, spec.softStart) : r;
}

function plainPhenome(spec: ControllerSpec): Phenome {
  if (spec.oscillator !== 'rhythm') return decode(spec.genome, spec.substrate);
  const cppn = new CompiledCppn(spec.genome);
  return new RhythmPhenome(decode(cppn, spec.substrate), decodeRhythm(cppn));
}

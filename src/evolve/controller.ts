/**
 * A controller: what a genome file describes, made runnable. The genome's CPPN
 * is decoded on the substrate into a flat network (the phenome); the IO
 * settings say how the 56 inputs are filled (oscillator or constants).
 */
import { decode } from './decoder.js';
import type { CppnGenome } from './genome-types.js';
import type { SubstrateSettings } from './substrate.js';
import type { Phenome } from './control-loop.js';
import type { Oscillator } from '../sim/sensors.js';
import { baseTask, type TaskName } from './tasks.js';

export interface ControllerSpec {
  genome: CppnGenome;
  substrate: SubstrateSettings;
  oscillator: Oscillator;
}

/** Walking and turning use the sine/cosine clock and output feedback (Walking08); standing uses constants (Standing0304). */
export function oscillatorForTask(task: TaskName): Oscillator {
  return baseTask(task) === 'stand' ? 'constant' : 'sincos';
}

export function buildPhenome(spec: ControllerSpec): Phenome {
  return decode(spec.genome, spec.substrate);
}

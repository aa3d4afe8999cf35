/**
 * A controller: what a genome file describes, made runnable. The genome's CPPN
 * is decoded on the substrate into a flat network (the phenome); the IO
 * settings say how the 56 inputs are filled (oscillator or constants).
 */
import { decode } from './decoder.js';
import { CompiledCppn } from './cppn.js';
import { RhythmPhenome, decodeRhythm } from './rhythm.js';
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

/**
 * Which IO scheme a training run gives its controllers (sensors.ts): 'paper' the original's
 * (Walking08's clock and feedback, Standing0304's constants); 'rhythm' Arachne's input rule 2,
 * with the evolved joint rhythm for walkers and turners. A config or checkpoint without one is 'paper'.
 */
export type IoScheme = 'paper' | 'rhythm';
export const IO_SCHEMES: readonly IoScheme[] = ['paper', 'rhythm'];

/** A task's oscillator under a scheme: standing gets constants, walking and turning the clock. */
export function oscillatorForTask(task: TaskName, scheme: IoScheme = 'paper'): Oscillator {
  const stand = baseTask(task) === 'stand';
  if (scheme === 'rhythm') return stand ? 'steady' : 'rhythm';
  return stand ? 'constant' : 'sincos';
}

/** The input slots a scheme feeds back from the previous outputs (genome file controller.feedbackSlots). */
export function feedbackSlotsFor(oscillator: Oscillator): number[] {
  return oscillator === 'sincos' || oscillator === 'rhythm' ? [4, 5, 6] : [];
}

export function buildPhenome(spec: ControllerSpec): Phenome {
  if (spec.oscillator !== 'rhythm') return decode(spec.genome, spec.substrate);
  const cppn = new CompiledCppn(spec.genome);
  return new RhythmPhenome(decode(cppn, spec.substrate), decodeRhythm(cppn));
}

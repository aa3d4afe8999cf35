/**
 * The one table of controller kinds. A task trains one of two kinds, keyed by its base task:
 * standers (stand, stand_after_walk, stop_after_walk) and movers (walk, turn_left, turn_right, walk_after_stand, walk_steer).
 * A kind fixes the substrate, the NEAT preset and, per IO scheme, the oscillator; the oscillator in
 * turn fixes which input slots feed back the previous outputs (a genome file's
 * controller.feedbackSlots, checked against it). Everything that needs one of these reads it here.
 */
import type { Oscillator } from '../../sim/sensors.js';
import { STANDING_PRESET, WALKING_PRESET, type NeatParams } from '../neat/index.js';
import { standSubstrate, walkSubstrate, type SubstrateSettings } from '../hyperneat/substrate.js';
import { baseTask, isTaskName, type TaskName } from './task-registry.js';

/**
 * Which IO scheme a training run gives its controllers (sensors.ts): 'paper' the original's
 * (Walking08's clock and feedback, Standing0304's constants); 'rhythm' Arachne's input rule 2,
 * with the evolved joint rhythm for movers. A config or checkpoint without one is 'paper'.
 */
export type IoScheme = 'paper' | 'rhythm';
export const IO_SCHEMES: readonly IoScheme[] = ['paper', 'rhythm'];

export type ControllerKindName = 'stander' | 'mover';

export interface ControllerKind {
  name: ControllerKindName;
  /** The original's substrate for this kind (Standing0304 / Walking08). */
  substrate: () => SubstrateSettings;
  /** The original experiment's NEAT parameters. */
  neat: Readonly<NeatParams>;
  oscillator: Readonly<Record<IoScheme, Oscillator>>;
}

export const CONTROLLER_KINDS: Readonly<Record<ControllerKindName, ControllerKind>> = Object.freeze({
  stander: { name: 'stander', substrate: standSubstrate, neat: STANDING_PRESET, oscillator: { paper: 'constant', rhythm: 'steady' } },
  mover: { name: 'mover', substrate: walkSubstrate, neat: WALKING_PRESET, oscillator: { paper: 'sincos', rhythm: 'rhythm' } },
});

/** The kind a task trains; a name that is no task gets the mover kind (the original's default substrate). */
export function controllerKind(task: TaskName | string): ControllerKind {
  return isTaskName(task) && baseTask(task) === 'stand' ? CONTROLLER_KINDS.stander : CONTROLLER_KINDS.mover;
}

/** A task's oscillator under a scheme. */
export function oscillatorForTask(task: TaskName, scheme: IoScheme = 'paper'): Oscillator {
  return controllerKind(task).oscillator[scheme];
}

/** The input slots an oscillator feeds back from the previous outputs (those observe() leaves alone). */
export function feedbackSlotsFor(oscillator: Oscillator): number[] {
  return oscillator === 'sincos' || oscillator === 'rhythm' ? [4, 5, 6] : [];
}

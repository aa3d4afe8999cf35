/**
 * The built-in "rest" controller: it holds every joint at its rest angle (sim/rest-pose.ts) and
 * leaves the other outputs alone, so a walker's feedback memory survives a visit to it. The page
 * and `arachne drive` run it for a bridge via "rest" (drive/transitions.ts); training runs it
 * after a lead (lead.ts LeadRequest.rest), so a candidate learns to take over from it.
 */
import { restPoseActions } from '../../sim/rest-pose.js';
import { JOINT_SLOT } from '../../sim/sensors.js';
import type { SpiderModel } from '../../sim/model.js';
import type { Phenome } from './control-loop.js';
import type { DriverController } from './driver.js';

export function restPhenome(model: SpiderModel): Phenome {
  const targets = restPoseActions(model);
  return { tick: (_inputs, outputs) => outputs.set(targets, JOINT_SLOT) };
}

/** The rest pose as a driver's controller (a bridge's "rest", a set's `"stand": "rest"`, `switch --stand rest`). */
export function restController(model: SpiderModel): DriverController {
  return { phenome: restPhenome(model), oscillator: 'constant' };
}

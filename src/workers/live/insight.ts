/**
 * The Insight tab's work, done in the live worker so decoding and scoring never block the page:
 * the substrate network a genome file decodes to, and the file's score with its fitness terms.
 */
import * as Comlink from 'comlink';
import type { AmmoModule } from '../../sim/ammo-types.js';
import { JSON_ORDER_TRAINING_SIM_PARAMS, validateSimParams } from '../../sim/params.js';
import { recordedEvaluation, validateGenomeFile, type GenomeFile } from '../../evolve/genome-file.js';
import { decode } from '../../evolve/decoder.js';
import { EvalContext, type EvalResult } from '../../evolve/evaluate.js';
import { TASK_RULES, type TaskName } from '../../evolve/tasks.js';
import { MATH_RULE } from '../../core/det-math.js';

export interface SubstrateLinks {
  sources: Int32Array;
  targets: Int32Array;
  weights: Float64Array;
}

/** The decoded network's links, for drawing; their buffers are transferred. */
export function substrateLinks(raw: GenomeFile): SubstrateLinks {
  const file = validateGenomeFile(raw);
  const net = decode(file.cppn.genome, file.substrate);
  const links = net.linkArrays();
  return Comlink.transfer(links, [links.sources.buffer, links.targets.buffer, links.weights.buffer] as ArrayBuffer[]);
}

/**
 * Scores a genome file on its task as training would: a fresh world, `seconds` of control, the
 * given seed; in the file's own physics, or training's with `defaultPhysics`.
 */
export function evaluateFile(ammo: AmmoModule, raw: GenomeFile, seconds: number, seed: number, defaultPhysics: boolean): EvalResult {
  const file = validateGenomeFile(raw);
  const simParams = validateSimParams(defaultPhysics ? { ...JSON_ORDER_TRAINING_SIM_PARAMS } : file.params.sim);
  if (!simParams.ok) throw new Error(simParams.errors.join('; '));
  const recorded = recordedEvaluation(file);
  const ctx = new EvalContext(ammo);
  try {
    return ctx.evaluate({
      index: 0, genome: file.cppn.genome, substrate: file.substrate, oscillator: file.controller.oscillator,
      task: file.task as TaskName, sim: simParams.params, seconds, seed,
      // The file's own physics scores under its own rules (reproducing its record); training physics under today's.
      rules: defaultPhysics ? TASK_RULES : recorded.rules,
      // Likewise the math rule: the file's own (its record, 'native' before the field) or today's.
      math: defaultPhysics ? MATH_RULE : recorded.math,
      ...(recorded.stallSeconds ? { stallSeconds: recorded.stallSeconds } : {}),
    });
  } finally {
    ctx.dispose();
  }
}

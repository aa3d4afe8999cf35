/**
 * The Insight tab's work, done in the live worker so decoding and scoring never block the page:
 * the substrate network a genome file decodes to, and the file's score with its fitness terms.
 */
import * as Comlink from 'comlink';
import type { AmmoModule } from '../../sim/ammo-types.js';
import { JSON_ORDER_TRAINING_SIM_PARAMS } from '../../sim/params.js';
import { validateGenomeFile, type GenomeFile } from '../../evolve/files/genome-file.js';
import { fileRequest } from '../../evolve/train/file-request.js';
import { decode } from '../../evolve/hyperneat/decoder.js';
import { EvalContext, type EvalResult } from '../../evolve/train/eval-context.js';
import { TASK_RULES } from '../../evolve/episode/tasks.js';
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
  const request = fileRequest(validateGenomeFile(raw), {
    seconds, seed,
    // The file's own physics scores under its own task and math rules (reproducing its record);
    // training physics under today's.
    ...(defaultPhysics ? { physics: JSON_ORDER_TRAINING_SIM_PARAMS, rules: TASK_RULES, math: MATH_RULE } : {}),
    // As Insight has always scored: the controller alone, with no lead-in and no kicks.
    lead: null, kicks: null,
  });
  const ctx = new EvalContext(ammo);
  try {
    return ctx.evaluate(request);
  } finally {
    ctx.dispose();
  }
}

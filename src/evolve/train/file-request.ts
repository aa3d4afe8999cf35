/**
 * The evaluation request of a genome file: the one place a file becomes an EvalRequest, for
 * `arachne replay`, `arachne rank`, the page's Insight score and the tests. With no overrides
 * everything is as the file records it (recordedEvaluation: physics, task, episode length, seed,
 * task rules, math rule, stall stop, kicks; and its lead-in), so evaluating the request reproduces
 * the recorded fitness. Each override changes that one thing.
 */
import { validateSimParams } from '../../sim/params.js';
import type { EvalRequest } from './eval-context.js';
import type { Kicks } from '../episode/episode.js';
import { DEFAULT_LEAD_SECONDS, drawLeadSeconds, drawRestSeconds, type LeadRequest } from '../episode/lead.js';
import { drawHandoffAt, drawHandoffSeconds } from '../episode/handoff.js';
import { isTaskName, type TaskName, type TaskRules } from '../episode/tasks.js';
import { controllerSpecOf, recordedEvaluation, type GenomeFile } from '../files/genome-file.js';
import type { MathRule } from '../../core/det-math.js';

export interface FileRequestOverrides {
  /** Request index (results are matched by it). @default 0 */
  index?: number;
  task?: TaskName;
  /** Control-phase seconds. */
  seconds?: number;
  seed?: number;
  rules?: TaskRules;
  math?: MathRule;
  /** Stall stop in whole seconds; 0: none. */
  stallSeconds?: number;
  /** null: no disturbances; absent: the recorded ones. */
  kicks?: Kicks | null;
  /** Physics in place of the file's `params.sim` (e.g. training's), under `sim`. */
  physics?: Readonly<Record<string, unknown>>;
  /** Physics overrides on top of the file's (or `physics`), e.g. `{ restNoise: 0.05 }`. */
  sim?: Readonly<Record<string, unknown>>;
  /** null: no follower after the candidate (its fitness without the handoff); absent: the recorded one, if any (episode/handoff.ts). */
  handoff?: null;
  /** Another controller to drive first (its genome file); null: none; absent: the recorded lead, if any. */
  lead?: GenomeFile | null;
  /**
   * Lead-in seconds. Absent: the recorded ones while the seed is the recorded one; with another
   * seed, drawn from that seed in the recorded range (DEFAULT_LEAD_SECONDS without one), as
   * training draws them, so a lead-in still depends on nothing but the request.
   */
  leadSeconds?: number;
}

/**
 * `file`'s evaluation request with `overrides`. Throws on physics that do not validate (the
 * message lists them), on a task that is not an evaluation task, and on lead-in seconds given
 * for an evaluation without a lead.
 */
export function fileRequest(file: GenomeFile, overrides: FileRequestOverrides = {}): EvalRequest {
  const o = overrides;
  const recorded = recordedEvaluation(file);
  const task = o.task ?? file.task;
  if (!isTaskName(task)) throw new Error(`cannot evaluate task ${task}`);
  const sim = validateSimParams({ ...(o.physics ?? file.params.sim), ...o.sim });
  if (!sim.ok) throw new Error(sim.errors.join('; '));
  const seed = o.seed ?? recorded.seed;
  const stallSeconds = o.stallSeconds ?? recorded.stallSeconds;
  const kicks = o.kicks === null ? undefined : o.kicks ?? recorded.kicks;
  const lead = leadOf(file, o, seed);
  // The recorded follower, for its recorded seconds (another seed: drawn from the recorded range).
  const h = o.handoff === null ? undefined : file.handoff;
  const recordedSeed = o.seed === undefined;
  const at = !h?.atRange ? undefined : recordedSeed ? h.at : drawHandoffAt(seed, h.atRange);
  const handoff = h ? {
    ...controllerSpecOf(h), seconds: recordedSeed ? h.seconds : drawHandoffSeconds(seed, h.secondsRange), weight: h.weight, speed: h.speed,
    ...(at !== undefined ? { at } : {}),
  } : undefined;
  return {
    index: o.index ?? 0,
    ...controllerSpecOf({ genome: file.cppn.genome, substrate: file.substrate, controller: file.controller }),
    task, sim: sim.params,
    seconds: o.seconds ?? recorded.seconds,
    seed,
    rules: o.rules ?? recorded.rules,
    math: o.math ?? recorded.math,
    ...(stallSeconds ? { stallSeconds } : {}),
    ...(kicks ? { kicks } : {}),
    ...(lead ? { lead } : {}),
    ...(handoff ? { handoff } : {}),
  };
}

/** A lead genome file's part of a request (all but its seconds): the one place a lead file becomes one (training's pool too). */
export function leadSpec(lead: GenomeFile): Omit<LeadRequest, 'seconds'> {
  return controllerSpecOf({ genome: lead.cppn.genome, substrate: lead.substrate, controller: lead.controller });
}

function leadOf(file: GenomeFile, o: FileRequestOverrides, seed: number): LeadRequest | undefined {
  const spec = o.lead === null ? undefined
    : o.lead ? leadSpec(o.lead)
      : file.lead ? controllerSpecOf(file.lead)
        : undefined;
  if (!spec) {
    if (o.leadSeconds !== undefined) throw new Error('lead-in seconds given, but the evaluation has no lead');
    return undefined;
  }
  const seconds = o.leadSeconds
    ?? (o.seed === undefined && file.lead ? file.lead.seconds : drawLeadSeconds(seed, file.lead?.secondsRange ?? DEFAULT_LEAD_SECONDS));
  // The recorded chain before the recorded lead runs as recorded (whatever the seed: its draw range is the run's, not the file's).
  const before = o.lead === undefined && file.lead?.before?.length
    ? file.lead.before.map((b) => ({ ...controllerSpecOf(b), seconds: b.seconds }))
    : [];
  // The recorded rest after the recorded lead, as recorded (with another seed: drawn from the recorded range).
  const restRange = o.lead === undefined ? file.lead?.restRange : undefined;
  const rest = !restRange ? 0 : o.seed === undefined ? file.lead!.rest ?? 0 : drawRestSeconds(seed, restRange);
  return { ...spec, seconds, ...(before.length ? { before } : {}), ...(rest > 0 ? { rest } : {}) };
}

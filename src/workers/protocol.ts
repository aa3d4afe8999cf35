/**
 * The evaluation workers' message protocol (version 1), checked with valibot
 * on both sides: a worker never trusts what arrives, nor the pool what comes back.
 *
 *   pool -> worker  { v: 1, type: 'init', wasmModule? }      (browser: compiled Bullet)
 *                   { v: 1, type: 'evaluate', job, request }  (request.lead optional: genome,
 *                                                              substrate, oscillator, seconds, before?)
 *   worker -> pool  { v: 1, type: 'ready' }
 *                   { v: 1, type: 'result', job, result }
 *                   { v: 1, type: 'error', job, message }   (job -1: the worker itself failed)
 */
import { MAX_SOFT_START } from '../evolve/hyperneat/soft-start.js';
import { MAX_REST_OFFSET } from '../evolve/hyperneat/rest-offset.js';
import * as v from 'valibot';
import { TASKS, TASK_RULES_VERSIONS } from '../evolve/episode/task-registry.js';
import type { EvalRequest, EvalResult } from '../evolve/train/eval-context.js';
import { genomeProblems } from '../evolve/neat/genome-ops.js';
import type { CppnGenome } from '../evolve/genome/genome-types.js';
import { MAX_BEFORE, MAX_LEAD_SECONDS, MAX_REST_SECONDS } from '../evolve/episode/lead.js';
import { MAX_HANDOFF_SECONDS, MAX_HANDOFF_SPEED, MIN_HANDOFF_AT } from '../evolve/episode/handoff.js';
import { OSCILLATORS, type Oscillator } from '../sim/sensors.js';
import { MATH_RULES } from '../core/det-math.js';

export const PROTOCOL_VERSION = 1;

const finite = v.pipe(v.number(), v.finite());
const SoftStartShape = v.optional(v.pipe(finite, v.minValue(0), v.maxValue(MAX_SOFT_START)));
const RestOffsetShape = v.optional(v.pipe(finite, v.gtValue(0), v.maxValue(MAX_REST_OFFSET)));
const record = v.record(v.string(), finite);

const GenomeShape = v.object({ nodes: v.pipe(v.array(v.any()), v.maxLength(5000)), connections: v.pipe(v.array(v.any()), v.maxLength(50000)) });
const SubstrateShape = v.object({
  maxWeight: finite,
  hiddenActivation: v.string(),
  outputActivation: v.string(),
  links: v.record(v.string(), v.boolean()),
  passesPerTick: v.pipe(v.number(), v.integer(), v.minValue(1), v.maxValue(64)),
});
const OscillatorShape = v.picklist(OSCILLATORS as Oscillator[]);

/** One controller of a lead-in (evolve/episode/lead.ts LeadStep). */
const LeadStepShape = v.object({
  genome: GenomeShape,
  substrate: SubstrateShape,
  oscillator: OscillatorShape,
  mirror: v.optional(v.boolean()),
  softStart: SoftStartShape,
  restOffset: RestOffsetShape,
  seconds: v.pipe(finite, v.minValue(0), v.maxValue(MAX_LEAD_SECONDS)),
});

const RequestSchema = v.object({
  index: v.pipe(v.number(), v.integer(), v.minValue(0)),
  genome: GenomeShape,
  substrate: SubstrateShape,
  oscillator: OscillatorShape,
  mirror: v.optional(v.boolean()),
  softStart: SoftStartShape,
  restOffset: RestOffsetShape,
  task: v.picklist(TASKS),
  rules: v.optional(v.picklist(TASK_RULES_VERSIONS)),
  math: v.optional(v.picklist(MATH_RULES)),
  stallSeconds: v.optional(v.pipe(v.number(), v.integer(), v.minValue(0), v.maxValue(3600))),
  sim: v.record(v.string(), v.union([finite, v.string()])),
  seconds: v.pipe(v.number(), v.minValue(0), v.maxValue(3600)),
  seed: v.pipe(v.number(), v.integer()),
  kicks: v.optional(v.object({
    count: v.pipe(v.number(), v.integer(), v.minValue(0), v.maxValue(1000)),
    strength: v.pipe(finite, v.minValue(0), v.maxValue(2)),
  })),
  lead: v.optional(v.object({
    ...LeadStepShape.entries,
    before: v.optional(v.pipe(v.array(LeadStepShape), v.maxLength(MAX_BEFORE))),
    rest: v.optional(v.pipe(finite, v.minValue(0), v.maxValue(MAX_REST_SECONDS))),
  })),
  handoff: v.optional(v.object({
    ...LeadStepShape.entries,
    seconds: v.pipe(finite, v.gtValue(0), v.maxValue(MAX_HANDOFF_SECONDS)),
    weight: v.pipe(finite, v.minValue(0), v.maxValue(1)),
    speed: v.pipe(finite, v.gtValue(0), v.maxValue(MAX_HANDOFF_SPEED)),
    at: v.optional(v.pipe(finite, v.minValue(MIN_HANDOFF_AT), v.maxValue(MAX_LEAD_SECONDS))),
  })),
});

const ResultSchema = v.object({
  index: v.pipe(v.number(), v.integer(), v.minValue(0)),
  fitness: v.pipe(finite, v.minValue(0)),
  terms: record,
  fell: v.boolean(),
  fellAt: v.nullable(finite),
  distance: finite,
  nan: v.boolean(),
  hash: v.string(),
  error: v.optional(v.string()),
  ticks: v.optional(v.pipe(v.number(), v.integer(), v.minValue(0))),
});

const ToWorker = v.variant('type', [
  v.object({ v: v.literal(PROTOCOL_VERSION), type: v.literal('init'), wasmModule: v.optional(v.any()) }),
  v.object({ v: v.literal(PROTOCOL_VERSION), type: v.literal('evaluate'), job: v.number(), request: RequestSchema }),
]);

const FromWorker = v.variant('type', [
  v.object({ v: v.literal(PROTOCOL_VERSION), type: v.literal('ready') }),
  v.object({ v: v.literal(PROTOCOL_VERSION), type: v.literal('result'), job: v.number(), result: ResultSchema }),
  v.object({ v: v.literal(PROTOCOL_VERSION), type: v.literal('error'), job: v.number(), message: v.string() }),
]);

export type ToWorkerMessage =
  | { v: 1; type: 'init'; wasmModule?: WebAssembly.Module }
  | { v: 1; type: 'evaluate'; job: number; request: EvalRequest };
export type FromWorkerMessage =
  | { v: 1; type: 'ready' }
  | { v: 1; type: 'result'; job: number; result: EvalResult }
  | { v: 1; type: 'error'; job: number; message: string };

function describe(issues: readonly v.BaseIssue<unknown>[]): string {
  return issues.slice(0, 3).map((i) => `${v.getDotPath(i) ?? '(root)'}: ${i.message}`).join('; ');
}

export function parseToWorker(msg: unknown): ToWorkerMessage {
  const r = v.safeParse(ToWorker, msg);
  if (!r.success) throw new Error(`bad message to worker: ${describe(r.issues)}`);
  const m = r.output as ToWorkerMessage;
  if (m.type === 'evaluate') {
    const problems = genomeProblems(m.request.genome as CppnGenome);
    if (problems.length) throw new Error(`bad genome in request ${m.request.index}: ${problems.slice(0, 3).join('; ')}`);
    const lead = m.request.lead;
    const leadProblems = lead ? [lead, ...(lead.before ?? [])].flatMap((g) => genomeProblems(g.genome as CppnGenome)) : [];
    if (leadProblems.length) throw new Error(`bad lead genome in request ${m.request.index}: ${leadProblems.slice(0, 3).join('; ')}`);
  }
  return m;
}

export function parseFromWorker(msg: unknown): FromWorkerMessage {
  const r = v.safeParse(FromWorker, msg);
  if (!r.success) throw new Error(`bad message from worker: ${describe(r.issues)}`);
  return r.output as FromWorkerMessage;
}

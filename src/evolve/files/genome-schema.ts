/**
 * The valibot schema of the Arachne genome file, version 1 (see genome-file.ts for the format
 * description, loading and saving). Shape only: cross-field rules (genome structure, network and
 * genome agreeing) are checked in genome-file.ts after the shape is known to be right.
 *
 * Every object is strict (unknown keys are errors: a typo must not pass silently), every number
 * finite, every list and string bounded, so a hostile or corrupt file costs little to reject.
 */
import { MAX_SOFT_START } from '../hyperneat/soft-start.js';
import { MAX_REST_OFFSET } from '../hyperneat/rest-offset.js';
import * as v from 'valibot';
import { ACTIVATION_NAMES } from '../genome/activations.js';
import { SQUASH_NAMES } from './neataptic-cppn.js';
import { TASKS, TASK_RULES_VERSIONS } from '../episode/task-registry.js';
import { OSCILLATORS, type Oscillator } from '../../sim/sensors.js';
import { MATH_RULES } from '../../core/det-math.js';
import { MAX_BEFORE, MAX_REST_SECONDS } from '../episode/lead.js';
import { MAX_HANDOFF_SECONDS, MAX_HANDOFF_SPEED, MIN_HANDOFF_AT } from '../episode/handoff.js';

export const GENOME_FORMAT = 'arachne-genome';
export const GENOME_VERSION = 1;

/** Tasks a genome file may name (the task registry's list). */
export const GENOME_TASKS: readonly string[] = TASKS;

export const GENOME_LIMITS = Object.freeze({
  /** Characters of JSON text (about 2 MB). */
  textChars: 2 * 1024 * 1024,
  nodes: 5000,
  connections: 50000,
  /** Entries per params / terms record. */
  recordEntries: 500,
  /** Characters of a short string value. */
  shortString: 200,
  /** |weight| and |slope| above this are garbage, not evolution (MultiNEAT clamps to MaxWeight). */
  magnitude: 1e6,
});

const L = GENOME_LIMITS;
const finite = v.pipe(v.number(), v.finite());
const bounded = v.pipe(v.number(), v.finite(), v.minValue(-L.magnitude), v.maxValue(L.magnitude));
const count = (max: number) => v.pipe(v.number(), v.integer(), v.minValue(0), v.maxValue(max));
const id = count(Number.MAX_SAFE_INTEGER);
const shortString = v.pipe(v.string(), v.maxLength(L.shortString));
const key = v.pipe(v.string(), v.minLength(1), v.maxLength(64));
const list = <T extends v.GenericSchema>(item: T, max: number) => v.pipe(v.array(item), v.maxLength(max));

const activation = v.picklist(ACTIVATION_NAMES, 'unknown activation name');

export const NodeGeneSchema = v.strictObject({
  id,
  kind: v.picklist(['input', 'bias', 'hidden', 'output']),
  activation,
  slope: bounded,
  shift: bounded,
  splitY: finite,
});

export const ConnectionGeneSchema = v.strictObject({
  innovation: id,
  from: id,
  to: id,
  weight: bounded,
  enabled: v.boolean(),
  recurrent: v.boolean(),
});

export const CppnGenomeSchema = v.strictObject({
  nodes: list(NodeGeneSchema, L.nodes),
  connections: list(ConnectionGeneSchema, L.connections),
});

/** neataptic's Network.toJSON(), restricted to what a CPPN can be: no gates, no dropout, no biases. */
export const NetworkSchema = v.strictObject({
  nodes: list(v.strictObject({
    bias: v.literal(0, 'a CPPN node bias must be 0 (MultiNEAT ignores CPPN biases)'),
    type: v.picklist(['input', 'hidden', 'output']),
    squash: v.picklist(Object.values(SQUASH_NAMES), 'unknown activation (squash) name'),
    mask: v.literal(1),
    index: v.optional(count(L.nodes)),
  }), L.nodes),
  connections: list(v.strictObject({
    weight: bounded,
    from: count(L.nodes),
    to: count(L.nodes),
    gater: v.null('a CPPN has no gated connections'),
  }), L.connections),
  input: count(L.nodes),
  output: count(L.nodes),
  dropout: v.literal(0),
});

export const SubstrateSchema = v.strictObject({
  maxWeight: v.pipe(v.number(), v.finite(), v.gtValue(0), v.maxValue(1000)),
  hiddenActivation: activation,
  outputActivation: activation,
  links: v.strictObject({
    inputHidden: v.boolean(), inputOutput: v.boolean(), hiddenHidden: v.boolean(), hiddenOutput: v.boolean(),
    outputHidden: v.boolean(), outputOutput: v.boolean(), loopedHidden: v.boolean(), loopedOutput: v.boolean(),
  }),
  passesPerTick: v.pipe(v.number(), v.integer(), v.minValue(1), v.maxValue(64)),
});

export const ControllerSchema = v.strictObject({
  /** Input slots that receive the previous tick's output of the same slot (walk: 4, 5, 6). */
  feedbackSlots: list(count(55), 56),
  /** The IO scheme (src/sim/sensors.ts): 'sincos' / 'constant' the original's walk / stand, 'rhythm' / 'steady' Arachne's input rule 2. */
  oscillator: v.picklist(OSCILLATORS as Oscillator[], `unknown IO scheme (known: ${OSCILLATORS.join(', ')})`),
  /** Optional: run the controller's mirror image (src/evolve/hyperneat/mirror.ts); absent: false. */
  mirror: v.optional(v.boolean()),
  /** Optional: seconds over which its commands are blended in when it takes over (src/evolve/hyperneat/soft-start.ts); absent: 0. */
  softStart: v.optional(v.pipe(v.number(), v.finite(), v.minValue(0), v.maxValue(MAX_SOFT_START))),
  /** Optional: its joint outputs are offsets from the rest pose, scaled by this (src/evolve/hyperneat/rest-offset.ts); absent: absolute commands. */
  restOffset: v.optional(v.pipe(v.number(), v.finite(), v.gtValue(0), v.maxValue(MAX_REST_OFFSET))),
});

/** A parameter value: number, boolean, short string, or one level of named numbers (e.g. activation weights). */
const ParamValue = v.union([finite, v.boolean(), shortString, v.pipe(v.record(key, finite), v.maxEntries(64))]);
const ParamRecord = v.pipe(v.record(key, ParamValue), v.maxEntries(L.recordEntries));

/** Where a controller came from (the file's own, and a lead's, in `lead.provenance`). */
export const ProvenanceSchema = v.strictObject({
  /** Run seed; null when unknown (the original seeded MultiNEAT with time(0)). */
  seed: v.nullable(count(0xffffffff)),
  generation: v.nullable(count(1e9)),
  arachneVersion: shortString,
  wasmBuild: shortString,
  createdAt: v.pipe(v.string(), v.isoTimestamp('expected an ISO 8601 timestamp')),
  source: v.picklist(['arachne', 'multineat-import']),
  /** MultiNEAT genome id of an imported genome. */
  multineatGenomeId: v.optional(id),
  /** Seed of the evaluation that measured `fitness`: replaying with it reproduces the value exactly. */
  evalSeed: v.optional(count(0xffffffff)),
  /** Control-phase seconds of that evaluation. */
  episodeSeconds: v.optional(v.pipe(v.number(), v.finite(), v.gtValue(0), v.maxValue(3600))),
  /** That evaluation's stall stop (whole seconds; src/evolve/episode.ts), when it had one. */
  stallSeconds: v.optional(v.pipe(v.number(), v.integer(), v.minValue(1), v.maxValue(3600))),
  /** That evaluation's disturbances (src/evolve/episode.ts), when it had them. */
  kicks: v.optional(v.strictObject({
    count: v.pipe(v.number(), v.integer(), v.minValue(0), v.maxValue(1000)),
    strength: v.pipe(v.number(), v.finite(), v.minValue(0), v.maxValue(2)),
  })),
  /** How the fitness was aggregated over draws in training (src/evolve/robust.ts), when it was. */
  robust: v.optional(v.strictObject({
    draws: v.pipe(v.number(), v.integer(), v.minValue(1), v.maxValue(64)),
    aggregate: v.picklist(['mean', 'lowerHalfMean']),
    racing: v.boolean(),
    keep: v.pipe(v.number(), v.gtValue(0), v.maxValue(1)),
    fallFactor: v.optional(v.pipe(v.number(), v.gtValue(0), v.maxValue(1))),
  })),
  notes: v.optional(v.pipe(v.string(), v.maxLength(2000))),
});

/** A genome file's task (the file's, its lead's, a chain step's). */
const TaskField = v.picklist(GENOME_TASKS as string[], `unknown task (known: ${GENOME_TASKS.join(', ')})`);

const leadSeconds = v.pipe(v.number(), v.finite(), v.minValue(0), v.maxValue(600));
const restSeconds = v.pipe(v.number(), v.finite(), v.minValue(0), v.maxValue(MAX_REST_SECONDS));

/**
 * Optional (version 1 files without it stay valid): the controller that drove before this one in
 * the evaluation that measured `fitness` (EvalRequest.lead), so a replay can reproduce it.
 */
export const LeadSchema = v.strictObject({
  /** The lead's own task and fitness, as its file recorded them. */
  task: TaskField,
  genome: CppnGenomeSchema,
  substrate: SubstrateSchema,
  controller: ControllerSchema,
  fitness: v.pipe(v.number(), v.finite(), v.minValue(0)),
  provenance: ProvenanceSchema,
  /** The file it was read from, when trained with `--lead FILE`. */
  path: v.optional(shortString),
  /** Lead-in seconds of the evaluation that measured `fitness`. */
  seconds: leadSeconds,
  /** The range lead-in seconds were drawn from during training. */
  secondsRange: v.tuple([leadSeconds, leadSeconds]),
  /**
   * Optional: the chain of controllers that drove before the lead in that evaluation, in order
   * (lead.ts LeadRequest.before), each with its seconds; a replay runs it as recorded.
   */
  before: v.optional(v.pipe(v.array(v.strictObject({
    task: TaskField,
    genome: CppnGenomeSchema,
    substrate: SubstrateSchema,
    controller: ControllerSchema,
    path: v.optional(shortString),
    seconds: leadSeconds,
  })), v.maxLength(MAX_BEFORE))),
  /** Optional: seconds of the rest pose after the lead in that evaluation (lead.ts LeadRequest.rest), and the training's range. */
  rest: v.optional(restSeconds),
  restRange: v.optional(v.tuple([restSeconds, restSeconds])),
});

const handoffSeconds = v.pipe(v.number(), v.finite(), v.gtValue(0), v.maxValue(MAX_HANDOFF_SECONDS));
const handoffAt = v.pipe(v.number(), v.finite(), v.minValue(MIN_HANDOFF_AT), v.maxValue(3600));

/**
 * Optional: the follower that took over after this controller in the evaluation that measured
 * `fitness` (EvalRequest.handoff, episode/handoff.ts), so a replay can reproduce it.
 */
export const HandoffSchema = v.strictObject({
  task: TaskField,
  genome: CppnGenomeSchema,
  substrate: SubstrateSchema,
  controller: ControllerSchema,
  path: v.optional(shortString),
  /** Follower seconds of that evaluation, and the range training drew them from. */
  seconds: handoffSeconds,
  secondsRange: v.tuple([handoffSeconds, handoffSeconds]),
  weight: v.pipe(v.number(), v.finite(), v.minValue(0), v.maxValue(1)),
  speed: v.pipe(v.number(), v.finite(), v.gtValue(0), v.maxValue(MAX_HANDOFF_SPEED)),
  /** Optional: when the follower took over, seconds into the controller's part, and the training's range. */
  at: v.optional(handoffAt),
  atRange: v.optional(v.tuple([handoffAt, handoffAt])),
});

export const GenomeFileSchema = v.strictObject({
  format: v.literal(GENOME_FORMAT),
  version: v.literal(GENOME_VERSION),
  task: TaskField,
  cppn: v.strictObject({ network: NetworkSchema, genome: CppnGenomeSchema }),
  substrate: SubstrateSchema,
  controller: ControllerSchema,
  params: v.strictObject({ sim: ParamRecord, neat: ParamRecord }),
  fitness: v.strictObject({
    value: v.pipe(v.number(), v.finite(), v.minValue(0)),
    /** Version of the task rules that measured `value` (src/evolve/tasks.ts); absent: 2. */
    rules: v.optional(v.picklist(TASK_RULES_VERSIONS, `unknown task rules version (known: ${TASK_RULES_VERSIONS.join(', ')})`)),
    /** The math rule that measured `value` (src/core/det-math.ts); absent: 'native' (Node's Math). */
    math: v.optional(v.picklist(MATH_RULES, `unknown math rule (known: ${MATH_RULES.join(', ')})`)),
    terms: v.pipe(v.record(key, finite), v.maxEntries(L.recordEntries)),
  }),
  provenance: ProvenanceSchema,
  lead: v.optional(LeadSchema),
  handoff: v.optional(HandoffSchema),
});

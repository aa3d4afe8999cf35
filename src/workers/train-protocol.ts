/**
 * Messages between the page and its training worker (version 1), and the training record the worker
 * keeps in IndexedDB. The page only sends commands and draws what comes back; NEAT breeding,
 * checkpointing and the evaluation pool all live in the worker, off the main thread.
 *
 * Both directions are checked with valibot at the boundary (parseToTrainWorker in the worker,
 * parseFromTrainWorker in the page), and so is a record read back from IndexedDB (parseSavedRun):
 * an error names the first problems by path, e.g. `config.seed: seed must be a whole number in
 * [0, 4294967295]`. Shapes are checked here; the structure of genomes, NEAT and sim parameters,
 * genome files and the population by the validators their modules already have.
 *
 *   page -> worker  { v: 1, type: 'start', config, workers, wasmModule }
 *                   { v: 1, type: 'resume', checkpoint, workers, wasmModule }
 *                   { v: 1, type: 'pause' } | { v: 1, type: 'continue' }
 *   worker -> page  { v: 1, type: 'state', state, message? }
 *                   { v: 1, type: 'progress', progress }
 *                   { v: 1, type: 'generation', record, champion, championFitness, generations, task }
 */
import * as v from 'valibot';
import { CHECKPOINT_FORMAT, CHECKPOINT_VERSION, checkedStallSeconds, type GenerationRecord, type TrainConfig, type TrainerCheckpoint } from '../evolve/trainer.js';
import { validateGenomeFile, type GenomeFile } from '../evolve/genome-file.js';
import { CppnGenomeSchema, SubstrateSchema } from '../evolve/genome-schema.js';
import type { CppnGenome } from '../evolve/genome-types.js';
import { genomeProblems } from '../evolve/neat/genome-ops.js';
import { validateNeatParams } from '../evolve/neat/params.js';
import { POPULATION_FORMAT, parsePopulationJson, type PopulationJson } from '../evolve/neat/population-json.js';
import { TASKS } from '../evolve/tasks.js';
import { IO_SCHEMES } from '../evolve/controller.js';
import { AGGREGATES, robustProblems, type RobustScoring } from '../evolve/robust.js';
import { leadRangeProblems } from '../evolve/lead.js';
import { validateSimParams } from '../sim/params.js';

export const RUN_STATES = ['idle', 'running', 'pausing', 'paused', 'stopped', 'done', 'failed'] as const;
export type RunState = (typeof RUN_STATES)[number];

export interface Progress {
  generation: number;
  generations: number;
  evaluated: number;
  populationSize: number;
  /** Seconds left in this generation and in the run (NaN until measurable). */
  generationEta: number;
  runEta: number;
  evalsPerSecond: number;
}

export type ToTrainWorker =
  | { v: 1; type: 'start'; config: TrainConfig; workers: number; wasmModule: WebAssembly.Module }
  | { v: 1; type: 'resume'; checkpoint: TrainerCheckpoint; workers: number; wasmModule: WebAssembly.Module }
  | { v: 1; type: 'pause' }
  | { v: 1; type: 'continue' };

export type FromTrainWorker =
  | { v: 1; type: 'state'; state: RunState; message?: string }
  | { v: 1; type: 'progress'; progress: Progress }
  | { v: 1; type: 'generation'; record: GenerationRecord; champion: GenomeFile | null; championFitness: number; generations: number; task: string };

/** The training record in IndexedDB: the last generation's checkpoint, with what a resume needs. */
export interface SavedRun {
  checkpoint: TrainerCheckpoint;
  workers: number;
  savedAt: string;
}

/** Evaluation workers a page run may start. */
export const MAX_TRAIN_WORKERS = 64;

const finite = v.pipe(v.number(), v.finite());
const nonNegative = v.pipe(v.number(), v.finite(), v.minValue(0));
const whole = (lo: number, hi: number, what: string) =>
  v.pipe(v.number(`${what} must be a number`), v.integer(`${what} must be a whole number in [${lo}, ${hi}]`),
    v.minValue(lo, `${what} must be a whole number in [${lo}, ${hi}]`), v.maxValue(hi, `${what} must be a whole number in [${lo}, ${hi}]`));
const terms = v.pipe(v.record(v.pipe(v.string(), v.maxLength(64)), finite), v.check((r) => Object.keys(r).length <= 500, 'at most 500 terms'));
const shortText = v.pipe(v.string(), v.maxLength(2000));

/** Adds one issue per problem a module's own validator reports (the first three). */
function problems<T>(check: (x: T) => readonly string[]) {
  return v.rawCheck<T>(({ dataset, addIssue }) => {
    if (!dataset.typed) return;
    for (const message of check(dataset.value).slice(0, 3)) addIssue({ message });
  });
}

/** What a validator that throws says, as problems. */
const thrown = (fn: () => unknown): string[] => {
  try {
    fn();
    return [];
  } catch (err) {
    return [err instanceof Error ? err.message : String(err)];
  }
};

const Genome = v.pipe(CppnGenomeSchema, problems((g) => genomeProblems(g as CppnGenome)));

/** A genome file, checked (and normalised) by validateGenomeFile. */
const GenomeFileValue = v.pipe(
  v.unknown(),
  v.rawTransform(({ dataset, addIssue, NEVER }) => {
    try {
      return validateGenomeFile(dataset.value);
    } catch (err) {
      addIssue({ message: err instanceof Error ? err.message : String(err) });
      return NEVER;
    }
  }),
);

const WasmModule = v.custom<WebAssembly.Module>(
  (x) => typeof WebAssembly !== 'undefined' && x instanceof WebAssembly.Module,
  'expected a compiled WebAssembly.Module',
);

export const TrainConfigSchema = v.pipe(
  // Loose: a field this build does not know is the Trainer's business, not the boundary's.
  v.looseObject({
    task: v.picklist(TASKS, `task must be one of ${TASKS.join(', ')}`),
    seed: whole(0, 0xffffffff, 'seed'),
    generations: whole(1, 1e6, 'generations'),
    seconds: v.pipe(v.number(), v.finite(), v.gtValue(0, 'seconds must be in (0, 3600]'), v.maxValue(3600, 'seconds must be in (0, 3600]')),
    stallSeconds: v.optional(whole(1, 3600, 'stallSeconds')),
    neat: v.pipe(v.unknown(), problems((p) => validateNeatParams(p).errors.map((e) => `neat.${e}`))),
    sim: v.pipe(
      v.record(v.pipe(v.string(), v.maxLength(64)), v.union([finite, v.pipe(v.string(), v.maxLength(64))])),
      problems((s) => { const r = validateSimParams(s); return r.ok ? [] : r.errors; }),
    ),
    substrate: SubstrateSchema,
    lead: v.optional(v.object({
      file: GenomeFileValue,
      seconds: v.pipe(v.tuple([finite, finite]), problems((r) => leadRangeProblems(r))),
      path: v.optional(shortText),
    })),
    robust: v.optional(v.pipe(
      v.object({ draws: v.number(), aggregate: v.picklist(AGGREGATES), racing: v.boolean(), keep: v.number() }),
      problems((r) => robustProblems(r as RobustScoring)),
    )),
    kicks: v.optional(v.object({ count: whole(0, 1000, 'kicks.count'), strength: v.pipe(finite, v.minValue(0), v.maxValue(2)) })),
    io: v.optional(v.picklist(IO_SCHEMES)),
    initialGenome: v.optional(Genome),
  }),
  problems((c) => (c.stallSeconds === undefined ? [] : thrown(() => checkedStallSeconds(c.task, c.stallSeconds!, c.seconds)))),
);

export const GenerationRecordSchema = v.looseObject({
  generation: whole(0, 1e6, 'generation'),
  best: finite,
  mean: finite,
  species: whole(0, 1e6, 'species'),
  compatThreshold: finite,
  bestIndex: whole(0, 1e6, 'bestIndex'),
  bestTerms: terms,
  bestEver: finite,
  failures: whole(0, 1e9, 'failures'),
  meanNodes: finite,
  meanConnections: finite,
});

const ChampionSchema = v.looseObject({
  genome: Genome,
  fitness: nonNegative,
  terms,
  generation: whole(0, 1e6, 'generation'),
  seed: whole(0, 0xffffffff, 'seed'),
  index: whole(0, 1e6, 'index'),
  leadSeconds: v.optional(nonNegative),
  drawFitness: v.optional(finite),
});

/** The population's shape is checked by parsePopulationJson, the check Population.fromJSON runs. */
const PopulationValue = v.pipe(
  v.looseObject({ format: v.literal(POPULATION_FORMAT, `population format must be "${POPULATION_FORMAT}"`), generation: v.number() }),
  problems((p) => thrown(() => parsePopulationJson(p as unknown as PopulationJson))),
);

export const CheckpointSchema = v.pipe(
  v.looseObject({
    format: v.literal(CHECKPOINT_FORMAT, 'not an Arachne training checkpoint'),
    version: v.pipe(v.number(), v.integer(), v.minValue(1), v.maxValue(CHECKPOINT_VERSION, `version is newer than this Arachne reads (${CHECKPOINT_VERSION})`)),
    config: TrainConfigSchema,
    population: PopulationValue,
    records: v.pipe(v.array(GenerationRecordSchema), v.maxLength(1e6)),
    champion: v.nullable(ChampionSchema),
  }),
  v.check((c) => c.records.length === c.population.generation, 'records: expected one record per generation the population has bred'),
);

const V = v.literal(1, 'protocol version must be 1');
const Workers = whole(1, MAX_TRAIN_WORKERS, 'workers');

const ToWorkerSchema = v.variant('type', [
  v.object({ v: V, type: v.literal('start'), config: TrainConfigSchema, workers: Workers, wasmModule: WasmModule }),
  v.object({ v: V, type: v.literal('resume'), checkpoint: CheckpointSchema, workers: Workers, wasmModule: WasmModule }),
  v.object({ v: V, type: v.literal('pause') }),
  v.object({ v: V, type: v.literal('continue') }),
], 'unknown message type (expected start, resume, pause or continue)');

const ProgressSchema = v.object({
  generation: whole(0, 1e6, 'generation'),
  generations: whole(1, 1e6, 'generations'),
  evaluated: whole(0, 1e9, 'evaluated'),
  populationSize: whole(1, 1e6, 'populationSize'),
  // NaN until measurable.
  generationEta: v.union([v.pipe(v.number(), v.minValue(0)), v.nan()]),
  runEta: v.union([v.pipe(v.number(), v.minValue(0)), v.nan()]),
  evalsPerSecond: v.union([v.pipe(v.number(), v.minValue(0)), v.nan()]),
});

const FromWorkerSchema = v.variant('type', [
  v.object({ v: V, type: v.literal('state'), state: v.picklist(RUN_STATES), message: v.optional(shortText) }),
  v.object({ v: V, type: v.literal('progress'), progress: ProgressSchema }),
  v.object({
    v: V, type: v.literal('generation'), record: GenerationRecordSchema, champion: v.nullable(GenomeFileValue),
    championFitness: nonNegative, generations: whole(1, 1e6, 'generations'), task: v.picklist(TASKS),
  }),
], 'unknown message type (expected state, progress or generation)');

const SavedRunSchema = v.object({
  checkpoint: CheckpointSchema,
  workers: Workers,
  savedAt: v.pipe(v.string(), v.isoTimestamp('savedAt must be an ISO timestamp')),
});

function describe(issues: readonly v.BaseIssue<unknown>[]): string {
  return issues.slice(0, 3).map((i) => `${v.getDotPath(i) ?? '(root)'}: ${i.message}`).join('; ');
}

function parse<T>(schema: v.GenericSchema, what: string, raw: unknown): T {
  const r = v.safeParse(schema, raw);
  if (!r.success) throw new Error(`${what}: ${describe(r.issues)}`);
  return r.output as T;
}

/** A command arriving in the training worker; throws naming what is wrong. */
export function parseToTrainWorker(raw: unknown): ToTrainWorker {
  return parse(ToWorkerSchema, 'bad message to the training worker', raw);
}

/** A report arriving in the page from the training worker; throws naming what is wrong. */
export function parseFromTrainWorker(raw: unknown): FromTrainWorker {
  return parse(FromWorkerSchema, 'bad message from the training worker', raw);
}

/** A training record read back from IndexedDB; throws naming what is wrong. */
export function parseSavedRun(raw: unknown): SavedRun {
  return parse(SavedRunSchema, 'the saved training run is not a valid record', raw);
}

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
 *                   { v: 1, type: 'start-recipe', recipe, seed, population?, leads? (the recipe's lead files by path), workers, wasmModule }
 *                   { v: 1, type: 'resume-recipe', checkpoint (RecipeCheckpoint), stageChampions, populationOverride?, workers, wasmModule }
 *                   { v: 1, type: 'pause' } | { v: 1, type: 'continue' }
 *   worker -> page  { v: 1, type: 'state', state, message? }
 *                   { v: 1, type: 'progress', progress }
 *                   { v: 1, type: 'generation', record, champion, championFitness, generations, task }
 *                   { v: 1, type: 'recipe-progress', progress (RecipeProgress) }
 *                   { v: 1, type: 'stage-end', result (StageChampion), stages, final }
 *
 * A recipe run (src/evolve/train/recipe.ts) sends 'generation' reports too (records, the stage's live
 * champion), plus its stage progress and each stage's champion file; its IndexedDB record is a
 * SavedRecipeRun (kind 'recipe'), the RecipeCheckpoint with the stage champions so far.
 */
import * as v from 'valibot';
import { CHECKPOINT_FORMAT, CHECKPOINT_VERSION, checkedStallSeconds, type GenerationRecord, type TrainConfig, type TrainerCheckpoint } from '../evolve/train/trainer.js';
import { validateGenomeFile, type GenomeFile } from '../evolve/files/genome-file.js';
import { CppnGenomeSchema, SubstrateSchema } from '../evolve/files/genome-schema.js';
import type { CppnGenome } from '../evolve/genome/genome-types.js';
import { genomeProblems } from '../evolve/neat/genome-ops.js';
import { validateNeatParams } from '../evolve/neat/params.js';
import { POPULATION_FORMAT, parsePopulationJson, type PopulationJson } from '../evolve/neat/population-json.js';
import { TASKS } from '../evolve/episode/tasks.js';
import { IO_SCHEMES } from '../evolve/episode/controller-kinds.js';
import { AGGREGATES, robustProblems, type RobustScoring } from '../evolve/train/robust.js';
import { MAX_LEADS, leadRangeProblems } from '../evolve/episode/lead.js';
import { validateSimParams } from '../sim/params.js';
import { RECIPE_CHECKPOINT_FORMAT, RECIPE_CHECKPOINT_VERSION, parseRecipe, type Recipe, type RecipeCheckpoint } from '../evolve/train/recipe.js';
import type { StageChampion } from '../evolve/train/recipe-loop.js';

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

/** Where a recipe run stands, after every evaluation and every generation. */
export interface RecipeProgress {
  recipe: string;
  /** The current stage (0-based), the number of stages and the stage's name. */
  stage: number;
  stages: number;
  stageName: string;
  /** Generations completed in this stage, and its budget (the stage's advance.maxGenerations). */
  stageGenerations: number;
  stageBudget: number;
  /** The best generation fitness so far in this stage (0 before its first generation). */
  stageBest: number;
  /** The stage's advance rule: go on at this fitness, after at least minGenerations (none: run the budget). */
  advanceFitness?: number;
  minGenerations: number;
  /** The generation (of the whole run) being evaluated and its episodes (with robust scoring, draws count). */
  generation: number;
  episodes: number;
  episodeTotal: number;
  /** Seconds left in this generation and in the stage's budget (NaN until measurable). */
  generationEta: number;
  stageEta: number;
  evalsPerSecond: number;
}

/** A population override a recipe run was started with (recorded in its saved record and champion names). */
export interface PopulationOverride { from: number; to: number }

export type ToTrainWorker =
  | { v: 1; type: 'start'; config: TrainConfig; workers: number; wasmModule: WebAssembly.Module }
  | { v: 1; type: 'resume'; checkpoint: TrainerCheckpoint; workers: number; wasmModule: WebAssembly.Module }
  | { v: 1; type: 'start-recipe'; recipe: Recipe; seed: number; population?: number; leads?: Record<string, unknown>; workers: number; wasmModule: WebAssembly.Module }
  | { v: 1; type: 'resume-recipe'; checkpoint: RecipeCheckpoint; stageChampions: StageChampion[]; populationOverride?: PopulationOverride; workers: number; wasmModule: WebAssembly.Module }
  | { v: 1; type: 'pause' }
  | { v: 1; type: 'continue' };

export type FromTrainWorker =
  | { v: 1; type: 'state'; state: RunState; message?: string }
  | { v: 1; type: 'progress'; progress: Progress }
  | { v: 1; type: 'generation'; record: GenerationRecord; champion: GenomeFile | null; championFitness: number; generations: number; task: string }
  | { v: 1; type: 'recipe-progress'; progress: RecipeProgress }
  | { v: 1; type: 'stage-end'; result: StageChampion; stages: number; final: boolean };

/** The training record in IndexedDB: the last generation's checkpoint, with what a resume needs. */
export interface SavedRun {
  checkpoint: TrainerCheckpoint;
  workers: number;
  savedAt: string;
}

/** A recipe run's record in IndexedDB: its checkpoint and the champions of the stages it finished. */
export interface SavedRecipeRun {
  kind: 'recipe';
  checkpoint: RecipeCheckpoint;
  stageChampions: StageChampion[];
  populationOverride?: PopulationOverride;
  workers: number;
  savedAt: string;
}

/** What the one IndexedDB slot holds: a plain run's record or a recipe run's. */
export type SavedRecord = SavedRun | SavedRecipeRun;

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
      // A handover pool (trainer.ts LeadConfig.others): kept, or a resumed run would lose its leads.
      others: v.optional(v.pipe(v.array(v.object({ file: GenomeFileValue, path: v.optional(shortText) })), v.maxLength(MAX_LEADS - 1))),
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

/** A recipe, checked (and normalised) by parseRecipe. */
const RecipeValue = v.pipe(
  v.unknown(),
  v.rawTransform(({ dataset, addIssue, NEVER }) => {
    try {
      return parseRecipe(dataset.value);
    } catch (err) {
      addIssue({ message: err instanceof Error ? err.message : String(err) });
      return NEVER;
    }
  }),
);

export const RecipeCheckpointSchema = v.pipe(
  v.looseObject({
    format: v.literal(RECIPE_CHECKPOINT_FORMAT, 'not an Arachne recipe checkpoint'),
    version: v.picklist([1, RECIPE_CHECKPOINT_VERSION], `recipe checkpoint version must be 1 or ${RECIPE_CHECKPOINT_VERSION}`),
    recipe: RecipeValue,
    seed: whole(0, 0xffffffff, 'seed'),
    stage: whole(0, 19, 'stage'),
    stageStart: whole(0, 1e6, 'stageStart'),
    stageBest: nonNegative,
    done: v.boolean(),
    trainer: CheckpointSchema,
    // Version 2: the lead files, the stage champions used as leads, the populations waiting for their next stage.
    leads: v.optional(v.pipe(v.record(v.pipe(v.string(), v.maxLength(200)), GenomeFileValue), v.maxEntries(20 * MAX_LEADS))),
    champions: v.optional(v.pipe(v.record(v.pipe(v.string(), v.maxLength(40)), GenomeFileValue), v.maxEntries(20))),
    parked: v.optional(v.pipe(v.record(v.pipe(v.string(), v.maxLength(40)), CheckpointSchema), v.maxEntries(4))),
  }),
  v.check((c) => c.stage < c.recipe.stages.length, 'stage: not a stage of the recipe'),
  v.check((c) => c.stageStart <= c.trainer.population.generation, 'stageStart: after the generation the run has reached'),
  v.check((c) => (c.trainer.config.neat as { populationSize?: unknown }).populationSize === c.recipe.population, 'trainer: its population size is not the recipe\'s'),
);

const StageChampionSchema = v.object({
  stage: whole(0, 19, 'stage'),
  name: v.pipe(v.string(), v.maxLength(40)),
  generations: whole(1, 1e6, 'generations'),
  best: nonNegative,
  file: GenomeFileValue,
});

const PopulationOverrideSchema = v.object({ from: whole(4, 10000, 'populationOverride.from'), to: whole(4, 10000, 'populationOverride.to') });
const StageChampions = v.pipe(v.array(StageChampionSchema), v.maxLength(20));

const V = v.literal(1, 'protocol version must be 1');
const Workers = whole(1, MAX_TRAIN_WORKERS, 'workers');

const ToWorkerSchema = v.variant('type', [
  v.object({ v: V, type: v.literal('start'), config: TrainConfigSchema, workers: Workers, wasmModule: WasmModule }),
  v.object({ v: V, type: v.literal('resume'), checkpoint: CheckpointSchema, workers: Workers, wasmModule: WasmModule }),
  v.object({
    v: V, type: v.literal('start-recipe'), recipe: RecipeValue, seed: whole(0, 0xffffffff, 'seed'), population: v.optional(whole(4, 10000, 'population')),
    // The lead files the recipe names (recipe-leads.ts), by path, as the page fetched them; RecipeRun.create checks them.
    leads: v.optional(v.pipe(v.record(v.pipe(v.string(), v.maxLength(200)), GenomeFileValue), v.maxEntries(20 * MAX_LEADS))),
    workers: Workers, wasmModule: WasmModule,
  }),
  v.object({
    v: V, type: v.literal('resume-recipe'), checkpoint: RecipeCheckpointSchema, stageChampions: StageChampions,
    populationOverride: v.optional(PopulationOverrideSchema), workers: Workers, wasmModule: WasmModule,
  }),
  v.object({ v: V, type: v.literal('pause') }),
  v.object({ v: V, type: v.literal('continue') }),
], 'unknown message type (expected start, resume, start-recipe, resume-recipe, pause or continue)');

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

const Eta = v.union([v.pipe(v.number(), v.minValue(0)), v.nan()]);

const RecipeProgressSchema = v.object({
  recipe: v.pipe(v.string(), v.maxLength(80)),
  stage: whole(0, 19, 'stage'),
  stages: whole(1, 20, 'stages'),
  stageName: v.pipe(v.string(), v.maxLength(40)),
  stageGenerations: whole(0, 1e6, 'stageGenerations'),
  stageBudget: whole(1, 1e6, 'stageBudget'),
  stageBest: nonNegative,
  advanceFitness: v.optional(nonNegative),
  minGenerations: whole(1, 1e6, 'minGenerations'),
  generation: whole(0, 1e6, 'generation'),
  episodes: whole(0, 1e9, 'episodes'),
  episodeTotal: whole(1, 1e9, 'episodeTotal'),
  // NaN until measurable.
  generationEta: Eta,
  stageEta: Eta,
  evalsPerSecond: Eta,
});

const FromWorkerSchema = v.variant('type', [
  v.object({ v: V, type: v.literal('state'), state: v.picklist(RUN_STATES), message: v.optional(shortText) }),
  v.object({ v: V, type: v.literal('progress'), progress: ProgressSchema }),
  v.object({
    v: V, type: v.literal('generation'), record: GenerationRecordSchema, champion: v.nullable(GenomeFileValue),
    championFitness: nonNegative, generations: whole(1, 1e6, 'generations'), task: v.picklist(TASKS),
  }),
  v.object({ v: V, type: v.literal('recipe-progress'), progress: RecipeProgressSchema }),
  v.object({ v: V, type: v.literal('stage-end'), result: StageChampionSchema, stages: whole(1, 20, 'stages'), final: v.boolean() }),
], 'unknown message type (expected state, progress, generation, recipe-progress or stage-end)');

const SavedRunSchema = v.object({
  checkpoint: CheckpointSchema,
  workers: Workers,
  savedAt: v.pipe(v.string(), v.isoTimestamp('savedAt must be an ISO timestamp')),
});

const SavedRecipeRunSchema = v.object({
  kind: v.literal('recipe'),
  checkpoint: RecipeCheckpointSchema,
  stageChampions: StageChampions,
  populationOverride: v.optional(PopulationOverrideSchema),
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

/** A recipe run's record read back from IndexedDB; throws naming what is wrong. */
export function parseSavedRecipeRun(raw: unknown): SavedRecipeRun {
  return parse(SavedRecipeRunSchema, 'the saved recipe run is not a valid record', raw);
}

/** Whatever the IndexedDB slot holds: a recipe run's record (kind 'recipe') or a plain run's. */
export function parseSavedRecord(raw: unknown): SavedRecord {
  const kind = raw !== null && typeof raw === 'object' ? (raw as { kind?: unknown }).kind : undefined;
  if (kind === 'recipe') return parseSavedRecipeRun(raw);
  if (kind !== undefined) throw new Error('the saved training run is not a valid record: kind: expected "recipe" or none');
  return parseSavedRun(raw);
}

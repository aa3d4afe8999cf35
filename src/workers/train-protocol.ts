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
import type { GenerationRecord, TrainConfig, TrainerCheckpoint } from '../evolve/train/trainer.js';
import type { GenomeFile } from '../evolve/files/genome-file.js';
import { TASKS } from '../evolve/episode/tasks.js';
import { MAX_LEADS } from '../evolve/episode/lead.js';
import type { Recipe, RecipeCheckpoint } from '../evolve/train/recipe.js';
import type { StageChampion } from '../evolve/train/recipe-loop.js';
import { CheckpointSchema, GenerationRecordSchema, GenomeFileValue, PopulationOverrideSchema, RecipeCheckpointSchema, RecipeValue, StageChampionSchema, StageChampions, TrainConfigSchema, WasmModule, nonNegative, shortText, whole } from './train-schemas.js';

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
  /** Restarts so far (recipe version 3's advance.restarts; absent or 0: the first attempt). */
  attempt?: number;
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
  attempt: v.optional(whole(0, 100, 'attempt')),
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

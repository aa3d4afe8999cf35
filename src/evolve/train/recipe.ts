/**
 * Training recipes: populations taken from NEAT's minimal seed through a list of stages, each a
 * change of what a population is scored on (task, episode length, draws, disturbances, start
 * noise, a lead controller), with a rule for when to go on. A recipe is data, a small versioned
 * JSON file (public/recipes/*.json, so the page and the CLI read the same ones):
 *
 *   format   "arachne-recipe"
 *   version  2 (version 1 files still load: version 1 is version 2 without `populations`, stage
 *            `population`, stage `lead` and the *_after_* stage tasks)
 *   name, description
 *   task     the controller kind it trains: walk | stand | turn_left | turn_right (one population);
 *            or instead
 *   populations  [{ name, task }, ...] (2-4, version 2): several populations, one per controller of
 *            a controller set (each its own task: walk, stand, turn_left, turn_right), e.g. tandem.json's
 *            walker and stander that are trained for each other
 *   io       the IO scheme (controller.ts): paper | rhythm
 *   softStart  optional: seconds over which the controllers' commands are blended in when they
 *            take over (hyperneat/soft-start.ts); absent: none. A stage's own softStart overrides
 *            it (0: none), e.g. a gait found with a free start, then made to start gently
 *   population  genomes per population (NEAT's population size)
 *   restartImprovement  optional: when a population goes on to a new stage, NEAT's records of
 *            improvement start afresh (withImprovementRestarted: species' best fitness, the
 *            best-ever), as the new stage scores on another scale; absent: kept (as the runs of
 *            the recipes that came before it were made, so they reproduce)
 *   stages   [{ name, population? (which one this stage trains: required with `populations`), task?,
 *              seconds, stallSeconds?, sim? (over TRAINING_SIM_PARAMS), draws?, aggregate?, racing?,
 *              keep? (the fraction racing keeps after each rung, robust.ts; default 0.5),
 *              fallFactor? (a draw that fell counts this times its fitness, robust.ts; absent: 1),
 *              softStart? (s, overrides the recipe's),
 *              kicks?: { count, strength },
 *              lead?: { files?: [PATH under public/], stages?: [NAME of an earlier stage], seconds?: [lo, hi],
 *                       before?: { files?, stages?, count?: [lo, hi], seconds?: [lo, hi] } },
 *              handoff?: { files?, stages?, seconds?, weight?, speed?, at? } (recipe-handoff.ts),
 *              advance: { fitness?, minGenerations?, maxGenerations } }]
 *
 * A stage's `task` (default: its population's) may change what the population learns, within one
 * controller kind (controller-kinds.ts: the same substrate and outputs): a turner recipe first
 * evolves a gait on the walking task, then turns it, as the shipped turners were made by hand
 * (`--init` the walker). With a `lead` (recipe-leads.ts) every evaluation first hands the spider to
 * another controller: genome files under public/ (e.g. "genomes/arachne-stander.json") and/or the
 * champions of earlier stages (another population's, in a tandem), drawn per evaluation like
 * `train --lead` pools; the *_after_* tasks (stand_after_walk, walk_after_stand) need one.
 *
 * A stage ends when its best generation fitness reached `advance.fitness` after at least
 * `minGenerations` (default 1), or after `maxGenerations`. The next stage of the same population
 * keeps that population (so its diversity, species and innovations) and changes only the scoring;
 * a stage of another population takes that one up where its last stage left it (or starts it from
 * NEAT's seed, with its own seed derived from the run's). Each stage's champion is its own (scores of
 * different stages are not comparable); a population's last stage's champion is its result. The
 * whole run (the recipe, every population, the lead files and the stage champions used as leads) is
 * one checkpoint (RecipeCheckpoint), so a resume continues exactly, mid-stage too.
 */
import * as v from 'valibot';
import { Trainer, defaultTrainConfig, type GenerationRecord, type TrainConfig, type TrainerCheckpoint } from './trainer.js';
import type { Evaluator } from './evaluator.js';
import type { EvalResult } from './eval-context.js';
import { IO_SCHEMES, controllerKind, type ControllerKindName, type IoScheme } from '../episode/controller-kinds.js';
import { TASKS, baseTask, type BaseTask, type TaskName } from '../episode/task-registry.js';
import { MAX_BEFORE, MAX_LEADS, MAX_LEAD_SECONDS } from '../episode/lead.js';
import { AGGREGATES, type Aggregate } from './robust.js';
import { validateSimParams } from '../../sim/params.js';
import { MAX_SOFT_START } from '../hyperneat/soft-start.js';
import { deriveSeed } from '../../core/rng.js';
import { withImprovementRestarted } from '../neat/index.js';
import { validateGenomeFile, type GenomeFile } from '../files/genome-file.js';
import { championFile } from './champion-file.js';
import {
  LEAD_CREATED_AT, LEAD_PATH, checkedLeadFiles, leadStageNames, stageLead, stageLeadProblems, type LeadSources,
} from './recipe-leads.js';
import { stageHandoff, stageHandoffProblems } from './recipe-handoff.js';

export const RECIPE_FORMAT = 'arachne-recipe';
export const RECIPE_VERSION = 2;
export const RECIPE_CHECKPOINT_FORMAT = 'arachne-recipe-checkpoint';
export const RECIPE_CHECKPOINT_VERSION = 2;
/** The one population of a recipe without `populations`. */
export const MAIN_POPULATION = 'main';

const count = (lo: number, hi: number) => v.pipe(v.number(), v.integer(), v.minValue(lo), v.maxValue(hi));
const real = (lo: number, hi: number) => v.pipe(v.number(), v.finite(), v.minValue(lo), v.maxValue(hi));
const BASE_TASKS: BaseTask[] = ['walk', 'stand', 'turn_left', 'turn_right'];
const stageName = v.pipe(v.string(), v.regex(/^[a-z0-9-]{1,40}$/, 'a stage name is 1-40 of a-z, 0-9, -'));
const populationName = v.pipe(v.string(), v.regex(/^[a-z][a-z0-9-]{0,39}$/, 'a population name is a-z then up to 39 of a-z, 0-9, -'));
const leadPath = v.pipe(v.string(), v.maxLength(200), v.regex(LEAD_PATH, 'a lead file is a path under public/ ending in .json, e.g. genomes/arachne-stander.json (no "." or ".." segments)'));

const StageSchema = v.strictObject({
  name: stageName,
  population: v.optional(populationName),
  task: v.optional(v.picklist([...TASKS])),
  seconds: real(0.1, 3600),
  stallSeconds: v.optional(count(1, 3600)),
  sim: v.optional(v.record(v.string(), v.union([v.number(), v.string()]))),
  draws: v.optional(count(1, 64)),
  aggregate: v.optional(v.picklist(AGGREGATES as Aggregate[])),
  racing: v.optional(v.boolean()),
  keep: v.optional(real(0.05, 1)),
  fallFactor: v.optional(real(0.01, 1)),
  softStart: v.optional(real(0, MAX_SOFT_START)),
  kicks: v.optional(v.strictObject({ count: count(0, 1000), strength: real(0, 2) })),
  lead: v.optional(v.strictObject({
    files: v.optional(v.pipe(v.array(leadPath), v.maxLength(MAX_LEADS))),
    stages: v.optional(v.pipe(v.array(stageName), v.maxLength(MAX_LEADS))),
    seconds: v.optional(v.tuple([real(0, MAX_LEAD_SECONDS), real(0, MAX_LEAD_SECONDS)])),
    before: v.optional(v.strictObject({
      files: v.optional(v.pipe(v.array(leadPath), v.maxLength(MAX_LEADS))),
      stages: v.optional(v.pipe(v.array(stageName), v.maxLength(MAX_LEADS))),
      count: v.optional(v.tuple([count(0, MAX_BEFORE), count(0, MAX_BEFORE)])),
      seconds: v.optional(v.tuple([real(0, MAX_LEAD_SECONDS), real(0, MAX_LEAD_SECONDS)])),
    })),
  })),
  handoff: v.optional(v.strictObject({
    files: v.optional(v.pipe(v.array(leadPath), v.maxLength(MAX_LEADS))),
    stages: v.optional(v.pipe(v.array(stageName), v.maxLength(MAX_LEADS))),
    seconds: v.optional(v.tuple([real(0, 3600), real(0, 3600)])),
    weight: v.optional(real(0, 1)),
    speed: v.optional(real(0, 1e3)),
    at: v.optional(v.tuple([real(0, 3600), real(0, 3600)])),
  })),
  advance: v.strictObject({ fitness: v.optional(real(0, 1e9)), minGenerations: v.optional(count(1, 1e6)), maxGenerations: count(1, 1e6) }),
});

const RecipeSchema = v.strictObject({
  format: v.literal(RECIPE_FORMAT),
  version: v.picklist([1, 2] as const),
  name: v.pipe(v.string(), v.minLength(1), v.maxLength(80)),
  description: v.optional(v.pipe(v.string(), v.maxLength(4000))),
  task: v.optional(v.picklist(BASE_TASKS)),
  populations: v.optional(v.pipe(v.array(v.strictObject({ name: populationName, task: v.picklist(BASE_TASKS) })), v.minLength(2), v.maxLength(4))),
  io: v.picklist(IO_SCHEMES as IoScheme[]),
  softStart: v.optional(real(0, MAX_SOFT_START)),
  population: count(4, 10000),
  restartImprovement: v.optional(v.boolean()),
  stages: v.pipe(v.array(StageSchema), v.minLength(1), v.maxLength(20)),
});

export type Recipe = v.InferOutput<typeof RecipeSchema>;
export type RecipeStage = Recipe['stages'][number];
export interface RecipePopulation { name: string; task: BaseTask }

/** The recipe's populations: its `populations`, or the one of its `task`. */
export function recipePopulations(recipe: Recipe): RecipePopulation[] {
  return recipe.populations ?? [{ name: MAIN_POPULATION, task: recipe.task! }];
}

/** The index (in recipePopulations) of the population stage `k` trains. */
export function stagePopulation(recipe: Recipe, k: number): number {
  const name = recipe.stages[k].population;
  return recipe.populations && name !== undefined ? recipe.populations.findIndex((p) => p.name === name) : 0;
}

/** The task stage `k` trains: its own, or its population's. */
export function stageTask(recipe: Recipe, k: number): TaskName {
  return recipe.stages[k].task ?? recipePopulations(recipe)[stagePopulation(recipe, k)].task;
}

const kindOfStage = (recipe: Recipe) => (j: number): ControllerKindName => controllerKind(stageTask(recipe, j)).name;

/** Parses and checks a recipe (from a file, the page or a checkpoint); throws a clear error. */
export function parseRecipe(input: unknown): Recipe {
  const r = v.safeParse(RecipeSchema, input);
  if (!r.success) {
    const i = r.issues[0];
    throw new Error(`recipe: ${v.getDotPath(i) ?? '(root)'}: ${i.message}`);
  }
  const recipe = r.output;
  const fail = (msg: string): never => { throw new Error(`recipe: ${msg}`); };
  if (recipe.version === 1) {
    if (recipe.populations) fail('populations: needs version 2 of the recipe format');
    recipe.stages.forEach((s, k) => {
      if (s.population !== undefined) fail(`stages.${k}.population: needs version 2 of the recipe format`);
      if (s.lead) fail(`stages.${k}.lead: needs version 2 of the recipe format`);
      if (s.handoff) fail(`stages.${k}.handoff: needs version 2 of the recipe format`);
      if (s.task && baseTask(s.task) !== s.task) fail(`stages.${k}.task: ${s.task} needs version 2 of the recipe format (and a lead)`);
    });
  }
  if (recipe.populations) {
    if (recipe.task !== undefined) fail('task: a recipe with populations gives each population its task instead');
    recipe.populations.forEach((p, i) => {
      if (recipe.populations!.findIndex((q) => q.name === p.name) !== i) fail(`populations.${i}.name: ${p.name} is named twice`);
      if (recipe.populations!.findIndex((q) => q.task === p.task) !== i) fail(`populations.${i}.task: two populations train ${p.task} (each is one controller of a set)`);
      if (!recipe.stages.some((s) => s.population === p.name)) fail(`populations.${i}: no stage trains ${p.name}`);
    });
  } else if (recipe.task === undefined) fail('task: required (or populations)');
  if (recipe.version >= 2) {
    recipe.stages.forEach((s, k) => {
      if (recipe.stages.findIndex((t) => t.name === s.name) !== k) fail(`stages.${k}.name: ${s.name} is the name of an earlier stage`);
    });
  }
  const pops = recipePopulations(recipe);
  recipe.stages.forEach((s, k) => {
    if (recipe.populations) {
      if (s.population === undefined) fail(`stages.${k}.population: required in a recipe with populations (one of ${pops.map((p) => p.name).join(', ')})`);
      if (stagePopulation(recipe, k) < 0) fail(`stages.${k}.population: no population ${s.population} (the recipe has ${pops.map((p) => p.name).join(', ')})`);
    } else if (s.population !== undefined) fail(`stages.${k}.population: the recipe has one population (give it populations to name them)`);
    if (s.sim) {
      const checked = validateSimParams(s.sim);
      if (!checked.ok) fail(`stages.${k}.sim: ${checked.errors.join('; ')}`);
    }
    const pop = pops[stagePopulation(recipe, k)];
    const task = stageTask(recipe, k);
    const what = recipe.populations ? `population ${pop.name}` : 'the recipe';
    if (controllerKind(task) !== controllerKind(pop.task)) fail(`stages.${k}.task: ${task} trains a ${controllerKind(task).name}, ${what} a ${controllerKind(pop.task).name} (one population, one substrate)`);
    if (s.stallSeconds !== undefined && baseTask(task) !== 'walk') fail(`stages.${k}.stallSeconds: a stall stop is for walking stages`);
    if (s.stallSeconds !== undefined && s.stallSeconds >= s.seconds) fail(`stages.${k}.stallSeconds must be shorter than its episode`);
    const problems = [...stageLeadProblems(recipe, k, task, kindOfStage(recipe)), ...stageHandoffProblems(recipe, k)];
    if (problems.length) fail(problems[0]);
  });
  return recipe;
}

/**
 * The checkpoint of a recipe run, version 2 (version 1, written before populations and leads,
 * still loads: it is version 2 with `leads`, `champions` and `parked` empty).
 */
export interface RecipeCheckpoint {
  format: typeof RECIPE_CHECKPOINT_FORMAT;
  version: 1 | 2;
  recipe: Recipe;
  seed: number;
  stage: number;
  /** Generation of the current stage's population at which the current stage began (one population: of the whole run). */
  stageStart: number;
  /** Best generation fitness seen in the current stage. */
  stageBest: number;
  /** Set when the last stage has ended. */
  done: boolean;
  /** The current stage's population. */
  trainer: TrainerCheckpoint;
  /** The lead files the recipe names, by path, as read when the run was created. */
  leads?: Record<string, GenomeFile>;
  /** The champions of ended stages that a later stage's lead names, by stage name. */
  champions?: Record<string, GenomeFile>;
  /** The other populations, by name, as their last stage left them (a population is here once its first stage has ended). */
  parked?: Record<string, TrainerCheckpoint>;
}

/** The seed of population `p`: the run seed for the first (so a one-population recipe is as before), derived from it for the others. */
export function populationSeed(seed: number, p: number): number {
  return p === 0 ? seed : deriveSeed(seed, 0x504f5055, p); // 'POPU'
}

const NO_SOURCES: LeadSources = { files: {}, champions: {} };

/**
 * The trainer config of stage `k`, for its population at `generation` (its generation budget ends
 * the stage at the latest). A stage with a lead needs the run's lead `sources`.
 */
export function stageConfig(recipe: Recipe, k: number, seed: number, generation: number, sources: LeadSources = NO_SOURCES): TrainConfig {
  const s = recipe.stages[k];
  const lead = stageLead(recipe, k, sources);
  const handoff = stageHandoff(recipe, k, sources);
  const softStart = s.softStart ?? recipe.softStart;
  return defaultTrainConfig(stageTask(recipe, k), {
    seed: populationSeed(seed, stagePopulation(recipe, k)),
    populationSize: recipe.population,
    generations: generation + s.advance.maxGenerations,
    seconds: s.seconds,
    io: recipe.io,
    ...(softStart ? { softStart } : {}),
    ...(s.sim ? { sim: s.sim as TrainConfig['sim'] } : {}),
    ...(s.stallSeconds ? { stallSeconds: s.stallSeconds } : {}),
    ...(s.draws && s.draws > 1 ? { robust: { draws: s.draws, aggregate: s.aggregate ?? 'lowerHalfMean', racing: s.racing ?? true, keep: s.keep ?? 0.5, ...(s.fallFactor !== undefined ? { fallFactor: s.fallFactor } : {}) } } : {}),
    ...(s.kicks && s.kicks.count > 0 ? { kicks: { ...s.kicks } } : {}),
    ...(lead ? { lead } : {}),
    ...(handoff ? { handoff } : {}),
  });
}

export type StageEvent =
  | { kind: 'generation'; stage: number; record: GenerationRecord }
  | { kind: 'stage-end'; stage: number; population: string; generations: number; best: number; champion: Trainer['champion']; config: TrainConfig };

type RunState = Required<RecipeCheckpoint>;

/** A recipe run: a Trainer per population, the current stage's one running, its config changing at each stage's end. */
export class RecipeRun {
  private constructor(private state: RunState, private trainer: Trainer) {}

  /**
   * A new run. `leadFiles`: the parsed JSON of every lead file the recipe names (recipeLeadPaths),
   * by path; they are checked here and kept in the checkpoint.
   */
  static create(recipe: Recipe, seed: number, leadFiles: Readonly<Record<string, unknown>> = {}): RecipeRun {
    const r = parseRecipe(recipe);
    const leads = checkedLeadFiles(r, leadFiles, (k) => stageTask(r, k), kindOfStage(r));
    const trainer = Trainer.create(stageConfig(r, 0, seed, 0, { files: leads, champions: {} }));
    return new RecipeRun({
      format: RECIPE_CHECKPOINT_FORMAT, version: RECIPE_CHECKPOINT_VERSION, recipe: r, seed, stage: 0, stageStart: 0, stageBest: 0, done: false,
      trainer: trainer.toCheckpoint(), leads, champions: {}, parked: {},
    }, trainer);
  }

  static fromCheckpoint(json: RecipeCheckpoint): RecipeRun {
    if (!json || json.format !== RECIPE_CHECKPOINT_FORMAT) throw new Error('not an Arachne recipe checkpoint');
    if (json.version !== 1 && json.version !== RECIPE_CHECKPOINT_VERSION) throw new Error(`recipe checkpoint version ${String(json.version)} is not supported (1, ${RECIPE_CHECKPOINT_VERSION})`);
    const recipe = parseRecipe(json.recipe);
    if (!(Number.isInteger(json.stage) && json.stage >= 0 && json.stage < recipe.stages.length)) throw new Error(`recipe checkpoint: stage ${json.stage} is not in the recipe`);
    const leads = checkedLeadFiles(recipe, json.leads ?? {}, (k) => stageTask(recipe, k), kindOfStage(recipe));
    const named = leadStageNames(recipe);
    const champions: Record<string, GenomeFile> = {};
    for (const [name, file] of Object.entries(json.champions ?? {})) {
      if (!named.has(name)) throw new Error(`recipe checkpoint: champions.${name}: no stage's lead names ${name}`);
      try {
        champions[name] = validateGenomeFile(file);
      } catch (err) {
        throw new Error(`recipe checkpoint: champions.${name}: ${(err as Error).message}`);
      }
    }
    const pops = recipePopulations(recipe);
    const current = pops[stagePopulation(recipe, json.stage)].name;
    const parked: Record<string, TrainerCheckpoint> = {};
    for (const [name, cp] of Object.entries(json.parked ?? {})) {
      if (!pops.some((p) => p.name === name) || name === current) throw new Error(`recipe checkpoint: parked.${name}: not a population waiting for its next stage`);
      Trainer.fromCheckpoint(cp); // checked now, used when its next stage begins
      parked[name] = cp;
    }
    return new RecipeRun({ ...json, version: RECIPE_CHECKPOINT_VERSION, recipe, leads, champions, parked }, Trainer.fromCheckpoint(json.trainer));
  }

  get recipe(): Recipe { return this.state.recipe; }
  get seed(): number { return this.state.seed; }
  get stage(): number { return this.state.stage; }
  get stageName(): string { return this.state.recipe.stages[this.state.stage].name; }
  /** The name of the population the current stage trains. */
  get population(): string { return recipePopulations(this.state.recipe)[stagePopulation(this.state.recipe, this.state.stage)].name; }
  get done(): boolean { return this.state.done; }
  /** Generations run so far, of all populations. */
  get generation(): number {
    return this.trainer.generation + Object.values(this.state.parked).reduce((n, cp) => n + cp.population.generation, 0);
  }
  /** Generations run in the current stage. */
  get stageGenerations(): number { return this.trainer.generation - this.state.stageStart; }
  get current(): Trainer { return this.trainer; }

  /** One generation; then, if the stage's advance rule holds, the next stage (or the end). */
  async step(evaluator: Evaluator, onResult?: (r: EvalResult, done: number, total: number) => void): Promise<StageEvent[]> {
    if (this.state.done) throw new Error('the recipe has finished');
    const record = await this.trainer.runGeneration(evaluator, onResult);
    const events: StageEvent[] = [{ kind: 'generation', stage: this.state.stage, record }];
    this.state.stageBest = Math.max(this.state.stageBest, record.best);
    const s = this.state.recipe.stages[this.state.stage];
    const gens = this.stageGenerations;
    const reached = s.advance.fitness !== undefined && this.state.stageBest >= s.advance.fitness && gens >= (s.advance.minGenerations ?? 1);
    if (reached || gens >= s.advance.maxGenerations) {
      const champion = this.trainer.champion;
      events.push({ kind: 'stage-end', stage: this.state.stage, population: this.population, generations: gens, best: this.state.stageBest, champion, config: this.trainer.config });
      // A champion a later stage hands over from is kept, as a genome file with no clock in it.
      if (champion && leadStageNames(this.state.recipe).has(s.name)) this.state.champions[s.name] = championFile(this.trainer.config, champion, LEAD_CREATED_AT);
      if (this.state.stage + 1 >= this.state.recipe.stages.length) this.state.done = true;
      else this.advance();
    }
    this.state.trainer = this.trainer.toCheckpoint();
    return events;
  }

  private advance(): void {
    const recipe = this.state.recipe;
    const k = this.state.stage + 1;
    const pops = recipePopulations(recipe);
    const from = pops[stagePopulation(recipe, this.state.stage)].name;
    const to = pops[stagePopulation(recipe, k)].name;
    let base: TrainerCheckpoint | undefined = this.trainer.toCheckpoint();
    if (from !== to) {
      this.state.parked[from] = base;
      base = this.state.parked[to];
      delete this.state.parked[to];
    }
    if (base && recipe.restartImprovement) base = { ...base, population: withImprovementRestarted(base.population) };
    const sources: LeadSources = { files: this.state.leads, champions: this.state.champions };
    // Same population, new scoring; the champion starts afresh, as scores of two stages differ in scale.
    this.trainer = base
      ? Trainer.fromCheckpoint({ ...base, config: stageConfig(recipe, k, this.state.seed, base.population.generation, sources), champion: null })
      : Trainer.create(stageConfig(recipe, k, this.state.seed, 0, sources));
    this.state.stage = k;
    this.state.stageStart = this.trainer.generation;
    this.state.stageBest = 0;
  }

  toCheckpoint(): RecipeCheckpoint {
    return { ...this.state, champions: { ...this.state.champions }, parked: { ...this.state.parked }, trainer: this.trainer.toCheckpoint() };
  }
}

/** The stage whose champion is population `p`'s result: its last stage. */
export function resultStage(recipe: Recipe, p: number): number {
  let last = -1;
  recipe.stages.forEach((_, k) => { if (stagePopulation(recipe, k) === p) last = k; });
  return last;
}

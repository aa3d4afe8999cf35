/**
 * Training recipes: one population taken from NEAT's minimal seed through a list of stages, each a
 * change of what the same population is scored on (episode length, draws, disturbances, start
 * noise), with a rule for when to go on. A recipe is data, a small versioned JSON file
 * (public/recipes/*.json, so the page and the CLI read the same ones):
 *
 *   format   "arachne-recipe"
 *   version  1
 *   name, description
 *   task     the controller kind it trains: walk | stand | turn_left | turn_right
 *   io       the IO scheme (controller.ts): paper | rhythm
 *   population  genomes (NEAT's population size)
 *   stages   [{ name, task?, seconds, stallSeconds?, sim? (over TRAINING_SIM_PARAMS), draws?, aggregate?,
 *              racing?, kicks?: { count, strength }, advance: { fitness?, minGenerations?, maxGenerations } }]
 *
 * A stage's `task` (default: the recipe's) may change what the population learns, within one
 * controller kind (controller-kinds.ts: the same substrate and outputs): a turner recipe first
 * evolves a gait on the walking task, then turns it, as the shipped turners were made by hand
 * (`--init` the walker); `task` is then what the last stage trains.
 *
 * A stage ends when its best generation fitness reached `advance.fitness` after at least
 * `minGenerations` (default 1), or after `maxGenerations`. The next stage keeps the population (so
 * its diversity, species and innovations) and changes only the scoring; each stage's champion is
 * its own (scores of different stages are not comparable). The whole run, the recipe included,
 * is one checkpoint (RecipeCheckpoint), so a resume continues exactly, mid-stage too.
 */
import * as v from 'valibot';
import { Trainer, defaultTrainConfig, type GenerationRecord, type TrainConfig, type TrainerCheckpoint } from './trainer.js';
import type { Evaluator } from './evaluator.js';
import type { EvalResult } from './eval-context.js';
import { IO_SCHEMES, type IoScheme } from '../episode/controller-kinds.js';
import { controllerKind } from '../episode/controller-kinds.js';
import { AGGREGATES, type Aggregate } from './robust.js';
import { validateSimParams } from '../../sim/params.js';

export const RECIPE_FORMAT = 'arachne-recipe';
export const RECIPE_VERSION = 1;
export const RECIPE_CHECKPOINT_FORMAT = 'arachne-recipe-checkpoint';

const count = (lo: number, hi: number) => v.pipe(v.number(), v.integer(), v.minValue(lo), v.maxValue(hi));
const real = (lo: number, hi: number) => v.pipe(v.number(), v.finite(), v.minValue(lo), v.maxValue(hi));

const StageSchema = v.strictObject({
  name: v.pipe(v.string(), v.regex(/^[a-z0-9-]{1,40}$/, 'a stage name is 1-40 of a-z, 0-9, -')),
  task: v.optional(v.picklist(['walk', 'stand', 'turn_left', 'turn_right'])),
  seconds: real(0.1, 3600),
  stallSeconds: v.optional(count(1, 3600)),
  sim: v.optional(v.record(v.string(), v.union([v.number(), v.string()]))),
  draws: v.optional(count(1, 64)),
  aggregate: v.optional(v.picklist(AGGREGATES as Aggregate[])),
  racing: v.optional(v.boolean()),
  kicks: v.optional(v.strictObject({ count: count(0, 1000), strength: real(0, 2) })),
  advance: v.strictObject({ fitness: v.optional(real(0, 1e9)), minGenerations: v.optional(count(1, 1e6)), maxGenerations: count(1, 1e6) }),
});

const RecipeSchema = v.strictObject({
  format: v.literal(RECIPE_FORMAT),
  version: v.literal(RECIPE_VERSION),
  name: v.pipe(v.string(), v.minLength(1), v.maxLength(80)),
  description: v.optional(v.pipe(v.string(), v.maxLength(4000))),
  task: v.picklist(['walk', 'stand', 'turn_left', 'turn_right']),
  io: v.picklist(IO_SCHEMES as IoScheme[]),
  population: count(4, 10000),
  stages: v.pipe(v.array(StageSchema), v.minLength(1), v.maxLength(20)),
});

export type Recipe = v.InferOutput<typeof RecipeSchema>;
export type RecipeStage = Recipe['stages'][number];

/** Parses and checks a recipe (from a file, the page or a checkpoint); throws a clear error. */
export function parseRecipe(input: unknown): Recipe {
  const r = v.safeParse(RecipeSchema, input);
  if (!r.success) {
    const i = r.issues[0];
    throw new Error(`recipe: ${v.getDotPath(i) ?? '(root)'}: ${i.message}`);
  }
  const recipe = r.output;
  recipe.stages.forEach((s, k) => {
    if (s.sim) {
      const checked = validateSimParams(s.sim);
      if (!checked.ok) throw new Error(`recipe: stages.${k}.sim: ${checked.errors.join('; ')}`);
    }
    const task = s.task ?? recipe.task;
    if (controllerKind(task) !== controllerKind(recipe.task)) throw new Error(`recipe: stages.${k}.task: ${task} trains a ${controllerKind(task).name}, the recipe a ${controllerKind(recipe.task).name} (one population, one substrate)`);
    if (s.stallSeconds !== undefined && task !== 'walk') throw new Error(`recipe: stages.${k}.stallSeconds: a stall stop is for walking stages`);
    if (s.stallSeconds !== undefined && s.stallSeconds >= s.seconds) throw new Error(`recipe: stages.${k}.stallSeconds must be shorter than its episode`);
  });
  return recipe;
}

export interface RecipeCheckpoint {
  format: typeof RECIPE_CHECKPOINT_FORMAT;
  version: 1;
  recipe: Recipe;
  seed: number;
  stage: number;
  /** Generation (of the whole run) at which the current stage began. */
  stageStart: number;
  /** Best generation fitness seen in the current stage. */
  stageBest: number;
  /** Set when the last stage has ended. */
  done: boolean;
  trainer: TrainerCheckpoint;
}

/** The trainer config of one stage, for a run at `generation` (its generation budget ends the stage at the latest). */
export function stageConfig(recipe: Recipe, k: number, seed: number, generation: number): TrainConfig {
  const s = recipe.stages[k];
  const config = defaultTrainConfig(s.task ?? recipe.task, {
    seed,
    populationSize: recipe.population,
    generations: generation + s.advance.maxGenerations,
    seconds: s.seconds,
    io: recipe.io,
    ...(s.sim ? { sim: s.sim as TrainConfig['sim'] } : {}),
    ...(s.stallSeconds ? { stallSeconds: s.stallSeconds } : {}),
    ...(s.draws && s.draws > 1 ? { robust: { draws: s.draws, aggregate: s.aggregate ?? 'lowerHalfMean', racing: s.racing ?? true, keep: 0.5 } } : {}),
    ...(s.kicks && s.kicks.count > 0 ? { kicks: { ...s.kicks } } : {}),
  });
  return config;
}

export type StageEvent = { kind: 'generation'; stage: number; record: GenerationRecord } | { kind: 'stage-end'; stage: number; generations: number; best: number; champion: Trainer['champion']; config: TrainConfig };

/** A recipe run: a Trainer whose config changes at each stage's end. */
export class RecipeRun {
  private constructor(private state: RecipeCheckpoint, private trainer: Trainer) {}

  static create(recipe: Recipe, seed: number): RecipeRun {
    const r = parseRecipe(recipe);
    const trainer = Trainer.create(stageConfig(r, 0, seed, 0));
    return new RecipeRun({ format: RECIPE_CHECKPOINT_FORMAT, version: 1, recipe: r, seed, stage: 0, stageStart: 0, stageBest: 0, done: false, trainer: trainer.toCheckpoint() }, trainer);
  }

  static fromCheckpoint(json: RecipeCheckpoint): RecipeRun {
    if (!json || json.format !== RECIPE_CHECKPOINT_FORMAT) throw new Error('not an Arachne recipe checkpoint');
    if (json.version !== 1) throw new Error(`recipe checkpoint version ${String(json.version)} is not supported (1)`);
    const recipe = parseRecipe(json.recipe);
    if (!(Number.isInteger(json.stage) && json.stage >= 0 && json.stage < recipe.stages.length)) throw new Error(`recipe checkpoint: stage ${json.stage} is not in the recipe`);
    return new RecipeRun({ ...json, recipe }, Trainer.fromCheckpoint(json.trainer));
  }

  get recipe(): Recipe { return this.state.recipe; }
  get stage(): number { return this.state.stage; }
  get stageName(): string { return this.state.recipe.stages[this.state.stage].name; }
  get done(): boolean { return this.state.done; }
  get generation(): number { return this.trainer.generation; }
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
      events.push({ kind: 'stage-end', stage: this.state.stage, generations: gens, best: this.state.stageBest, champion: this.trainer.champion, config: this.trainer.config });
      if (this.state.stage + 1 >= this.state.recipe.stages.length) this.state.done = true;
      else this.advance();
    }
    this.state.trainer = this.trainer.toCheckpoint();
    return events;
  }

  private advance(): void {
    const k = this.state.stage + 1;
    const cp = this.trainer.toCheckpoint();
    // Same population, new scoring; the champion starts afresh, as scores of two stages differ in scale.
    this.trainer = Trainer.fromCheckpoint({ ...cp, config: stageConfig(this.state.recipe, k, this.state.seed, this.trainer.generation), champion: null });
    this.state.stage = k;
    this.state.stageStart = this.trainer.generation;
    this.state.stageBest = 0;
  }

  toCheckpoint(): RecipeCheckpoint {
    return { ...this.state, trainer: this.trainer.toCheckpoint() };
  }
}

/**
 * A recipe run: a Trainer per population taken through the recipe's stages (the recipe format and
 * its rules: recipe-format.ts), checkpointed as one RecipeCheckpoint so a resume continues exactly,
 * mid-stage too.
 *
 * Restarts (recipe version 3, a stage's `advance.restarts`): when such a stage ends at its budget
 * without reaching its fitness, and the run has restarted fewer times than it allows, the whole run
 * starts over from NEAT's minimal seed at stage 1, every population afresh, with the next attempt's
 * seed (attemptSeed). Why: from scratch, a lineage that will become a walker climbs fast, while one
 * that will not creeps and levels off below the mark (docs/RESULTS.md, sessions 17-18), so the
 * budget left is better spent on a new lineage than on more generations of that one.
 *
 * A stage with `advance.restartUnless` (recipe version 4) also restarts, within the same restarts,
 * when it reaches its fitness with a champion whose check (champion-check.ts) falls too seldom or too
 * often. Why: at the end of `gait`, lineages whose champion still fell in most starts became walkers
 * in `steady` 3 times in 4, and those whose champion was already upright never did (0 in 8;
 * docs/RESULTS.md, session 19), so such a lineage is dropped before its 20 generations of `steady`.
 */
import { Trainer, defaultTrainConfig, type GenerationRecord, type TrainConfig, type TrainerCheckpoint } from './trainer.js';
import type { Evaluator } from './evaluator.js';
import type { EvalResult } from './eval-context.js';
import { deriveSeed } from '../../core/rng.js';
import { withImprovementRestarted } from '../neat/index.js';
import { validateGenomeFile, type GenomeFile } from '../files/genome-file.js';
import { championFile } from './champion-file.js';
import { checkChampion, type ChampionCheck } from './champion-check.js';
import { LEAD_CREATED_AT, checkedLeadFiles, leadStageNames, stageLead, type LeadSources } from './recipe-leads.js';
import { stageHandoff } from './recipe-handoff.js';
import { kindOfStage, maxRestarts, parseRecipe, recipePopulations, stagePopulation, stageTask, type Recipe, type RecipeStage } from './recipe-format.js';

export * from './recipe-format.js';

export const RECIPE_CHECKPOINT_FORMAT = 'arachne-recipe-checkpoint';
export const RECIPE_CHECKPOINT_VERSION = 3;
/**
 * The checkpoint of a recipe run, version 3. Older ones still load: version 2 is version 3 with
 * `attempt` and `priorGenerations` 0 (no restart); version 1, written before populations and
 * leads, is version 2 with `leads`, `champions` and `parked` empty.
 */
export interface RecipeCheckpoint {
  format: typeof RECIPE_CHECKPOINT_FORMAT;
  version: 1 | 2 | 3;
  recipe: Recipe;
  /** The run seed (attempt 0's; later attempts derive theirs from it: attemptSeed). */
  seed: number;
  /** Restarts so far (0: the first attempt). */
  attempt?: number;
  /** Generations of all populations in the attempts before this one. */
  priorGenerations?: number;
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

/** The seed attempt `a` of a run trains with: the run seed for the first, derived from it after each restart. */
export function attemptSeed(seed: number, a: number): number {
  return a === 0 ? seed : deriveSeed(seed, 0x52535452, a); // 'RSTR'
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
    ...(recipe.restOffset ? { restOffset: recipe.restOffset } : {}),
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
  /** Stage `stage` ended; `check`: its champion's, when its advance.restartUnless let the run go on. */
  | { kind: 'stage-end'; stage: number; population: string; generations: number; best: number; champion: Trainer['champion']; config: TrainConfig; check?: ChampionCheck }
  /**
   * The run starts over from stage `stage`: it missed its fitness within its budget (`why` 'missed'),
   * or reached it with a champion whose `check` its advance.restartUnless refused ('check').
   * `attempt` is the new attempt's number (1: the first restart).
   */
  | { kind: 'restart'; stage: number; population: string; generations: number; best: number; champion: Trainer['champion']; config: TrainConfig; attempt: number; why: 'missed' | 'check'; check?: ChampionCheck };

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
      format: RECIPE_CHECKPOINT_FORMAT, version: RECIPE_CHECKPOINT_VERSION, recipe: r, seed, attempt: 0, priorGenerations: 0, stage: 0, stageStart: 0, stageBest: 0, done: false,
      trainer: trainer.toCheckpoint(), leads, champions: {}, parked: {},
    }, trainer);
  }

  static fromCheckpoint(json: RecipeCheckpoint): RecipeRun {
    if (!json || json.format !== RECIPE_CHECKPOINT_FORMAT) throw new Error('not an Arachne recipe checkpoint');
    if (![1, 2, RECIPE_CHECKPOINT_VERSION].includes(json.version)) throw new Error(`recipe checkpoint version ${String(json.version)} is not supported (1-${RECIPE_CHECKPOINT_VERSION})`);
    const recipe = parseRecipe(json.recipe);
    const attempt = json.attempt ?? 0;
    const priorGenerations = json.priorGenerations ?? 0;
    const allowed = maxRestarts(recipe);
    if (!(Number.isInteger(attempt) && attempt >= 0 && attempt <= allowed)) throw new Error(`recipe checkpoint: attempt ${String(attempt)}: the recipe allows ${allowed} restart(s)`);
    if (!(Number.isInteger(priorGenerations) && priorGenerations >= 0 && (attempt > 0 || priorGenerations === 0))) throw new Error(`recipe checkpoint: priorGenerations ${String(priorGenerations)} is not a count of earlier attempts' generations`);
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
    return new RecipeRun({ ...json, version: RECIPE_CHECKPOINT_VERSION, recipe, attempt, priorGenerations, leads, champions, parked }, Trainer.fromCheckpoint(json.trainer));
  }

  get recipe(): Recipe { return this.state.recipe; }
  get seed(): number { return this.state.seed; }
  /** Restarts so far (0: the first attempt). */
  get attempt(): number { return this.state.attempt; }
  get stage(): number { return this.state.stage; }
  get stageName(): string { return this.state.recipe.stages[this.state.stage].name; }
  /** The name of the population the current stage trains. */
  get population(): string { return recipePopulations(this.state.recipe)[stagePopulation(this.state.recipe, this.state.stage)].name; }
  get done(): boolean { return this.state.done; }
  /** Generations run so far, of all populations and attempts. */
  get generation(): number {
    return this.state.priorGenerations + this.trainer.generation + Object.values(this.state.parked).reduce((n, cp) => n + cp.population.generation, 0);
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
      const ended = { stage: this.state.stage, population: this.population, generations: gens, best: this.state.stageBest, champion, config: this.trainer.config };
      // parseRecipe allows restarts only with an advance.fitness, so a stage that has them can miss.
      const canRestart = this.state.attempt < (s.advance.restarts ?? 0);
      const unless = s.advance.restartUnless;
      const check = reached && canRestart && unless && champion
        ? await checkChampion(evaluator, champion, this.trainer.config, { starts: unless.starts, seconds: unless.seconds, noise: unless.restNoise })
        : undefined;
      const refused = check !== undefined && !(check.falls >= (unless!.minFalls ?? 0) && check.falls <= (unless!.maxFalls ?? unless!.starts));
      if ((!reached && canRestart) || refused) {
        events.push({ kind: 'restart', ...ended, attempt: this.state.attempt + 1, why: refused ? 'check' : 'missed', ...(check ? { check } : {}) });
        this.restart();
      } else {
        events.push({ kind: 'stage-end', ...ended, ...(check ? { check } : {}) });
        // A champion a later stage hands over from is kept, as a genome file with no clock in it.
        if (champion && leadStageNames(this.state.recipe).has(s.name)) this.state.champions[s.name] = championFile(this.trainer.config, champion, LEAD_CREATED_AT);
        if (this.state.stage + 1 >= this.state.recipe.stages.length) this.state.done = true;
        else this.advance();
      }
    }
    this.state.trainer = this.trainer.toCheckpoint();
    return events;
  }

  /** Starts the run over at stage 1 from NEAT's seed (every population afresh), as the next attempt. */
  private restart(): void {
    this.state.priorGenerations = this.generation;
    this.state.attempt++;
    this.state.champions = {};
    this.state.parked = {};
    this.trainer = Trainer.create(stageConfig(this.state.recipe, 0, attemptSeed(this.state.seed, this.state.attempt), 0, { files: this.state.leads, champions: {} }));
    this.state.stage = 0;
    this.state.stageStart = 0;
    this.state.stageBest = 0;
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
    const seed = attemptSeed(this.state.seed, this.state.attempt);
    // Same population, new scoring; the champion starts afresh, as scores of two stages differ in scale.
    this.trainer = base
      ? Trainer.fromCheckpoint({ ...base, config: stageConfig(recipe, k, seed, base.population.generation, sources), champion: null })
      : Trainer.create(stageConfig(recipe, k, seed, 0, sources));
    this.state.stage = k;
    this.state.stageStart = this.trainer.generation;
    this.state.stageBest = 0;
  }

  toCheckpoint(): RecipeCheckpoint {
    return { ...this.state, champions: { ...this.state.champions }, parked: { ...this.state.parked }, trainer: this.trainer.toCheckpoint() };
  }
}

/** A stage champion's check in words, against the stage's advance.restartUnless: "7 of 8 starts fell (goes on with 6-8), 4.31 units per 10 s". */
export function checkText(check: ChampionCheck, stage: RecipeStage): string {
  const u = stage.advance.restartUnless;
  const rule = u ? ` (goes on with ${u.minFalls ?? 0}-${u.maxFalls ?? u.starts})` : '';
  return `${check.falls}${u ? ` of ${u.starts}` : ''} starts fell${rule}, ${check.per10s.toFixed(2)} units per 10 s`;
}

/** Why a run restarted, in words (the CLI's and the bench's logs): "missed its fitness after 40 generations (best 7.4200)", or "reached ..., but its champion's check refused it (...)". */
export function restartText(e: Extract<StageEvent, { kind: 'restart' }>, recipe: Recipe): string {
  const after = `after ${e.generations} generations (best ${e.best.toFixed(4)})`;
  return e.why === 'check' && e.check
    ? `reached its fitness ${after}, but its champion's check refused it (${checkText(e.check, recipe.stages[e.stage])})`
    : `missed its fitness ${after}`;
}

/** The stage whose champion is population `p`'s result: its last stage. */
export function resultStage(recipe: Recipe, p: number): number {
  let last = -1;
  recipe.stages.forEach((_, k) => { if (stagePopulation(recipe, k) === p) last = k; });
  return last;
}

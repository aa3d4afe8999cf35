/**
 * Training recipes: populations taken from NEAT's minimal seed through a list of stages, each a
 * change of what a population is scored on (task, episode length, draws, disturbances, start
 * noise, a lead controller), with a rule for when to go on. A recipe is data, a small versioned
 * JSON file (public/recipes/*.json, so the page and the CLI read the same ones):
 *
 *   format   "arachne-recipe"
 *   version  5 (older files still load: version 4 is version 5 without `restOffset`; version 3 is
 *            version 4 without `advance.restartUnless`;
 *            version 2 is version 3 without `advance.restarts`; version 1
 *            is version 2 without `populations`, stage `population`, stage `lead` and the *_after_*
 *            stage tasks)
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
 *   restOffset  optional (version 5, one-population recipes): the controllers' joint outputs are
 *            offsets from the rest pose scaled by it (hyperneat/rest-offset.ts), in every stage, so
 *            NEAT's minimal seed starts near the standing pose; absent: absolute commands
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
 *              advance: { fitness?, minGenerations?, maxGenerations, restarts? (version 3),
 *                         restartUnless?: { starts, seconds, restNoise, minFalls?, maxFalls? } (version 4) } }]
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
 * `minGenerations` (default 1), or after `maxGenerations`. A stage with `restarts: N` that ends at its
 * budget without reaching its `fitness` (required with it) instead starts the whole run over, up to N
 * times in the run (recipe.ts says why); once they are used up it goes on as any stage. With
 * `restartUnless` (version 4; it needs `restarts`) a stage that does reach its fitness has its champion
 * checked first (champion-check.ts: `starts` starts perturbed by `restNoise`, `seconds` each), and the
 * run restarts, within the same restarts, unless between `minFalls` and `maxFalls` of them fell. The next stage of the same population
 * keeps that population (so its diversity, species and innovations) and changes only the scoring;
 * a stage of another population takes that one up where its last stage left it (or starts it from
 * NEAT's seed, with its own seed derived from the run's). Each stage's champion is its own (scores of
 * different stages are not comparable); a population's last stage's champion is its result. The
 * whole run (the recipe, every population, the lead files and the stage champions used as leads) is
 * one checkpoint (RecipeCheckpoint, recipe.ts), so a resume continues exactly, mid-stage too.
 */
import * as v from 'valibot';
import { IO_SCHEMES, controllerKind, type ControllerKindName, type IoScheme } from '../episode/controller-kinds.js';
import { TASKS, baseTask, type BaseTask, type TaskName } from '../episode/task-registry.js';
import { MAX_BEFORE, MAX_LEADS, MAX_LEAD_SECONDS } from '../episode/lead.js';
import { AGGREGATES, type Aggregate } from './robust.js';
import { validateSimParams } from '../../sim/params.js';
import { MAX_SOFT_START } from '../hyperneat/soft-start.js';
import { MAX_REST_OFFSET } from '../hyperneat/rest-offset.js';
import { LEAD_PATH, stageLeadProblems } from './recipe-leads.js';
import { stageHandoffProblems } from './recipe-handoff.js';

export const RECIPE_FORMAT = 'arachne-recipe';
export const RECIPE_VERSION = 4;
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
  advance: v.strictObject({
    fitness: v.optional(real(0, 1e9)), minGenerations: v.optional(count(1, 1e6)), maxGenerations: count(1, 1e6), restarts: v.optional(count(1, 100)),
    restartUnless: v.optional(v.strictObject({
      starts: count(1, 64), seconds: real(0.1, 600), restNoise: real(0, 1), minFalls: v.optional(count(0, 64)), maxFalls: v.optional(count(0, 64)),
    })),
  }),
});

const RecipeSchema = v.strictObject({
  format: v.literal(RECIPE_FORMAT),
  version: v.picklist([1, 2, 3, 4, 5] as const),
  name: v.pipe(v.string(), v.minLength(1), v.maxLength(80)),
  description: v.optional(v.pipe(v.string(), v.maxLength(4000))),
  task: v.optional(v.picklist(BASE_TASKS)),
  populations: v.optional(v.pipe(v.array(v.strictObject({ name: populationName, task: v.picklist(BASE_TASKS) })), v.minLength(2), v.maxLength(4))),
  io: v.picklist(IO_SCHEMES as IoScheme[]),
  softStart: v.optional(real(0, MAX_SOFT_START)),
  restOffset: v.optional(v.pipe(v.number(), v.finite(), v.gtValue(0), v.maxValue(MAX_REST_OFFSET))),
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

/** The most restarts a run of `recipe` can make: a stage restarts only while the run has made fewer than it allows (0: none). */
export function maxRestarts(recipe: Recipe): number {
  return recipe.stages.reduce((n, s) => Math.max(n, s.advance.restarts ?? 0), 0);
}

/** Stage j's controller kind (for the lead and handoff checks). */
export const kindOfStage = (recipe: Recipe) => (j: number): ControllerKindName => controllerKind(stageTask(recipe, j)).name;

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
  recipe.stages.forEach((s, k) => {
    if (s.advance.restarts === undefined) return;
    if (recipe.version < 3) fail(`stages.${k}.advance.restarts: needs version 3 of the recipe format`);
    if (s.advance.fitness === undefined) fail(`stages.${k}.advance.restarts: a restart is for a stage that misses its fitness; give it advance.fitness`);
  });
  recipe.stages.forEach((s, k) => {
    const u = s.advance.restartUnless;
    if (u === undefined) return;
    const at = `stages.${k}.advance.restartUnless`;
    if (recipe.version < 4) fail(`${at}: needs version 4 of the recipe format`);
    if (s.advance.restarts === undefined) fail(`${at}: it restarts within advance.restarts; give the stage those`);
    if (u.minFalls === undefined && u.maxFalls === undefined) fail(`${at}: give minFalls and/or maxFalls (the falls, of its starts, that let the run go on)`);
    if ((u.minFalls ?? 0) > (u.maxFalls ?? u.starts)) fail(`${at}: minFalls ${u.minFalls} is more than ${u.maxFalls === undefined ? `its ${u.starts} starts` : `maxFalls ${u.maxFalls}`}`);
    if ((u.maxFalls ?? 0) > u.starts) fail(`${at}: maxFalls ${u.maxFalls} is more than its ${u.starts} starts`);
  });
  if (recipe.restOffset !== undefined) {
    if (recipe.version < 5) fail('restOffset: needs version 5 of the recipe format');
    if (recipe.populations) fail('restOffset: is for a recipe of one population (each population of a set would need its own)');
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

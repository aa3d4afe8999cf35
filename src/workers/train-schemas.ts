/**
 * The valibot schemas of what a page training run carries whole: its config, checkpoint (plain or
 * recipe), generation records, genome files and stage champions. train-protocol.ts builds its worker
 * messages and IndexedDB records from them. Each module's own validator (genome files, NEAT params,
 * physics, recipes, the population) does the deep checks, reported as schema issues.
 */
import { MAX_SOFT_START } from '../evolve/hyperneat/soft-start.js';
import { MAX_REST_OFFSET } from '../evolve/hyperneat/rest-offset.js';
import * as v from 'valibot';
import { CHECKPOINT_FORMAT, CHECKPOINT_VERSION, checkedStallSeconds } from '../evolve/train/trainer.js';
import { validateGenomeFile } from '../evolve/files/genome-file.js';
import { CppnGenomeSchema, SubstrateSchema } from '../evolve/files/genome-schema.js';
import type { CppnGenome } from '../evolve/genome/genome-types.js';
import { genomeProblems } from '../evolve/neat/genome-ops.js';
import { validateNeatParams } from '../evolve/neat/params.js';
import { POPULATION_FORMAT, parsePopulationJson, type PopulationJson } from '../evolve/neat/population-json.js';
import { TASKS } from '../evolve/episode/tasks.js';
import { IO_SCHEMES } from '../evolve/episode/controller-kinds.js';
import { AGGREGATES, robustProblems, type RobustScoring } from '../evolve/train/robust.js';
import { MAX_LEADS, leadRangeProblems, restRangeProblems } from '../evolve/episode/lead.js';
import { validateSimParams } from '../sim/params.js';
import { RECIPE_CHECKPOINT_FORMAT, RECIPE_CHECKPOINT_VERSION, parseRecipe } from '../evolve/train/recipe.js';

const finite = v.pipe(v.number(), v.finite());
export const nonNegative = v.pipe(v.number(), v.finite(), v.minValue(0));
export const whole = (lo: number, hi: number, what: string) =>
  v.pipe(v.number(`${what} must be a number`), v.integer(`${what} must be a whole number in [${lo}, ${hi}]`),
    v.minValue(lo, `${what} must be a whole number in [${lo}, ${hi}]`), v.maxValue(hi, `${what} must be a whole number in [${lo}, ${hi}]`));
const terms = v.pipe(v.record(v.pipe(v.string(), v.maxLength(64)), finite), v.check((r) => Object.keys(r).length <= 500, 'at most 500 terms'));
export const shortText = v.pipe(v.string(), v.maxLength(2000));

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

/** Any value, checked (and normalised) by a module's own validator; its error becomes the issue. */
function checkedBy<T>(validate: (raw: unknown) => T) {
  return v.pipe(
    v.unknown(),
    v.rawTransform(({ dataset, addIssue, NEVER }) => {
      try {
        return validate(dataset.value);
      } catch (err) {
        addIssue({ message: err instanceof Error ? err.message : String(err) });
        return NEVER;
      }
    }),
  );
}

/** A genome file, checked (and normalised) by validateGenomeFile. */
export const GenomeFileValue = checkedBy(validateGenomeFile);
/** A lead file of a run's config (lead-config.ts LeadConfig: a pool's other leads, a chain's pool). */
const LeadFileValue = v.object({ file: GenomeFileValue, path: v.optional(shortText) });

export const WasmModule = v.custom<WebAssembly.Module>(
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
      // A handover pool (lead-config.ts LeadConfig.others): kept, or a resumed run would lose its leads.
      others: v.optional(v.pipe(v.array(LeadFileValue), v.maxLength(MAX_LEADS - 1))),
      // The chain before the lead (lead-config.ts LeadConfig.before); checkedLead checks the draw.
      before: v.optional(v.object({
        pool: v.pipe(v.array(LeadFileValue), v.maxLength(MAX_LEADS)),
        count: v.tuple([finite, finite]),
        seconds: v.tuple([finite, finite]),
      })),
      // The rest pose after the lead (lead-config.ts LeadConfig.rest).
      rest: v.optional(v.pipe(v.tuple([finite, finite]), problems((r) => restRangeProblems(r)))),
    })),
    // A follower after each evaluation (handoff-config.ts HandoffConfig); checkedHandoff checks the numbers.
    handoff: v.optional(v.object({
      pool: v.pipe(v.array(LeadFileValue), v.minLength(1), v.maxLength(MAX_LEADS)),
      seconds: v.tuple([finite, finite]),
      weight: finite,
      speed: finite,
      at: v.optional(v.tuple([finite, finite])),
    })),
    robust: v.optional(v.pipe(
      v.object({ draws: v.number(), aggregate: v.picklist(AGGREGATES), racing: v.boolean(), keep: v.number(), fallFactor: v.optional(v.number()) }),
      problems((r) => robustProblems(r as RobustScoring)),
    )),
    kicks: v.optional(v.object({ count: whole(0, 1000, 'kicks.count'), strength: v.pipe(finite, v.minValue(0), v.maxValue(2)) })),
    io: v.optional(v.picklist(IO_SCHEMES)),
    initialGenome: v.optional(Genome),
    mirror: v.optional(v.boolean()),
    softStart: v.optional(v.pipe(finite, v.minValue(0), v.maxValue(MAX_SOFT_START))),
    restOffset: v.optional(v.pipe(finite, v.gtValue(0), v.maxValue(MAX_REST_OFFSET))),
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
export const RecipeValue = checkedBy(parseRecipe);

export const RecipeCheckpointSchema = v.pipe(
  v.looseObject({
    format: v.literal(RECIPE_CHECKPOINT_FORMAT, 'not an Arachne recipe checkpoint'),
    version: v.picklist([1, 2, RECIPE_CHECKPOINT_VERSION], `recipe checkpoint version must be 1-${RECIPE_CHECKPOINT_VERSION}`),
    recipe: RecipeValue,
    seed: whole(0, 0xffffffff, 'seed'),
    // Version 3: the restarts so far and the generations before the current attempt.
    attempt: v.optional(whole(0, 100, 'attempt')),
    priorGenerations: v.optional(whole(0, 1e9, 'priorGenerations')),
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

export const StageChampionSchema = v.object({
  stage: whole(0, 19, 'stage'),
  name: v.pipe(v.string(), v.maxLength(40)),
  generations: whole(1, 1e6, 'generations'),
  best: nonNegative,
  file: GenomeFileValue,
});

export const PopulationOverrideSchema = v.object({ from: whole(4, 10000, 'populationOverride.from'), to: whole(4, 10000, 'populationOverride.to') });
export const StageChampions = v.pipe(v.array(StageChampionSchema), v.maxLength(20));

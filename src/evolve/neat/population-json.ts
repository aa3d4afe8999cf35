/**
 * The population checkpoint format: everything a resumed run needs to continue bit-for-bit
 * (parameters, the dynamic threshold, genomes and their ids, species with their ages and
 * representatives, the innovation database, the rng's four state words, counters, best-ever).
 *
 * Versioned: a newer version is rejected with a clear message rather than misread. The shape is
 * checked here, once, so Population itself can trust its state.
 *
 * Version 2 added `repeats` (which current genomes are the same network as scored ones) and the
 * parameters in NEW_PARAM_KEYS. A version-1 checkpoint still loads: its parameters get those
 * defaults, and its current generation has no repeats (every genome is evaluated once more). It
 * continues under today's NEAT, so not as the build that wrote it would have.
 */
import type { CppnGenome } from '../genome/genome-types.js';
import type { InnovationDbJson } from './innovation.js';
import { freezeGenome, genomeProblems } from './genome-ops.js';
import { type NeatParams, validateNeatParams, withNewParamDefaults } from './params.js';
import type { Species } from './species.js';

export const POPULATION_FORMAT = 'arachne-neat-population';
export const POPULATION_VERSION = 2;

/** What network a genome of the current generation repeats (Population.repeats()). */
export type Repeat =
  /**
   * Genome `index` (id `genomeId`) of the generation just told, `generation`, told `fitness` there;
   * `times`: in how many consecutive generations this network has been told.
   */
  | { kind: 'told'; generation: number; index: number; genomeId: number; fitness: number; times: number }
  /** Genome `index` (earlier) of this same generation, which is not itself a repeat. */
  | { kind: 'sibling'; index: number };

/** Population's mutable state (the rng and innovation db live beside it). */
export interface PopulationState {
  params: NeatParams;
  compatThreshold: number;
  generation: number;
  genomes: CppnGenome[];
  ids: number[];
  species: Species[];
  nextGenomeId: number;
  nextSpeciesId: number;
  bestEver: { genome: CppnGenome; fitness: number; genomeId: number; generation: number } | null;
  bestSpeciesId: number | null;
  gensSinceBestFitnessLastChanged: number;
  /** Parallel to genomes. */
  repeats: (Repeat | null)[];
}

export interface PopulationJson extends PopulationState {
  format: typeof POPULATION_FORMAT;
  /** POPULATION_VERSION when written; 1 (no repeats, fewer params) is read too. */
  version: number;
  rng: [number, number, number, number];
  innovations: InnovationDbJson;
}

/** Checks a parsed checkpoint; throws one error listing every problem found. */
export function parsePopulationJson(json: PopulationJson): {
  state: PopulationState; rng: number[]; innovations: InnovationDbJson;
} {
  if (typeof json !== 'object' || json === null) throw new Error('population checkpoint: not an object');
  if (json.format !== POPULATION_FORMAT) throw new Error(`population checkpoint: format is ${JSON.stringify(json.format)}, expected "${POPULATION_FORMAT}"`);
  if (typeof json.version !== 'number' || json.version > POPULATION_VERSION) {
    throw new Error(`population checkpoint: version ${json.version} is newer than this build reads (${POPULATION_VERSION}); update Arachne`);
  }
  // Version 1 had no repeats; parameters saved before a NEW_PARAM_KEYS entry existed get its default.
  if (json.version < 2) json = { ...json, repeats: json.genomes?.map(() => null) ?? [] };
  // The first version-2 checkpoints (runs started while repeats were being built) wrote told repeats
  // without `index`: those genomes are evaluated once more.
  else if (Array.isArray(json.repeats)) {
    json = { ...json, repeats: json.repeats.map((r) => (r?.kind === 'told' && (r as { index?: unknown }).index === undefined ? null : r)) };
  }
  json = { ...json, params: withNewParamDefaults(json.params) as NeatParams };
  const errors: string[] = [];
  const v = validateNeatParams(json.params);
  if (!v.ok) errors.push(...v.errors.map((e) => `params.${e}`));
  const isInt = (x: unknown): boolean => Number.isInteger(x) && (x as number) >= 0;
  for (const k of ['generation', 'nextGenomeId', 'nextSpeciesId', 'gensSinceBestFitnessLastChanged'] as const) {
    if (!isInt(json[k])) errors.push(`${k}: expected a non-negative integer`);
  }
  if (typeof json.compatThreshold !== 'number' || !Number.isFinite(json.compatThreshold)) errors.push('compatThreshold: expected a number');
  const genomes = Array.isArray(json.genomes) ? json.genomes : [];
  if (!Array.isArray(json.genomes) || genomes.length === 0) errors.push('genomes: expected a non-empty array');
  genomes.forEach((g, i) => errors.push(...checkGenome(`genomes[${i}]`, g)));
  if (!Array.isArray(json.ids) || json.ids.length !== genomes.length || !json.ids.every(isInt)) errors.push('ids: expected one integer id per genome');
  const seen = new Set<number>();
  if (!Array.isArray(json.species)) errors.push('species: expected an array');
  else json.species.forEach((sp, k) => {
    if (!isInt(sp?.id) || !isInt(sp.age) || !isInt(sp.gensNoImprovement) || typeof sp.bestFitness !== 'number' || typeof sp.isBest !== 'boolean') {
      errors.push(`species[${k}]: bad fields`);
      return;
    }
    errors.push(...checkGenome(`species[${k}].representative`, sp.representative));
    if (!Array.isArray(sp.members) || sp.members.length === 0) errors.push(`species[${k}].members: expected a non-empty array`);
    else for (const m of sp.members) {
      if (!isInt(m) || m >= genomes.length || seen.has(m)) errors.push(`species[${k}].members: bad or repeated index ${m}`);
      seen.add(m);
    }
  });
  if (seen.size !== genomes.length) errors.push('species: every genome must belong to exactly one species');
  if (json.bestEver !== null) {
    if (typeof json.bestEver?.fitness !== 'number') errors.push('bestEver: expected null or {genome, fitness, genomeId, generation}');
    else errors.push(...checkGenome('bestEver.genome', json.bestEver.genome));
  }
  if (!Array.isArray(json.rng) || json.rng.length !== 4) errors.push('rng: expected four uint32 words');
  if (!Array.isArray(json.repeats) || json.repeats.length !== genomes.length) errors.push('repeats: expected one entry per genome');
  else json.repeats.forEach((r, i) => {
    if (r === null) return;
    const ok = r?.kind === 'sibling' ? isInt(r.index) && r.index < i && json.repeats[r.index] === null
      : r?.kind === 'told' && isInt(r.genomeId) && isInt(r.generation) && isInt(r.index) && isInt(r.times) && r.times > 0
        && typeof r.fitness === 'number' && Number.isFinite(r.fitness) && r.fitness >= 0;
    if (!ok) errors.push(`repeats[${i}]: expected null, {kind: 'told', generation, index, genomeId, fitness, times} or {kind: 'sibling', index < ${i}}`);
  });
  if (errors.length > 0) throw new Error(`population checkpoint is invalid:\n  ${errors.join('\n  ')}`);
  const { format: _f, version: _v, rng, innovations, ...rest } = structuredClone(json);
  const repeats = Object.freeze(rest.repeats.map((r) => (r === null ? null : Object.freeze(r)))) as (Repeat | null)[];
  return { state: { ...rest, genomes: rest.genomes.map(freezeGenome), repeats }, rng, innovations };
}

function checkGenome(where: string, g: unknown): string[] {
  const gg = g as CppnGenome;
  if (typeof g !== 'object' || g === null || !Array.isArray(gg.nodes) || !Array.isArray(gg.connections)) return [`${where}: expected {nodes, connections}`];
  return genomeProblems(gg).map((e) => `${where}: ${e}`);
}

/**
 * The checkpoint with NEAT's records of improvement started afresh: every species' best fitness
 * (0, as a new species') and generations without improvement, and the population's best-ever and
 * its generations since it rose. Genomes, species, ages, the threshold and the rng stay.
 *
 * Why: a recipe stage that changes the scoring (a soft start, a fall factor) can drop every score
 * below the last stage's. With the old records the best species (which keeps its champion and is
 * spared from stagnation) stays the old record holder until a new score beats it, species are
 * ordered by stale bests, and a species that never beats its old best gets no offspring after
 * speciesMaxStagnation generations (the population, after populationStagnationGenerations): the
 * new stage is steered by the last one's scores, and may be searched by a fraction of the
 * population exactly when it has most to learn. Session 8 found this in forked runs
 * (scripts/fork-handover.mts restarts a fork's records); recipes repeated it at every stage.
 */
export function withImprovementRestarted(json: PopulationJson): PopulationJson {
  return {
    ...json,
    species: json.species.map((sp) => ({ ...sp, bestFitness: 0, gensNoImprovement: 0 })),
    bestEver: null,
    gensSinceBestFitnessLastChanged: 0,
  };
}

/**
 * NEAT for CPPNs (MultiNEAT semantics): the public API.
 *
 *   const pop = Population.create(WALKING_PRESET, new Rng(seed));
 *   for (;;) { const genomes = pop.ask(); const stats = pop.tell(genomes.map(evaluate)); }
 *   const saved = JSON.stringify(pop.toJSON()); const again = Population.fromJSON(JSON.parse(saved));
 *
 * On a deterministic task, evaluate only what is new and reuse the scores of repeats (genomes that
 * are the same network as one already scored; see Population's header):
 *   const scores = pop.ask().map((g, i) => (pop.repeats()[i] === null ? evaluate(g) : undefined));
 *   pop.tell(pop.fillRepeats(scores));
 */
export {
  type NeatParams, PARAM_SPECS, DEFAULT_NEAT_PARAMS, DEFAULT_ACTIVATION_PROBS, WALKING_PRESET, STANDING_PRESET,
  makeNeatParams, validateNeatParams, NEW_PARAM_KEYS, withNewParamDefaults, withoutNewParams,
} from './params.js';
export { Population, type Repeat, type GenerationStats } from './population.js';
export { type PopulationJson, POPULATION_FORMAT, POPULATION_VERSION, withImprovementRestarted } from './population-json.js';
export { type Species, type SpeciesReport } from './species.js';
export { InnovationDb, type InnovationDbJson, type InnovationRecord, type SplitMarking } from './innovation.js';
export {
  seedGenome, randomizeWeights, cloneGenome, networkKey, sortGenes, freezeGenome, hasDeadEnds, compatibilityDistance, genomeProblems,
} from './genome-ops.js';
export {
  mutateGenome, mutateAddNeuron, mutateAddLink, mutateRemoveLink, mutateRemoveSimpleNeuron, mutateActivationType,
  mutateWeights, mutateActivationA, mutateActivationB, randomActivation,
} from './mutate.js';
export { crossover, type Parent, type CrossoverOptions } from './crossover.js';

/**
 * Species: grouping by compatibility distance, fitness sharing, offspring allocation.
 *
 * A species is plain data (JSON-safe, so checkpoints hold it as is): a representative genome (the
 * first member of its previous generation, as in MultiNEAT), the indices of its current members
 * in the population's genome list, and the bookkeeping that ageing and stagnation need.
 */
import type { CppnGenome } from '../genome/genome-types.js';
import { compatibilityDistance } from './genome-ops.js';
import type { NeatParams } from './params.js';

export interface Species {
  id: number;
  /** New genomes join the first species whose representative is within the threshold. */
  representative: CppnGenome;
  /** Indices into the current generation; after `tell` sorts them, best first. */
  members: number[];
  /** Generations this species has been evaluated (reset when it loses the "best species" mark). */
  age: number;
  /** Generations since bestFitness last rose. */
  gensNoImprovement: number;
  /** Best raw fitness any member ever had. */
  bestFitness: number;
  /** Holds the best fitness of all species: exempt from the stagnation rule. */
  isBest: boolean;
}

/** What happened to one species in the generation just evaluated (for reports and the UI). */
export interface SpeciesReport {
  id: number;
  size: number;
  age: number;
  gensNoImprovement: number;
  bestFitness: number;
  generationBest: number;
  meanFitness: number;
  offspring: number;
  stagnant: boolean;
  isBest: boolean;
}

/**
 * Stagnating species' fitness multiplier in MultiNEAT (1e-7): here they simply get no offspring.
 * The best species is exempt unless stagnationSparesBest is false.
 */
export function isStagnant(s: Species, p: Readonly<NeatParams>): boolean {
  return s.gensNoImprovement > p.speciesMaxStagnation && (!s.isBest || !p.stagnationSparesBest);
}

/**
 * Put genome `index` into the first species (in list order) whose representative is within
 * `threshold`, or into a new species it represents. Returns the new species' id counter.
 */
export function assignSpecies(
  species: Species[], genome: CppnGenome, index: number, threshold: number, p: Readonly<NeatParams>, nextId: number,
): number {
  for (const s of species) {
    if (compatibilityDistance(genome, s.representative, p) <= threshold) {
      s.members.push(index);
      return nextId;
    }
  }
  species.push({ id: nextId, representative: genome, members: [index], age: 0, gensNoImprovement: 0, bestFitness: 0, isBest: false });
  return nextId + 1;
}

/**
 * Shared fitness of each member (MultiNEAT Species::AdjustFitness): raw fitness (at least 1e-4, so
 * all-zero species still breed), times youngAgeFitnessBoost while age < youngAgeThreshold, times
 * oldAgePenalty once age > oldAgeThreshold, divided by the species size. Stagnant species get 0
 * (unless `stagnation` is false).
 */
export function adjustedFitness(s: Species, fitness: readonly number[], p: Readonly<NeatParams>, stagnation = true): number[] {
  if (stagnation && isStagnant(s, p)) return s.members.map(() => 0);
  let factor = 1 / s.members.length;
  if (s.age < p.youngAgeThreshold) factor *= p.youngAgeFitnessBoost;
  if (s.age > p.oldAgeThreshold) factor *= p.oldAgePenalty;
  return s.members.map((i) => Math.max(fitness[i], 1e-4) * factor);
}

/**
 * Offspring per species in proportion to its summed adjusted fitness, totalling exactly `total`
 * (largest remainder; ties go to the earlier, fitter species). MultiNEAT rounds each species
 * separately and patches the total with clones; exact allocation keeps the population size fixed.
 */
export function allocateOffspring(shares: readonly number[], total: number): number[] {
  const sum = shares.reduce((a, b) => a + b, 0);
  if (!(sum > 0)) throw new RangeError('allocateOffspring: no species has a positive share');
  const exact = shares.map((s) => (s / sum) * total);
  const counts = exact.map(Math.floor);
  let left = total - counts.reduce((a, b) => a + b, 0);
  const order = exact.map((e, k) => ({ k, frac: e - Math.floor(e) }))
    .filter(({ k }) => shares[k] > 0)
    .sort((a, b) => b.frac - a.frac || a.k - b.k);
  for (let r = 0; left > 0; r = (r + 1) % order.length, left--) counts[order[r].k]++;
  return counts;
}

/**
 * MultiNEAT's dynamic compatibility: raise the threshold by the modifier when there are more than
 * maxSpecies species, lower it when fewer than minSpecies, never below minCompatThreshold.
 */
export function nextThreshold(threshold: number, speciesCount: number, generation: number, p: Readonly<NeatParams>): number {
  if (!p.dynamicCompatibility || generation % p.compatThreshChangeIntervalGenerations !== 0) return threshold;
  let t = threshold;
  if (speciesCount > p.maxSpecies) t += p.compatThresholdModifier;
  else if (speciesCount < p.minSpecies) t -= p.compatThresholdModifier;
  return Math.max(t, p.minCompatThreshold);
}

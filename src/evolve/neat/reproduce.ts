/**
 * Breeding within one species (MultiNEAT Species::Reproduce and Species::GetIndividual).
 *
 * Order of a species' offspring: its champion copied unchanged, then round(eliteFraction * size)
 * more elites copied unchanged (neither in a species of championMinSpeciesSize members or fewer,
 * unless it is the best species), then babies. A baby is a crossover of two parents (probability
 * crossoverRate; the father from a random species with probability interspeciesCrossoverRate) or a
 * copy of one; copies are always mutated, crossover babies with probability overallMutationRate,
 * and always when the mating changed nothing: a genome mated with itself, or a baby that is the same
 * network as a parent (NEAT forces a mutation when mom == dad or their compatibility is 0).
 * Parents come from the best survivalRate of the species, by tournament (or roulette). With
 * stagnationChampionClones, a species chosen by the population-stagnation rule breeds copies of its
 * champion instead (championClones).
 */
import type { CppnGenome } from '../genome/genome-types.js';
import type { Rng } from '../../core/rng.js';
import { crossover } from './crossover.js';
import { cloneGenome, hasDeadEnds, networkKey, roulette } from './genome-ops.js';
import type { InnovationDb } from './innovation.js';
import { mutateAddLink, mutateGenome, mutateWeights } from './mutate.js';
import type { NeatParams } from './params.js';
import type { Species } from './species.js';

/** The evaluated generation, as breeding sees it. */
export interface Evaluated {
  genomes: readonly CppnGenome[];
  ids: readonly number[];
  fitness: readonly number[];
  /** Species of the evaluated generation, members sorted best first. */
  species: readonly Species[];
  /** networkKey of each genome (two genomes with the same key are the same network). */
  keys: readonly string[];
}

/** MultiNEAT retries crossover until the baby has links and no dead ends; bounded here. */
const MATING_TRIES = 32;

/** Index (into the generation) of a parent drawn from species `s`. */
export function selectParent(s: Species, fitness: readonly number[], p: Readonly<NeatParams>, rng: Rng): number {
  const m = s.members;
  if (m.length <= 2) return m[rng.int(m.length)];
  if (p.rouletteWheelSelection) {
    const w = m.map((i) => fitness[i]);
    return w.some((x) => x > 0) ? m[roulette(w, rng)] : m[rng.int(m.length)];
  }
  // Only the best survivalRate (at least one more than floor(rate * size)) may breed.
  const pool = Math.min(m.length, Math.floor(p.survivalRate * m.length + 1));
  let chosen = rng.int(pool);
  for (let t = 0; t < p.tournamentSize; t++) {
    const c = rng.int(pool);
    if (fitness[m[c]] > fitness[m[chosen]]) chosen = c;
  }
  return m[chosen];
}

/** `count` offspring of species `s`, in production order. */
export function breedSpecies(
  s: Species, count: number, gen: Evaluated, p: Readonly<NeatParams>, db: InnovationDb, rng: Rng,
): CppnGenome[] {
  const out: CppnGenome[] = [];
  // Copied unchanged: the champion and round(eliteFraction * size) more (none in a small species).
  const copies = s.isBest || s.members.length > p.championMinSpeciesSize
    ? 1 + Math.min(Math.round(p.eliteFraction * s.members.length), s.members.length - 1) : 0;
  for (let k = 0; k < count; k++) {
    let baby: CppnGenome;
    if (k < copies) baby = cloneGenome(gen.genomes[s.members[k]]); // k = 0 is the champion
    else baby = makeBaby(s, gen, p, db, rng);
    // Last resort, as in MultiNEAT: a broken baby is replaced by an unchanged parent.
    if (baby.connections.length === 0 || hasDeadEnds(baby)) baby = cloneGenome(gen.genomes[selectParent(s, gen.fitness, p, rng)]);
    out.push(baby);
  }
  return out;
}

/**
 * NEAT's delta coding (Population::epoch, super_champ_offspring): when the population stagnates,
 * a chosen species' `count` offspring are all copies of its champion, the first unchanged, every
 * other one mutated: its weights with probability 0.8, else a new link (weights again when no link
 * can be added, or when mutateAddLinkProb is 0).
 */
export function championClones(
  s: Species, count: number, gen: Evaluated, p: Readonly<NeatParams>, db: InnovationDb, rng: Rng,
): CppnGenome[] {
  const champion = gen.genomes[s.members[0]];
  const out: CppnGenome[] = [];
  for (let k = 0; k < count; k++) {
    const baby = cloneGenome(champion);
    if (k > 0 && (rng.chance(0.8) || p.mutateAddLinkProb === 0 || !mutateAddLink(baby, p, db, rng))) mutateWeights(baby, p, rng);
    out.push(baby);
  }
  return out;
}

function makeBaby(s: Species, gen: Evaluated, p: Readonly<NeatParams>, db: InnovationDb, rng: Rng): CppnGenome {
  const { genomes, ids, fitness, keys } = gen;
  let baby: CppnGenome = cloneGenome(genomes[s.members[0]]);
  let mated = false;
  let unchanged = false; // the mating reproduced a parent's network
  if (s.members.length === 1) {
    baby = cloneGenome(genomes[selectParent(s, fitness, p, rng)]);
  } else {
    for (let t = 0; t < MATING_TRIES; t++) {
      const mum = selectParent(s, fitness, p, rng);
      mated = rng.chance(p.crossoverRate);
      if (!mated) {
        baby = cloneGenome(genomes[mum]);
      } else {
        let dad: number;
        const interspecies = rng.chance(p.interspeciesCrossoverRate) && gen.species.length > 1;
        if (interspecies) {
          dad = selectParent(gen.species[rng.int(gen.species.length)], fitness, p, rng);
        } else {
          dad = selectParent(s, fitness, p, rng);
          for (let tries = 0; tries < 32 && ids[dad] === ids[mum]; tries++) dad = selectParent(s, fitness, p, rng);
        }
        const average = !rng.chance(p.multipointCrossoverRate);
        if (ids[dad] === ids[mum]) {
          baby = cloneGenome(genomes[mum]);
          unchanged = true;
        } else {
          baby = crossover({ genome: genomes[mum], fitness: fitness[mum] }, { genome: genomes[dad], fitness: fitness[dad] },
            { average, interspecies, disableInheritanceProb: p.disableInheritanceProb }, rng);
          const k = networkKey(baby);
          unchanged = k === keys[mum] || k === keys[dad];
        }
      }
      if (baby.connections.length > 0 && !hasDeadEnds(baby)) break;
    }
  }
  if (!mated || unchanged || rng.chance(p.overallMutationRate)) mutateGenome(baby, p, db, rng);
  return baby;
}

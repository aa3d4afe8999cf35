/**
 * The NEAT population, ask/tell style (evosax): `ask()` gives the current generation's CPPNs,
 * `tell(fitness)` (maximised, finite, >= 0) scores them and breeds the next generation.
 *
 * tell() reads like MultiNEAT's Population::Epoch: sort each species, update ages and stagnation,
 * mark the best species, share fitness, allocate offspring, adapt the compatibility threshold,
 * breed every species, speciate the babies against last generation's representatives, drop empty
 * species, pick new representatives, flush the innovation database.
 *
 * Repeats. A generation holds genomes that are the same network (genome-ops networkKey: what
 * CompiledCppn computes, to the bit) as genomes already scored: each species' champion (and elites)
 * copied unchanged, a broken baby replaced by its parent, a crossover that only moved disabled genes.
 * On a deterministic task their scores can be reused instead of evaluated again:
 *
 *   const scores = pop.ask().map((g, i) => (pop.repeats()[i] === null ? evaluate(g) : undefined));
 *   pop.tell(pop.fillRepeats(scores));
 *
 * repeats()[i] is null (evaluate it), { kind: 'told', generation, index, genomeId, fitness, times }
 * (the same network as genome `index`, id `genomeId`, of the generation just told, `generation`, which
 * was told `fitness`; `times`: in how many consecutive generations this network has been told), or
 * { kind: 'sibling', index } (the same network as the earlier genome `index` of this generation,
 * which is not a repeat). With noisy
 * (robust) scoring, evaluate every genome instead, each with its own draw, and tell those scores;
 * repeats() then says which are copies, e.g. to average a told copy's new draw with `fitness`.
 * Repeats are part of the checkpoint, so a resumed run reports the same ones.
 *
 * Everything random comes from one Rng owned by the population, so a run is fixed by its seed, and
 * toJSON() captures the whole state (rng words included): a run resumed from a checkpoint continues
 * exactly as if it had never stopped.
 */
import type { CppnGenome } from '../genome/genome-types.js';
import { Rng } from '../../core/rng.js';
import { cloneGenome, freezeGenome, networkKey, genomeProblems, randomizeWeights, seedGenome } from './genome-ops.js';
import { InnovationDb } from './innovation.js';
import { mutateGenome } from './mutate.js';
import { type NeatParams, validateNeatParams, withNewParamDefaults } from './params.js';
import { breedSpecies, championClones } from './reproduce.js';
import { type Species, type SpeciesReport, adjustedFitness, allocateOffspring, assignSpecies, isStagnant, nextThreshold } from './species.js';
import { POPULATION_FORMAT, POPULATION_VERSION, type PopulationJson, type PopulationState, type Repeat, parsePopulationJson } from './population-json.js';

export type { Repeat } from './population-json.js';

export interface GenerationStats {
  /** The generation just evaluated (0 = the initial population). */
  generation: number;
  bestFitness: number;
  meanFitness: number;
  /** Index (in ask() order) and genome id of this generation's best. */
  bestIndex: number;
  bestGenomeId: number;
  bestEverFitness: number;
  /** Species of the evaluated generation, fittest first. */
  species: SpeciesReport[];
  speciesCount: number;
  /** Threshold used to speciate the new generation. */
  compatThreshold: number;
  /** Species of the newly bred generation. */
  nextSpeciesCount: number;
  meanNodes: number;
  meanConnections: number;
  /** The population-stagnation rule fired: only the best populationStagnationSpecies species bred. */
  populationStagnation: boolean;
  /** Genomes of the newly bred generation that are repeats (repeats() not null). */
  nextRepeats: number;
}

export class Population {
  private constructor(private readonly s: PopulationState, private readonly rng: Rng, private readonly db: InnovationDb) {}

  /**
   * The initial population: seed clones with weights uniform in +-initialWeightRange (0: +-maxWeight),
   * each mutated once (if mutateInitialPopulation).
   * Given `from` (a trained genome, e.g. to start a lead-in task from a champion), the population is
   * that genome once unchanged plus mutated copies of it, keeping its weights.
   */
  static create(params: Readonly<NeatParams>, rng: Rng, from?: CppnGenome): Population {
    const v = validateNeatParams(params);
    if (!v.ok) throw new RangeError(`invalid NEAT parameters:\n  ${v.errors.join('\n  ')}`);
    if (from) {
      const problems = genomeProblems(from);
      if (problems.length) throw new RangeError(`initial genome is not valid: ${problems.join('; ')}`);
    }
    const p = withNewParamDefaults(structuredClone(params)) as NeatParams;
    const seed = from ? cloneGenome(from) : seedGenome(p);
    const db = InnovationDb.forSeed(seed);
    const genomes: CppnGenome[] = [];
    for (let i = 0; i < p.populationSize; i++) {
      const g = cloneGenome(seed);
      if (!from) randomizeWeights(g, p.initialWeightRange || p.maxWeight, rng);
      if ((from && i > 0) || (!from && p.mutateInitialPopulation)) mutateGenome(g, p, db, rng);
      genomes.push(g);
    }
    db.flush(); // the initial population is one innovation period of its own
    const state: PopulationState = {
      params: p, compatThreshold: p.compatThreshold, generation: 0,
      genomes: [], ids: [], species: [], nextGenomeId: 0, nextSpeciesId: 1,
      bestEver: null, bestSpeciesId: null, gensSinceBestFitnessLastChanged: 0, repeats: [],
    };
    const pop = new Population(state, rng, db);
    pop.install(genomes, [], new Map());
    return pop;
  }

  static fromJSON(json: PopulationJson): Population {
    const { state, rng, innovations } = parsePopulationJson(json);
    return new Population(state, Rng.fromState(rng), InnovationDb.fromJSON(innovations));
  }

  toJSON(): PopulationJson {
    return structuredClone({
      format: POPULATION_FORMAT, version: POPULATION_VERSION, ...this.s,
      rng: this.rng.state(), innovations: this.db.toJSON(),
    });
  }

  /** Index of the generation that ask() returns (0 = initial). */
  get generation(): number { return this.s.generation; }

  /** The current generation's CPPNs; the index is the genome index tell() expects. Frozen. */
  ask(): readonly CppnGenome[] { return this.s.genomes; }

  /**
   * Parallel to ask(): null for a genome that must be evaluated, else the network it repeats
   * (see the header). Frozen.
   */
  repeats(): readonly (Repeat | null)[] { return this.s.repeats; }

  /** Indices of ask() that are not repeats: the genomes a deterministic task has to evaluate. */
  toEvaluate(): number[] {
    const out: number[] = [];
    this.s.repeats.forEach((r, i) => { if (r === null) out.push(i); });
    return out;
  }

  /**
   * The full fitness list for tell() on a deterministic task, from the scores of the genomes that
   * are not repeats (`scores[i]` for every i in toEvaluate(); entries of repeats are ignored and may
   * be undefined): a told copy gets the fitness it was told, a sibling its original's score.
   */
  fillRepeats(scores: readonly (number | null | undefined)[]): number[] {
    const n = this.s.genomes.length;
    if (scores.length !== n) throw new RangeError(`fillRepeats: expected ${n} entries, got ${scores.length}`);
    const out: number[] = new Array<number>(n);
    this.s.repeats.forEach((r, i) => {
      if (r === null) {
        const v = scores[i];
        if (typeof v !== 'number') throw new RangeError(`fillRepeats: genome ${i} is not a repeat and has no score`);
        out[i] = v;
      } else out[i] = r.kind === 'told' ? r.fitness : out[r.index];
    });
    return out;
  }

  /** Score the current generation (one finite fitness >= 0 per genome, maximised) and breed the next. */
  tell(fitness: readonly number[]): GenerationStats {
    const s = this.s;
    const p = s.params;
    if (fitness.length !== s.genomes.length) throw new RangeError(`tell: expected ${s.genomes.length} fitness values, got ${fitness.length}`);
    fitness.forEach((f, i) => {
      if (typeof f !== 'number' || !Number.isFinite(f) || f < 0) throw new RangeError(`tell: fitness[${i}] = ${f}; must be finite and >= 0`);
    });
    const f = [...fitness];
    const gen = s.generation;
    // Rank members and species; update ages and stagnation counters.
    for (const sp of s.species) {
      sp.members.sort((a, b) => f[b] - f[a] || a - b);
      sp.age++;
      const best = f[sp.members[0]];
      if (best > sp.bestFitness) { sp.bestFitness = best; sp.gensNoImprovement = 0; } else sp.gensNoImprovement++;
    }
    s.species.sort((a, b) => b.bestFitness - a.bestFitness);
    this.markBestSpecies();
    const bestIndex = f.reduce((bi, x, i) => (x > f[bi] ? i : bi), 0);
    const prevBest = s.bestEver?.fitness ?? -Infinity;
    s.gensSinceBestFitnessLastChanged++;
    if (f[bestIndex] > prevBest) {
      if (!s.bestEver || f[bestIndex] - prevBest >= p.stagnationDelta) s.gensSinceBestFitnessLastChanged = 0;
      s.bestEver = { genome: cloneGenome(s.genomes[bestIndex]), fitness: f[bestIndex], genomeId: s.ids[bestIndex], generation: gen };
    }
    // Fitness sharing and offspring allocation; when the whole population stagnates, the best few species only.
    const killed = this.competitiveCoevolutionVictim(gen);
    const stagnation = p.populationStagnationGenerations > 0 && s.gensSinceBestFitnessLastChanged >= p.populationStagnationGenerations;
    let offspring: number[];
    if (stagnation) {
      offspring = this.stagnationOffspring(f);
      s.gensSinceBestFitnessLastChanged = 0;
    } else {
      const share = (stagnant: boolean) => s.species.map((sp) => (sp.id === killed ? 0 : adjustedFitness(sp, f, p, stagnant).reduce((a, b) => a + b, 0)));
      let shares = share(true);
      // Only when the best species may stagnate too can every species be stagnant: then, as NEAT's
      // penalty (all fitness x 0.01) would, shares stay in proportion.
      if (!p.stagnationSparesBest && !shares.some((x) => x > 0)) shares = share(false);
      offspring = allocateOffspring(shares, p.populationSize);
    }
    const reports: SpeciesReport[] = s.species.map((sp, k) => ({
      id: sp.id, size: sp.members.length, age: sp.age, gensNoImprovement: sp.gensNoImprovement, bestFitness: sp.bestFitness,
      generationBest: f[sp.members[0]], meanFitness: sp.members.reduce((a, i) => a + f[i], 0) / sp.members.length,
      offspring: offspring[k], stagnant: isStagnant(sp, p) || sp.id === killed, isBest: sp.isBest,
    }));
    const speciesCount = s.species.length;
    s.compatThreshold = nextThreshold(s.compatThreshold, speciesCount, gen, p);
    // What a later copy of each network will repeat, keyed by network (the first genome with it wins).
    const keys = s.genomes.map(networkKey);
    const told = new Map<string, Repeat>();
    keys.forEach((k, i) => {
      if (told.has(k)) return;
      const r = s.repeats[i];
      const prev = r?.kind === 'told' ? r : null;
      told.set(k, { kind: 'told', generation: gen, index: i, genomeId: s.ids[i], fitness: f[i], times: (prev?.times ?? 0) + 1 });
    });
    // Breed every species, then speciate the babies against the old representatives.
    const evaluated = { genomes: s.genomes, ids: s.ids, fitness: f, species: s.species, keys };
    const babies: CppnGenome[] = [];
    const breed = stagnation && p.stagnationChampionClones ? championClones : breedSpecies;
    s.species.forEach((sp, k) => { if (offspring[k] > 0) babies.push(...breed(sp, offspring[k], evaluated, p, this.db, this.rng)); });
    // NEAT compares a baby with each species' champion just evaluated, oldest species first.
    const carried = p.speciateByChampion
      ? s.species.map((sp) => ({ ...sp, representative: s.genomes[sp.members[0]], members: [] })).sort((a, b) => a.id - b.id)
      : s.species.map((sp) => ({ ...sp, members: [] }));
    const stats: GenerationStats = {
      generation: gen, bestFitness: f[bestIndex], meanFitness: f.reduce((a, b) => a + b, 0) / f.length,
      bestIndex, bestGenomeId: s.ids[bestIndex], bestEverFitness: s.bestEver!.fitness,
      species: reports, speciesCount, compatThreshold: s.compatThreshold, nextSpeciesCount: 0,
      meanNodes: mean(s.genomes.map((g) => g.nodes.length)), meanConnections: mean(s.genomes.map((g) => g.connections.length)),
      populationStagnation: stagnation, nextRepeats: 0,
    };
    this.install(babies, carried, told);
    s.generation++;
    if (!p.innovationsForever) this.db.flush();
    stats.nextSpeciesCount = s.species.length;
    stats.nextRepeats = s.repeats.filter((r) => r !== null).length;
    return stats;
  }

  /**
   * Offspring when the population stagnates (NEAT's rule): the populationStagnationSpecies species
   * with the best genomes of this generation get equal shares (the remainder to the better ones),
   * every other species none; the chosen species' stagnation counters restart.
   */
  private stagnationOffspring(f: readonly number[]): number[] {
    const s = this.s;
    const total = s.params.populationSize;
    const order = s.species.map((_, k) => k).sort((a, b) => f[s.species[b].members[0]] - f[s.species[a].members[0]] || a - b);
    const top = order.slice(0, Math.min(s.params.populationStagnationSpecies, order.length));
    const offspring = s.species.map(() => 0);
    top.forEach((k, r) => {
      offspring[k] = Math.floor(total / top.length) + (r < total % top.length ? 1 : 0);
      s.species[k].gensNoImprovement = 0;
    });
    return offspring;
  }

  /**
   * Make `genomes` the current generation, speciated into `species` (old representatives kept);
   * `told` maps the networks just told to what a genome with one of them repeats.
   */
  private install(genomes: CppnGenome[], species: Species[], told: ReadonlyMap<string, Repeat>): void {
    const s = this.s;
    s.genomes = genomes.map(freezeGenome);
    s.ids = genomes.map(() => s.nextGenomeId++);
    const first = new Map<string, number>();
    s.repeats = s.genomes.map((g, i) => {
      const k = networkKey(g);
      const t = told.get(k);
      if (t) return Object.freeze({ ...t });
      const j = first.get(k);
      if (j !== undefined) return Object.freeze({ kind: 'sibling' as const, index: j });
      first.set(k, i);
      return null;
    });
    Object.freeze(s.repeats);
    for (let i = 0; i < genomes.length; i++) {
      s.nextSpeciesId = assignSpecies(species, s.genomes[i], i, s.compatThreshold, s.params, s.nextSpeciesId);
    }
    s.species = species.filter((sp) => sp.members.length > 0);
    for (const sp of s.species) sp.representative = s.genomes[sp.members[0]];
  }

  /**
   * Mark the species with the highest best fitness (MultiNEAT UpdateSpecies). If the mark moves,
   * the previous holder's age is reset, so it is not killed off the moment it loses the mark.
   */
  private markBestSpecies(): void {
    const s = this.s;
    const top = s.species[0]; // sorted by bestFitness, stable
    if (s.bestSpeciesId !== null && s.bestSpeciesId !== top.id) {
      const old = s.species.find((sp) => sp.id === s.bestSpeciesId);
      if (old) old.age = 0;
    }
    for (const sp of s.species) sp.isBest = sp === top;
    s.bestSpeciesId = top.id;
  }

  /** With detectCompetitiveCoevolutionStagnation: every killWorstSpeciesEach generations, the worst old species. */
  private competitiveCoevolutionVictim(gen: number): number | null {
    const p = this.s.params;
    if (!p.detectCompetitiveCoevolutionStagnation || gen === 0 || gen % p.killWorstSpeciesEach !== 0) return null;
    const old = this.s.species.filter((sp) => sp.age > p.killWorstAge && !sp.isBest);
    return old.length > 0 ? old[old.length - 1].id : null;
  }
}

function mean(xs: number[]): number {
  return xs.reduce((a, b) => a + b, 0) / xs.length;
}

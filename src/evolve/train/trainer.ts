/**
 * The training loop, platform-agnostic (the CLI and the page both drive it):
 * ask the population for a generation, evaluate it with whatever Evaluator is
 * given, tell the fitness back, keep the statistics and the champion. The whole
 * state serialises to one JSON checkpoint after every generation; resuming from
 * it continues exactly as if the run had never stopped.
 *
 * No clocks here: timing (evaluations per second) is measured by the caller.
 *
 * With `lead` (a genome file and a seconds range), every evaluation starts
 * after a lead-in by that controller (lead.ts): its length drawn from the
 * evaluation seed, so it is part of the request and the checkpoint, and the
 * champion records the one its fitness was measured with.
 */
import { MAX_SOFT_START } from '../hyperneat/soft-start.js';
import { checkedRestOffset } from '../hyperneat/rest-offset.js';
import { Rng, deriveSeed } from '../../core/rng.js';
import { TRAINING_SIM_PARAMS, type SimParams } from '../../sim/params.js';
import { Population, type PopulationJson, type NeatParams, makeNeatParams } from '../neat/index.js';
import type { CppnGenome } from '../genome/genome-types.js';
import type { Evaluator } from './evaluator.js';
import { failedResult, type EvalRequest, type EvalResult } from './eval-context.js';
import type { SubstrateSettings } from '../hyperneat/substrate.js';
import { controllerKind, oscillatorForTask, type IoScheme } from '../episode/controller-kinds.js';
import { baseTask, type TaskName } from '../episode/tasks.js';
import { checkedLead, leadIndexFor, leadRequest, type LeadConfig } from './lead-config.js';
import { checkedHandoff, handoffRequest, type HandoffConfig } from './handoff-config.js';
import { drawScore, medianDraw, race, raceEpisodes, robustProblems, usableFitness, type RobustScoring } from './robust.js';
import type { Kicks } from '../episode/episode.js';

export const CHECKPOINT_FORMAT = 'arachne-training-checkpoint';
export const CHECKPOINT_VERSION = 1;

export interface TrainConfig {
  task: TaskName;
  seed: number;
  generations: number;
  /** Control-phase seconds per evaluation (the paper: 10). */
  seconds: number;
  /** End an evaluation once the spider stalls for this many whole seconds (episode.ts); absent: never. */
  stallSeconds?: number;
  neat: NeatParams;
  sim: Partial<SimParams>;
  substrate: SubstrateSettings;
  /** A lead-in before every evaluation; absent: the candidate starts from the prepared pose. */
  lead?: LeadConfig;
  /** A follower after every evaluation that scores the handover (episode/handoff.ts); absent: none. */
  handoff?: HandoffConfig;
  /** Score each genome over several draws (robust.ts); absent: one draw per genome. */
  robust?: RobustScoring;
  /** Disturbances in every evaluation (episode.ts); absent: none. */
  kicks?: Kicks;
  /** The controllers' IO scheme (controller.ts); absent: 'paper', the original's. */
  io?: IoScheme;
  /** Start the population from this genome (it, plus mutated copies) instead of the NEAT seed. */
  initialGenome?: CppnGenome;
  /**
   * Evaluate (and write champions as) the genomes' mirror images (hyperneat/mirror.ts), e.g. to
   * go on from a left turner's population as right turners; absent: false.
   */
  mirror?: boolean;
  /** The controllers' soft start in seconds (hyperneat/soft-start.ts), written into champion files; absent: none. */
  softStart?: number;
  /** The controllers' joint outputs are offsets from the rest pose, scaled by this (hyperneat/rest-offset.ts), written into champion files; absent: absolute. */
  restOffset?: number;
}

/** Deterministic per-generation statistics (no timing: the caller adds that). */
export interface GenerationRecord {
  generation: number;
  best: number;
  mean: number;
  species: number;
  compatThreshold: number;
  bestIndex: number;
  bestTerms: Record<string, number>;
  bestEver: number;
  failures: number;
  meanNodes: number;
  meanConnections: number;
}

export interface Champion {
  genome: CppnGenome;
  fitness: number;
  terms: Record<string, number>;
  generation: number;
  /** The seed its recorded fitness was measured with: replaying with it reproduces the fitness. */
  seed: number;
  index: number;
  /** Lead-in seconds of that evaluation (runs with a lead). */
  leadSeconds?: number;
  /** Which lead of a handover pool drove that evaluation (0: lead.file; k: lead.others[k - 1]). */
  leadIndex?: number;
  /**
   * With robust scoring `fitness` is the aggregate over the draws; this is the fitness of the
   * median draw (the one `seed` reproduces), which a genome file records.
   */
  drawFitness?: number;
}

export interface TrainerCheckpoint {
  format: typeof CHECKPOINT_FORMAT;
  version: typeof CHECKPOINT_VERSION;
  config: TrainConfig;
  population: PopulationJson;
  records: GenerationRecord[];
  champion: Champion | null;
}

/** The task's defaults: the original's NEAT preset and substrate, population 150, 10 s episodes. */
export function defaultTrainConfig(task: TaskName, overrides: Partial<Omit<TrainConfig, 'task'>> & { populationSize?: number } = {}): TrainConfig {
  const kind = controllerKind(task);
  const preset = kind.neat;
  const { populationSize, ...rest } = overrides;
  const sizeOverrides: Partial<NeatParams> = {};
  if (populationSize !== undefined) {
    sizeOverrides.populationSize = populationSize;
    // The species band (10-15 of 150) scales with smaller populations, so tiny test runs stay valid.
    if (populationSize < preset.populationSize) {
      const scale = populationSize / preset.populationSize;
      sizeOverrides.minSpecies = Math.max(1, Math.round(preset.minSpecies * scale));
      sizeOverrides.maxSpecies = Math.max(sizeOverrides.minSpecies + 1, Math.round(preset.maxSpecies * scale));
    }
  }
  const neat = makeNeatParams({ ...sizeOverrides, ...(rest.neat ?? {}) }, preset);
  return {
    task,
    seed: rest.seed ?? 1,
    generations: rest.generations ?? 300,
    seconds: rest.seconds ?? 10,
    neat,
    sim: { ...TRAINING_SIM_PARAMS, ...(rest.sim ?? {}) },
    substrate: rest.substrate ?? kind.substrate(),
    ...(rest.stallSeconds ? { stallSeconds: checkedStallSeconds(task, rest.stallSeconds, rest.seconds ?? 10) } : {}),
    ...(rest.lead ? { lead: checkedLead(rest.lead) } : {}),
    ...(rest.handoff ? { handoff: checkedHandoff(rest.handoff, rest.seconds ?? 10) } : {}),
    ...(rest.robust ? { robust: checkedRobust(rest.robust) } : {}),
    ...(rest.kicks ? { kicks: rest.kicks } : {}),
    ...(rest.io ? { io: rest.io } : {}),
    ...(rest.softStart ? { softStart: checkedSoftStart(rest.softStart) } : {}),
    ...(rest.restOffset ? { restOffset: checkedRestOffset(rest.restOffset) } : {}),
    ...(rest.initialGenome ? { initialGenome: rest.initialGenome } : {}),
  };
}

export function checkedSoftStart(s: number): number {
  if (!(Number.isFinite(s) && s >= 0 && s <= MAX_SOFT_START)) throw new Error(`soft start must be in [0, ${MAX_SOFT_START}] s (got ${s})`);
  return s;
}

export function checkedRobust(r: RobustScoring): RobustScoring {
  const problems = robustProblems(r);
  if (problems.length) throw new Error(problems.join('; '));
  return { draws: r.draws, aggregate: r.aggregate, racing: r.racing, keep: r.keep, ...(r.fallFactor !== undefined ? { fallFactor: r.fallFactor } : {}) };
}

/** A stall stop is for walking (a stander or a turner on the spot stands still by design), whole seconds, shorter than the episode. */
export function checkedStallSeconds(task: TaskName, s: number, episodeSeconds: number): number {
  if (baseTask(task) !== 'walk') throw new Error(`stall stop is for the walking tasks, not ${task} (standing or turning on the spot is not a stall)`);
  if (!(Number.isInteger(s) && s >= 1 && s < episodeSeconds)) throw new Error(`stall stop must be whole seconds in [1, ${episodeSeconds}) (got ${s})`);
  return s;
}

/** How a run's genomes run: its task, substrate, IO scheme, mirror, soft start and rest offset (what every request and champion file of the run says). */
export function runController(c: TrainConfig): Pick<EvalRequest, 'task' | 'substrate' | 'oscillator' | 'mirror' | 'softStart' | 'restOffset'> {
  return {
    task: c.task, substrate: c.substrate, oscillator: oscillatorForTask(c.task, c.io),
    ...(c.mirror ? { mirror: true } : {}), ...(c.softStart ? { softStart: c.softStart } : {}),
    ...(c.restOffset ? { restOffset: c.restOffset } : {}),
  };
}

export class Trainer {
  private constructor(
    readonly config: TrainConfig,
    private readonly population: Population,
    readonly records: GenerationRecord[],
    private championValue: Champion | null,
  ) {}

  static create(config: TrainConfig): Trainer {
    const rng = new Rng(deriveSeed(config.seed, 0x4e454154)); // 'NEAT'
    return new Trainer(config, Population.create(config.neat, rng, config.initialGenome), [], null);
  }

  static fromCheckpoint(json: TrainerCheckpoint): Trainer {
    if (!json || json.format !== CHECKPOINT_FORMAT) throw new Error('not an Arachne training checkpoint');
    if (json.version > CHECKPOINT_VERSION) throw new Error(`checkpoint version ${json.version} is newer than this Arachne supports (${CHECKPOINT_VERSION})`);
    let config = json.config.lead ? { ...json.config, lead: checkedLead(json.config.lead) } : json.config;
    if (config.handoff) config = { ...config, handoff: checkedHandoff(config.handoff, config.seconds) };
    if (config.stallSeconds !== undefined) checkedStallSeconds(config.task, config.stallSeconds, config.seconds);
    if (config.robust) checkedRobust(config.robust);
    return new Trainer(config, Population.fromJSON(json.population), [...json.records], json.champion);
  }

  /** Index of the generation the next runGeneration() evaluates. */
  get generation(): number { return this.population.generation; }
  get done(): boolean { return this.generation >= this.config.generations; }
  get champion(): Champion | null { return this.championValue; }
  /** The genomes of the generation the next runGeneration() evaluates (bred, not yet scored). */
  get nextGenomes(): readonly CppnGenome[] { return this.population.ask(); }

  /** This generation's evaluation requests (one draw each); seeds derive from (run seed, generation, index). */
  requests(): EvalRequest[] {
    return this.population.ask().map((genome, index) => this.request(genome, index, null));
  }

  /** Genome `index`'s request; with robust scoring, its draw `draw` (seed from run seed, generation, index, draw). */
  private request(genome: CppnGenome, index: number, draw: number | null): EvalRequest {
    const c = this.config;
    const seed = draw === null ? deriveSeed(c.seed, this.generation, index) : deriveSeed(c.seed, this.generation, index, draw);
    return {
      index, genome, ...runController(c), sim: c.sim, seconds: c.seconds, seed,
      ...(c.stallSeconds ? { stallSeconds: c.stallSeconds } : {}),
      ...(c.kicks ? { kicks: c.kicks } : {}),
      ...(c.lead ? { lead: leadRequest(c.lead, seed) } : {}),
      ...(c.handoff ? { handoff: handoffRequest(c.handoff, seed) } : {}),
    };
  }

  async runGeneration(evaluator: Evaluator, onResult?: (r: EvalResult, done: number, total: number) => void): Promise<GenerationRecord> {
    if (this.config.robust) return this.runRobustGeneration(evaluator, this.config.robust, onResult);
    const requests = this.requests();
    // A genome whose network repeats one already scored (population.repeats()) reuses that result when
    // an episode cannot depend on its seed: then the result is the same to the bit, and skipping it is
    // exact. With start noise, kicks or a lead-in the seed matters, and a repeat gets its own draw.
    const reuse = this.episodesIgnoreSeed() ? this.reusable(requests.length) : new Array<EvalResult | null>(requests.length).fill(null);
    const todoAt = requests.flatMap((_, i) => (reuse[i] === null ? [i] : []));
    const todo = todoAt.map((i) => requests[i]);
    // Results come back in request order (a pool renumbers their index by position).
    const got = await evaluator.evaluate(todo, (r, done) => onResult?.(r, done, todo.length));
    const byIndex = new Map(got.map((r, k) => [todoAt[k], r]));
    const results = requests.map((req, i) => {
      const own = byIndex.get(i);
      if (own) return { ...own, index: req.index };
      const sib = this.population.repeats()[i];
      const from = sib?.kind === 'sibling' ? byIndex.get(sib.index) ?? null : reuse[i];
      if (!from) throw new Error(`genome ${i}: no result to reuse`);
      return { ...from, index: req.index };
    });
    this.lastResults = { generation: this.generation, results };
    return this.tell(requests, results);
  }

  /** The previous generation's results, for repeats' reuse (not checkpointed: after a resume repeats are evaluated, to the same bits). */
  private lastResults: { generation: number; results: EvalResult[] } | null = null;

  private episodesIgnoreSeed(): boolean {
    const c = this.config;
    return !c.robust && !c.kicks && !c.lead && !c.handoff && !((c.sim.restNoise ?? 0) > 0);
  }

  /** Per genome: a result to reuse ('told' repeats of the generation before, when at hand), a placeholder for siblings, or null. */
  private reusable(n: number): (EvalResult | null)[] {
    const reps = this.population.repeats();
    const last = this.lastResults;
    const SIBLING = failedResult(-1, 'sibling: filled after the evaluation');
    return Array.from({ length: n }, (_, i) => {
      const r = reps[i];
      if (!r) return null;
      if (r.kind === 'sibling') return SIBLING;
      return last && last.generation === r.generation ? last.results[r.index] ?? null : null;
    });
  }

  /** Scores every genome over its draws (robust.ts: racing, aggregate), then breeds the next generation. */
  private async runRobustGeneration(evaluator: Evaluator, robust: RobustScoring, onResult?: (r: EvalResult, done: number, total: number) => void): Promise<GenerationRecord> {
    const genomes = this.population.ask();
    const runs = new Map<number, { req: EvalRequest; res: EvalResult }>();
    const key = (i: number, k: number): number => i * 64 + k;
    let done = 0;
    // Progress counts episodes; the total is what racing at most needs, so it only ever finishes early.
    const total = raceEpisodes(genomes.length, robust);
    const outcome = await race(genomes.length, robust, async (pairs) => {
      const reqs = pairs.map(([i, k], n) => ({ ...this.request(genomes[i], i, k), index: n }));
      const res = await evaluator.evaluate(reqs, (r) => onResult?.(r, ++done, Math.max(total, done)));
      pairs.forEach(([i, k], n) => runs.set(key(i, k), { req: reqs[n], res: res[n] }));
      return res.map((r) => drawScore(r.fitness, r.fell, robust));
    });
    const gen = this.generation;
    const stats = this.population.tell(outcome.scores);
    const b = stats.bestIndex;
    const med = runs.get(key(b, medianDraw(outcome.fitness[b])))!;
    const score = outcome.scores[b];
    const terms = { ...med.res.terms, robust: score, draws: outcome.fitness[b].length };
    if (!this.championValue || score > this.championValue.fitness) {
      this.championValue = {
        genome: genomes[b], fitness: score, terms, generation: gen, seed: med.req.seed, index: b, drawFitness: med.res.fitness,
        ...(med.req.lead && this.config.lead ? { leadSeconds: med.req.lead.seconds, leadIndex: leadIndexFor(this.config.lead, med.req.seed) } : {}),
      };
    }
    const all = [...runs.values()];
    return this.record(gen, stats, terms, all.filter((r) => r.res.error !== undefined).length);
  }

  /** Scores a generation evaluated elsewhere (results in request order) and breeds the next. */
  tell(requests: readonly EvalRequest[], results: readonly EvalResult[]): GenerationRecord {
    if (results.length !== requests.length) throw new Error(`expected ${requests.length} results, got ${results.length}`);
    const fitness = results.map((r, i) => {
      if (r.index !== i) throw new Error(`result ${i} belongs to genome ${r.index}`);
      return usableFitness(r.fitness);
    });
    const gen = this.generation;
    const stats = this.population.tell(fitness);
    const best = results[stats.bestIndex];
    if (!this.championValue || best.fitness > this.championValue.fitness) {
      this.championValue = {
        genome: requests[stats.bestIndex].genome, fitness: best.fitness, terms: best.terms,
        generation: gen, seed: requests[stats.bestIndex].seed, index: stats.bestIndex,
        ...(requests[stats.bestIndex].lead && this.config.lead ? { leadSeconds: requests[stats.bestIndex].lead!.seconds, leadIndex: leadIndexFor(this.config.lead, requests[stats.bestIndex].seed) } : {}),
      };
    }
    return this.record(gen, stats, best.terms, results.filter((r) => r.error !== undefined).length);
  }

  private record(gen: number, stats: ReturnType<Population['tell']>, bestTerms: Record<string, number>, failures: number): GenerationRecord {
    const record: GenerationRecord = {
      generation: gen,
      best: stats.bestFitness,
      mean: stats.meanFitness,
      species: stats.speciesCount,
      compatThreshold: stats.compatThreshold,
      bestIndex: stats.bestIndex,
      bestTerms,
      bestEver: this.championValue?.fitness ?? stats.bestFitness,
      failures,
      meanNodes: stats.meanNodes,
      meanConnections: stats.meanConnections,
    };
    this.records.push(record);
    return record;
  }

  toCheckpoint(): TrainerCheckpoint {
    return {
      format: CHECKPOINT_FORMAT,
      version: CHECKPOINT_VERSION,
      config: this.config,
      population: this.population.toJSON(),
      records: this.records,
      champion: this.championValue,
    };
  }
}

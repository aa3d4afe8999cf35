/**
 * The pure evaluation function every evaluator runs (serial, Node worker,
 * browser worker): request in, result out. A request carries everything the
 * result depends on, including its seed, so the result never depends on which
 * worker ran it or in what order.
 *
 * With `lead`, another controller drives first (lead.ts, episode.ts); its
 * decoded network is cached per context, since a generation shares one lead.
 *
 * Decoded candidates are cached too (PhenomeCache): with robust scoring every draw of a genome is
 * its own request, and a worker that gets a genome again reuses its phenome instead of decoding
 * the CPPN anew. That is exact: a phenome's tick is a function of its inputs alone (the substrate
 * network flushes every activation first and overwrites every buffer it reads; the rhythm is
 * fixed at decode), so an episode cannot tell a reused phenome from a fresh one.
 */
import type { AmmoModule } from '../../sim/ammo-types.js';
import type { Oscillator } from '../../sim/sensors.js';
import type { SimParams } from '../../sim/params.js';
import { SpiderWorld } from '../../sim/world.js';
import type { CppnGenome } from '../genome/genome-types.js';
import type { SubstrateSettings } from '../hyperneat/substrate.js';
import { EpisodeRunner, type EpisodeOptions, type Kicks, type LeadIn, type LeadSegment } from '../episode/episode.js';
import { restPhenome } from '../episode/rest-phenome.js';
import type { SpiderModel } from '../../sim/model.js';
import type { Phenome } from '../episode/control-loop.js';
import { buildPhenome, phenomeKey, type ControllerSpec } from '../hyperneat/controller.js';
import type { TaskName, TaskRules } from '../episode/tasks.js';
import { MAX_LEADS, type LeadRequest, type LeadStep } from '../episode/lead.js';
import type { HandoffRequest } from '../episode/handoff.js';
import { MATH_RULE, mathRule, withMath, type MathRule } from '../../core/det-math.js';

export interface EvalRequest {
  /** Genome index within its generation (results are matched by it). */
  index: number;
  genome: CppnGenome;
  substrate: SubstrateSettings;
  oscillator: Oscillator;
  /** Run the genome's mirror image (hyperneat/mirror.ts); absent: false. */
  mirror?: boolean;
  /** Blend its commands in over this many seconds when it takes over (hyperneat/soft-start.ts); absent: 0. */
  softStart?: number;
  /** Its joint outputs are offsets from the rest pose, scaled by this (hyperneat/rest-offset.ts); absent: absolute. */
  restOffset?: number;
  task: TaskName;
  /** Task rules version; absent: the current one (training always uses it). */
  rules?: TaskRules;
  /** Math rule (src/core/det-math.ts); absent: the current one, 'portable' (training always uses it). */
  math?: MathRule;
  sim: Partial<SimParams>;
  /** Control-phase length (s), after the preparation. */
  seconds: number;
  seed: number;
  /** End the episode once the spider stalls this many whole seconds (episode.ts); absent: never. */
  stallSeconds?: number;
  /** Disturbances during the candidate's part (episode.ts); absent: none. */
  kicks?: Kicks;
  /** Another controller that drives for lead.seconds first; the candidate takes over without a reset. */
  lead?: LeadRequest;
  /** A follower that takes over after the candidate and scales its fitness (handoff.ts); absent: none. */
  handoff?: HandoffRequest;
}

/** Called after every control tick of the candidate, with the world and the tick's outputs. */
export type TickObserver = NonNullable<EpisodeOptions['onTick']>;

export interface EvalResult {
  index: number;
  /** Maximised, finite, >= 0. 0 when the evaluation failed (see error). */
  fitness: number;
  terms: Record<string, number>;
  fell: boolean;
  fellAt: number | null;
  distance: number;
  nan: boolean;
  hash: string;
  /** Why the genome scored 0 without a normal episode (decode error, NaN physics, crashed worker). */
  error?: string;
  /** Control ticks simulated (preparation, lead-in and candidate of the episode's final run), for ticks/s. */
  ticks?: number;
}

/**
 * Decoded phenomes per context (LRU). A dense walker network holds ~300 kB (its kernel slot and its
 * link list), so 64 keep a worker near 20 MB; with the walker recipe's 100 genomes spread over the
 * workers that still holds most genomes between a generation's rungs (`arachne bench --profile`).
 */
export const PHENOME_CACHE_SIZE = 64;

/**
 * A bounded LRU of decoded phenomes keyed by everything the decode depends on: genome, substrate,
 * IO scheme (rhythm wraps the network) and the math rule in force. Counts hits and misses for
 * `arachne bench --profile`.
 */
export class PhenomeCache {
  private readonly map = new Map<string, Phenome>();
  hits = 0;
  misses = 0;
  constructor(readonly size = PHENOME_CACHE_SIZE) {}

  get(spec: ControllerSpec): Phenome {
    if (this.size <= 0) { this.misses++; return buildPhenome(spec); }
    const key = JSON.stringify([...phenomeKey(spec), mathRule()]);
    const hit = this.map.get(key);
    if (hit) {
      this.hits++;
      this.map.delete(key); // most recently used last
      this.map.set(key, hit);
      return hit;
    }
    this.misses++;
    const p = buildPhenome(spec); // a decode error throws and caches nothing
    if (this.map.size >= this.size) this.map.delete(this.map.keys().next().value!);
    this.map.set(key, p);
    return p;
  }

  clear(): void { this.map.clear(); }
}

export interface EvalContextOptions {
  /** Phenomes kept for reuse (0: decode every request, as before the cache). @default PHENOME_CACHE_SIZE */
  phenomeCache?: number;
}

/** Holds one world per distinct sim-parameter set, re-used across evaluations on this thread. */
export class EvalContext {
  private readonly worlds = new Map<string, SpiderWorld>();
  private readonly runner = new EpisodeRunner();
  /** Decoded lead networks by (genome, substrate); a tick is stateless (flush first), so re-use is exact. */
  private readonly leads = new Map<string, Phenome>();
  /** The rest pose's controller, per spider model (LeadRequest.rest). */
  private readonly rests = new Map<SpiderModel, Phenome>();
  /**
   * Decoded candidates. Kept apart from `leads`: a lead and a candidate of the same genome must stay
   * two objects, since ControlLoop starts a new heading frame when the phenome object changes.
   */
  readonly phenomes: PhenomeCache;

  constructor(private readonly ammo: AmmoModule, options: EvalContextOptions = {}) {
    this.phenomes = new PhenomeCache(options.phenomeCache ?? PHENOME_CACHE_SIZE);
  }

  /**
   * `onTick` watches every control tick of the candidate (replay's trace); it is not part of the
   * request, since a function cannot cross to a worker, and it changes nothing in the result.
   */
  evaluate(req: EvalRequest, onTick?: TickObserver): EvalResult {
    return withMath(req.math ?? MATH_RULE, () => this.evaluateNow(req, onTick));
  }

  private evaluateNow(req: EvalRequest, onTick?: TickObserver): EvalResult {
    try {
      const world = this.worldFor(req.sim);
      const phenome = this.phenomes.get(req);
      const segment = (g: LeadStep): LeadSegment => ({ phenome: this.leadPhenome(g), oscillator: g.oscillator, seconds: g.seconds });
      const lead = req.lead ? this.leadIn(req.lead, world.model, segment) : undefined;
      const handoff = req.handoff ? { phenome: this.leadPhenome(req.handoff, 'handoff'), oscillator: req.handoff.oscillator, seconds: req.handoff.seconds, weight: req.handoff.weight, speed: req.handoff.speed, ...(req.handoff.at !== undefined ? { at: req.handoff.at } : {}) } : undefined;
      const r = this.runner.run(world, phenome, { task: req.task, ...(req.rules !== undefined ? { rules: req.rules } : {}), ...(req.stallSeconds ? { stallSeconds: req.stallSeconds } : {}), ...(req.kicks ? { kicks: req.kicks } : {}), seconds: req.seconds, seed: req.seed, io: req, ...(lead ? { lead } : {}), ...(handoff ? { handoff } : {}), ...(onTick ? { onTick } : {}) });
      return {
        index: req.index,
        fitness: r.nan ? 0 : r.fitness.value,
        terms: { ...r.fitness.terms },
        fell: r.fell,
        fellAt: r.fellAt,
        distance: r.distance,
        nan: r.nan,
        hash: r.hash,
        ticks: world.prepTicks + world.controlTicks,
        ...(r.nan ? { error: 'physics produced a non-finite state (NaN); fitness set to 0' } : {}),
      };
    } catch (err) {
      return failedResult(req.index, `evaluation failed: ${err instanceof Error ? err.message : String(err)}`);
    }
  }

  dispose(): void {
    for (const w of this.worlds.values()) w.dispose();
    this.worlds.clear();
    this.phenomes.clear();
  }

  /** The request's lead-in: its chain, the lead, then (LeadRequest.rest) the rest pose, which is then the segment handing over. */
  private leadIn(lead: LeadRequest, model: SpiderModel, segment: (g: LeadStep) => LeadSegment): LeadIn {
    const chain = [...(lead.before ?? []).map(segment), segment(lead)];
    if (lead.rest) {
      let rest = this.rests.get(model);
      if (!rest) this.rests.set(model, (rest = restPhenome(model)));
      chain.push({ phenome: rest, oscillator: 'constant', seconds: lead.rest });
    }
    const last = chain.pop()!;
    return { ...last, ...(chain.length ? { before: chain } : {}) };
  }

  private leadPhenome(lead: LeadStep, role = 'lead'): Phenome {
    // The decoded weights depend on the math rule in force (evaluate's).
    const key = JSON.stringify([...phenomeKey(lead), mathRule()]);
    let p = this.leads.get(key);
    if (!p) {
      try {
        p = buildPhenome(lead);
      } catch (err) {
        throw new Error(`${role}: ${err instanceof Error ? err.message : String(err)}`);
      }
      // A lead, its `before` chain and a handoff draw from a pool of at most MAX_LEADS controllers each.
      if (this.leads.size >= 3 * MAX_LEADS) this.leads.clear();
      this.leads.set(key, p);
    }
    return p;
  }

  private worldFor(sim: Partial<SimParams>): SpiderWorld {
    const key = JSON.stringify(Object.entries(sim).sort(([a], [b]) => (a < b ? -1 : 1)));
    let w = this.worlds.get(key);
    if (!w) {
      w = new SpiderWorld(this.ammo, sim);
      this.worlds.set(key, w);
    }
    return w;
  }
}

export function failedResult(index: number, error: string): EvalResult {
  return { index, fitness: 0, terms: {}, fell: false, fellAt: null, distance: 0, nan: false, hash: '', error };
}

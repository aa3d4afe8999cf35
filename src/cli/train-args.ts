/**
 * `arachne train`'s flags, parsed and checked into a typed options object (src/cli/train.ts has the
 * help text). Only the flags are read here: the genome files they name are read when the run is
 * set up (train-setup.ts).
 */
import { MAX_SOFT_START } from '../evolve/hyperneat/soft-start.js';
import { MAX_REST_OFFSET } from '../evolve/hyperneat/rest-offset.js';
import { parseArgs } from 'node:util';
import { availableParallelism } from 'node:os';
import { TASKS, isTaskName, type TaskName } from '../evolve/episode/tasks.js';
import { DEFAULT_LEAD_SECONDS, MAX_LEADS, beforeDrawProblems, leadRangeProblems } from '../evolve/episode/lead.js';
import { DEFAULT_HANDOFF_SECONDS, DEFAULT_HANDOFF_SPEED, DEFAULT_HANDOFF_WEIGHT, MAX_FOLLOWERS, handoffProblems } from '../evolve/episode/handoff.js';
import { IO_SCHEMES, type IoScheme } from '../evolve/episode/controller-kinds.js';
import { AGGREGATES, type Aggregate, type RobustScoring } from '../evolve/train/robust.js';
import type { Kicks } from '../evolve/episode/episode.js';
import { intArg, numArg, simOverridesArg } from './args.js';

export interface TrainArgs {
  out: string;
  workers: number;
  /** No progress bar (for logs); the per-generation lines still print. */
  quiet: boolean;
  /** Evaluate through a BullMQ queue on this Redis (src/dist/queue-evaluator.ts) instead of local threads. */
  redis?: string;
  queue: string;
  /** --resume continues DIR's checkpoint; otherwise a new run starts. */
  start: ResumeArgs | NewRunArgs;
}

/** A resumed run takes its config from the checkpoint; only the total of generations may change. */
export interface ResumeArgs {
  kind: 'resume';
  /** --generations given: the new total. */
  generations?: number;
  /** --lead / --lead-seconds or --stall-stop were given: they are ignored (and it says so). */
  ignoredLead: boolean;
  ignoredStallStop: boolean;
}

export interface NewRunArgs {
  kind: 'new';
  task: TaskName;
  seed: number;
  generations: number;
  seconds: number;
  populationSize: number;
  stallSeconds?: number;
  /** --handoff FILE (repeated: a pool) with its seconds, weight and speed (episode/handoff.ts). */
  handoff?: { paths: string[]; seconds: [number, number]; weight: number; speed: number; at?: [number, number] };
  /** --lead FILE (repeated: a handover pool) with its lead-in range. */
  lead?: { paths: string[]; seconds: [number, number]; before?: { paths: string[]; count: [number, number]; seconds: [number, number] } };
  io?: IoScheme;
  /** --soft-start S: the controllers' commands are blended in over S seconds when they take over (hyperneat/soft-start.ts). */
  softStart?: number;
  /** --rest-offset S: the controllers' joint outputs are offsets from the rest pose, scaled by S (hyperneat/rest-offset.ts). */
  restOffset?: number;
  robust?: RobustScoring;
  kicks?: Kicks;
  /** --sim overrides on top of the training physics (checked against SimParams at set-up). */
  sim?: Record<string, number | string>;
  /** --init FILE: start from this genome file's CPPN (it, plus mutated copies) instead of NEAT's minimal seed. */
  init?: string;
}

type FlagValues = ReturnType<typeof parseFlags>['values'];

function parseFlags(argv: string[]) {
  return parseArgs({
    args: argv,
    options: {
      task: { type: 'string', default: 'walk' },
      population: { type: 'string', default: '150' },
      generations: { type: 'string', default: '300' },
      workers: { type: 'string', default: String(Math.max(1, availableParallelism() - 1)) },
      seed: { type: 'string', default: '1' },
      seconds: { type: 'string', default: '10' },
      out: { type: 'string' },
      resume: { type: 'boolean', default: false },
      lead: { type: 'string', multiple: true },
      init: { type: 'string' },
      'lead-seconds': { type: 'string' },
      /** Controllers that drive before the lead (a chain drawn per evaluation, lead.ts LeadRequest.before). */
      before: { type: 'string', multiple: true },
      'before-count': { type: 'string' },
      'before-seconds': { type: 'string' },
      /** Followers after the candidate (episode/handoff.ts). */
      handoff: { type: 'string', multiple: true },
      'handoff-seconds': { type: 'string' },
      'handoff-weight': { type: 'string' },
      'handoff-speed': { type: 'string' },
      'handoff-at': { type: 'string' },
      /** End an evaluation once the spider has stalled (moved < 0.1 units) for S whole seconds: cheap long episodes. */
      'stall-stop': { type: 'string' },
      /** Sim parameter overrides, key=value[,key=value...], on top of TRAINING_SIM_PARAMS (e.g. maxMotorVelocity=0,fallUpright=-1 for session 1's physics). */
      sim: { type: 'string' },
      io: { type: 'string' },
      'soft-start': { type: 'string' },
      'rest-offset': { type: 'string' },
      draws: { type: 'string' },
      aggregate: { type: 'string' },
      'fall-factor': { type: 'string' },
      'no-racing': { type: 'boolean', default: false },
      kicks: { type: 'string' },
      quiet: { type: 'boolean', default: false },
      redis: { type: 'string' },
      queue: { type: 'string', default: 'arachne-eval' },
    },
  });
}

/** The flags of a non-recipe `train`, checked in the order the messages have always come in. */
export function parseTrainArgs(argv: string[]): TrainArgs {
  const { values } = parseFlags(argv);
  if (!values.out) throw new Error('--out DIR is required');
  const workers = intArg('workers', values.workers, 1, 256);
  return {
    out: values.out,
    workers,
    quiet: values.quiet,
    ...(values.redis !== undefined ? { redis: values.redis } : {}),
    queue: values.queue,
    // `--generations` among the words, not its default, decides whether a resumed run's total changes.
    start: values.resume ? resumeArgs(values, argv.includes('--generations')) : newRunArgs(values),
  };
}

function resumeArgs(values: FlagValues, generationsGiven: boolean): ResumeArgs {
  return {
    kind: 'resume',
    ...(generationsGiven ? { generations: intArg('generations', values.generations, 1, 1e6) } : {}),
    ignoredLead: values.lead !== undefined || values['lead-seconds'] !== undefined || values.before !== undefined || values.handoff !== undefined,
    ignoredStallStop: values['stall-stop'] !== undefined,
  };
}

function newRunArgs(values: FlagValues): NewRunArgs {
  if (!isTaskName(values.task)) throw new Error(`--task must be one of ${TASKS.join(', ')} (got ${values.task})`);
  if (values['lead-seconds'] !== undefined && values.lead === undefined) throw new Error('--lead-seconds needs --lead FILE');
  const leadPaths = values.lead ?? [];
  if (leadPaths.length > MAX_LEADS) throw new Error(`--lead: at most ${MAX_LEADS} files`);
  if ((values.before !== undefined || values['before-count'] !== undefined || values['before-seconds'] !== undefined) && values.lead === undefined) throw new Error('--before needs --lead FILE');
  if ((values['before-count'] !== undefined || values['before-seconds'] !== undefined) && values.before === undefined) throw new Error('--before-count / --before-seconds need --before FILE');
  const args: NewRunArgs = {
    kind: 'new',
    task: values.task,
    seed: intArg('seed', values.seed, 0, 0xffffffff),
    generations: intArg('generations', values.generations, 1, 1e6),
    seconds: numArg('seconds', values.seconds, 0.1, 600),
    populationSize: intArg('population', values.population, 4, 10000),
    ...(values['stall-stop'] !== undefined ? { stallSeconds: intArg('stall-stop', values['stall-stop'], 1, 3600) } : {}),
    ...(leadPaths.length > 0 ? { lead: { paths: leadPaths, seconds: leadSecondsArg(values['lead-seconds']), ...(values.before ? { before: beforeArg(values) } : {}) } } : {}),
    ...(values.handoff !== undefined ? { handoff: handoffArg(values) } : {}),
    ...(values.io !== undefined ? { io: ioArg(values.io) } : {}),
    ...(values['soft-start'] !== undefined ? { softStart: numArg('soft-start', values['soft-start'], 0, MAX_SOFT_START) } : {}),
    ...(values['rest-offset'] !== undefined ? { restOffset: numArg('rest-offset', values['rest-offset'], 0.01, MAX_REST_OFFSET) } : {}),
    ...(values.draws !== undefined ? { robust: { draws: intArg('draws', values.draws, 1, 64), aggregate: aggregateArg(values.aggregate), racing: !values['no-racing'], keep: 0.5, ...(values['fall-factor'] !== undefined ? { fallFactor: numArg('fall-factor', values['fall-factor'], 0.01, 1) } : {}) } } : {}),
    ...(values.kicks !== undefined ? { kicks: kicksArg(values.kicks) } : {}),
  };
  if (values.handoff === undefined && (values['handoff-seconds'] ?? values['handoff-weight'] ?? values['handoff-speed'] ?? values['handoff-at']) !== undefined) throw new Error('--handoff-seconds / --handoff-weight / --handoff-speed / --handoff-at need --handoff FILE');
  if (values.draws === undefined && (values.aggregate !== undefined || values['no-racing'] || values['fall-factor'] !== undefined)) throw new Error('--aggregate / --no-racing / --fall-factor need --draws K');
  if (values.sim !== undefined) args.sim = simOverridesArg(values.sim);
  if (values.init !== undefined) args.init = values.init;
  return args;
}

function ioArg(s: string): IoScheme {
  if (!(IO_SCHEMES as readonly string[]).includes(s)) throw new Error(`--io must be one of ${IO_SCHEMES.join(', ')} (got ${s})`);
  return s as IoScheme;
}

function aggregateArg(s: string | undefined): Aggregate {
  if (s === undefined) return 'lowerHalfMean';
  if (!(AGGREGATES as readonly string[]).includes(s)) throw new Error(`--aggregate must be one of ${AGGREGATES.join(', ')} (got ${s})`);
  return s as Aggregate;
}

/** "N" or "N,STRENGTH" (strength in joint half ranges; default 0.5). */
function kicksArg(s: string): Kicks {
  const [n, strength] = s.split(',');
  return { count: intArg('kicks', n, 0, 1000), strength: strength === undefined ? 0.5 : numArg('kicks strength', strength, 0, 2) };
}

/** --before FILE (repeated: the chain's pool), --before-count LO,HI (default 1,2), --before-seconds LO,HI (default 1,10). */
function beforeArg(values: FlagValues): { paths: string[]; count: [number, number]; seconds: [number, number] } {
  const paths = values.before ?? [];
  const [lo, hi] = (values['before-count'] ?? '1,2').split(',').map((p) => Number(p.trim()));
  const count: [number, number] = [lo, hi ?? lo];
  const seconds = leadSecondsArg(values['before-seconds'], [1, 10], '--before-seconds');
  const problems = beforeDrawProblems({ count, seconds }, paths.length);
  if (problems.length) throw new Error(`--before: ${problems.join('; ')}`);
  return { paths, count, seconds };
}

/** --handoff FILE (repeated), --handoff-seconds LO,HI (default 3,4), --handoff-weight W (0.5), --handoff-speed V (1). */
function handoffArg(values: FlagValues): NonNullable<NewRunArgs['handoff']> {
  const paths = values.handoff ?? [];
  if (paths.length > MAX_FOLLOWERS) throw new Error(`--handoff: at most ${MAX_FOLLOWERS} files`);
  const h = {
    paths,
    seconds: pairArg(values['handoff-seconds'] ?? DEFAULT_HANDOFF_SECONDS.join(',')),
    weight: values['handoff-weight'] === undefined ? DEFAULT_HANDOFF_WEIGHT : Number(values['handoff-weight']),
    speed: values['handoff-speed'] === undefined ? DEFAULT_HANDOFF_SPEED : Number(values['handoff-speed']),
    ...(values['handoff-at'] !== undefined ? { at: pairArg(values['handoff-at']) } : {}),
  };
  const problems = handoffProblems(h, Number(values.seconds));
  if (problems.length) throw new Error(`--handoff: ${problems.join('; ')}`);
  return h;
}

/** "lo,hi" or one number (lo = hi); more parts are refused. */
function pairArg(s: string): [number, number] {
  const parts = s.split(',').map((p) => Number(p.trim()));
  if (parts.length > 2) throw new Error(`--handoff: expected lo,hi (got ${s})`);
  return [parts[0], parts[1] ?? parts[0]];
}

/** "lo,hi" or one number (a fixed lead-in). */
function leadSecondsArg(s: string | undefined, fallback: readonly [number, number] = DEFAULT_LEAD_SECONDS, flag = '--lead-seconds'): [number, number] {
  if (s === undefined) return [fallback[0], fallback[1]];
  const parts = s.split(',').map((p) => Number(p.trim()));
  const range: [number, number] = parts.length === 1 ? [parts[0], parts[0]] : [parts[0], parts[1]];
  const problems = parts.length > 2 ? ['expected lo,hi'] : leadRangeProblems(range);
  if (problems.length) throw new Error(`${flag} ${s}: ${problems.join('; ')}`);
  return range;
}

/**
 * `arachne train --task stand|walk|turn_left|turn_right|stand_after_walk|walk_after_stand
 *   --population 150 --generations 300 --workers N --seed S --out DIR [--seconds 10] [--resume]
 *   [--lead FILE [--lead-seconds 2,5]] [--init FILE] [--sim key=value,...] [--stall-stop S]`
 *
 * --stall-stop S: an evaluation ends once the sternum moved less than 0.1 units over the last S
 * whole seconds (src/evolve/episode/episode.ts), so long walking episodes (--seconds 60) cost little for
 * the many spiders that stop early. Recorded in the champion's provenance; replay applies it.
 *
 * Physics: the defaults plus TRAINING_SIM_PARAMS (joint velocity clamp 4.8 rad/s, tipping
 * past 90 degrees is a fall), then --sim; all of it is recorded in the genome files written.
 *
 * --init FILE: the first generation is FILE's CPPN plus mutated copies of it (e.g. a lead-in task
 * started from the plain task's champion) instead of NEAT's minimal seed.
 *
 * --lead FILE: every evaluation starts after FILE's controller has driven the spider for a
 * lead-in drawn per evaluation from --lead-seconds (lo,hi; one number for a fixed length); the
 * candidate takes over without a reset. The lead runs in this run's physics (the sim params
 * of FILE are not used; a warning says when they differ). The checkpoint records the lead's
 * contents, so --resume needs no --lead; champion.json embeds it, so `arachne replay` needs none.
 *
 * Robust controllers (issue 9): --io rhythm gives walkers and turners the evolved joint rhythm and
 * every controller input rule 2 (src/sim/sensors.ts; --io paper, the default, is the original's
 * scheme); --draws K scores each genome over K draws with derived seeds (perturbed starts with
 * --sim restNoise=..., disturbances with --kicks N[,STRENGTH]), aggregated by --aggregate
 * lowerHalfMean|mean and raced by successive halving unless --no-racing (src/evolve/train/robust.ts).
 *
 * After every generation: DIR/stats.csv and DIR/stats.json (per-generation
 * statistics), DIR/champion.json (the best genome so far, a genome file) and
 * DIR/checkpoint.json (the whole population; --resume continues from it
 * exactly as if never stopped). Ctrl-C finishes the current generation, writes
 * the checkpoint and exits; a second Ctrl-C exits at once (the last
 * generation's checkpoint is already on disk).
 */
import { parseArgs } from 'node:util';
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { availableParallelism } from 'node:os';
import cliProgress from 'cli-progress';
import { Trainer, defaultTrainConfig, type GenerationRecord, type TrainerCheckpoint } from '../evolve/train/trainer.js';
import { TASKS, baseTask, isTaskName } from '../evolve/episode/tasks.js';
import { DEFAULT_LEAD_SECONDS, MAX_LEADS, leadRangeProblems } from '../evolve/episode/lead.js';
import { validateSimParams } from '../sim/params.js';
import { SerialEvaluator, type Evaluator } from '../evolve/train/evaluator.js';
import { createNodePool } from '../workers/node-pool.js';
import { loadAmmoNode } from '../sim/load-ammo-node.js';
import { readGenomeFile, writeFileAtomic, writeGenomeFile } from './genome-io.js';
import { championFile } from '../evolve/train/champion-file.js';
import { intArg, numArg, printHelp, simOverridesArg } from './args.js';
import { IO_SCHEMES, type IoScheme } from '../evolve/episode/controller-kinds.js';
import { AGGREGATES, type Aggregate } from '../evolve/train/robust.js';
import type { Kicks } from '../evolve/episode/episode.js';
import { isRecipeCheckpoint, runRecipe } from './train-recipe.js';
import { openQueueEvaluator } from './queue-evaluator-arg.js';

export { simOverridesArg };

interface TimedRecord extends GenerationRecord {
  seconds: number;
  evalsPerSecond: number;
  /** Control ticks simulated per second (EvalResult.ticks; preparation and lead-ins included). */
  ticksPerSecond: number;
}

const CSV_COLUMNS: (keyof TimedRecord)[] = ['generation', 'best', 'mean', 'species', 'compatThreshold', 'bestEver', 'failures', 'meanNodes', 'meanConnections', 'seconds', 'evalsPerSecond', 'ticksPerSecond'];

const HELP = `usage: arachne train --out DIR [--task TASK] [--population N] [--generations G] [--workers N]
                     [--seed S] [--seconds T] [options]
       arachne train --out DIR --resume [--generations G]
       arachne train --recipe NAME|FILE --out DIR [--seed S] [--workers N | --redis URL] [--resume]

HyperNEAT training: Arachne's NEAT evolves CPPNs, each decoded onto the paper's substrate and scored
on TASK in the training physics (the defaults plus TRAINING_SIM_PARAMS, then --sim; recorded in the
genome files written). After every generation DIR holds stats.csv and stats.json (per-generation
statistics), champion.json (the best genome so far, a genome file) and checkpoint.json (the whole
population). Ctrl-C stops after the running generation (a second Ctrl-C at once); the last
checkpoint is kept.

options:
  --out DIR             output directory (required)
  --task TASK           ${TASKS.join(', ')} (default walk)
  --population N        genomes per generation, 4-10000 (default 150)
  --generations G       generations to run, 1-1000000 (default 300); with --resume, the new total
  --workers N           evaluation worker threads, 1-256 (default: cores - 1; 1 evaluates in this thread)
  --seed S              run seed, 0-4294967295 (default 1): evaluation seeds derive from it
  --seconds T           control seconds per episode, 0.1-600 (default 10)
  --resume              continue from DIR/checkpoint.json exactly as if never stopped (its config,
                        lead and stall stop are recorded there)
  --init FILE           start from FILE's CPPN (it, plus mutated copies) instead of NEAT's minimal seed
  --lead FILE           every episode starts after FILE's controller has driven for a lead-in; the
                        candidate takes over without a reset (lead-in tasks: stand_after_walk,
                        walk_after_stand). Repeat it for a handover pool: each evaluation's lead
                        is drawn uniformly from the files (e.g. a walker trained to take over from
                        the stander and both turners, as a person switches on the page)
  --lead-seconds LO,HI  lead-in seconds, drawn per evaluation (one number: fixed; default ${DEFAULT_LEAD_SECONDS.join(',')})
  --stall-stop S        walking tasks: end an episode once the sternum moved < 0.1 units over the last
                        S whole seconds (cheap long episodes); replay applies it too
  --sim K=V[,K=V...]    physics overrides, e.g. restNoise=0.05 (perturbed starts)
  --io SCHEME           controller I/O: ${IO_SCHEMES.join(' or ')} (default paper: the original's)
  --draws K             score each genome over K derived-seed draws (robust scoring, 1-64)
  --aggregate A         with --draws: ${AGGREGATES.join(' or ')} (default lowerHalfMean)
  --no-racing           with --draws: run every draw (no successive-halving racing)
  --kicks N[,S]         N joint-target jolts per episode, of strength S joint half ranges (default 0.5)
  --recipe NAME|FILE    run a training recipe (public/recipes/NAME.json, e.g. walker) from NEAT's minimal
                        seed through its stages; DIR/stage-K-NAME.json is each stage's champion
  --quiet               no progress bar (the per-generation lines still print)
  --redis URL           evaluate through a BullMQ queue on Redis, by \`arachne worker --redis URL\`
                        processes on any machines (--workers is then unused); same results as a
                        local run; redis://[user:password@]host:port or rediss:// (TLS)
  --queue NAME          with --redis: the queue's name (default arachne-eval; the workers' --queue)
  -h, --help            this text

example:
  npx arachne train --task walk --population 150 --generations 300 --workers 2 --seed 1 --out training/walk-s1
`;

export async function run(argv: string[]): Promise<number> {
  if (printHelp(argv, HELP)) return 0;
  const outAt = argv.indexOf('--out');
  if (argv.includes('--recipe') || (argv.includes('--resume') && outAt >= 0 && isRecipeCheckpoint(join(argv[outAt + 1] ?? '', 'checkpoint.json')))) return runRecipe(argv);
  const { values } = parseArgs({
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
      /** Start from this genome file's CPPN (it, plus mutated copies) instead of NEAT's minimal seed. */
      init: { type: 'string' },
      'lead-seconds': { type: 'string' },
      /** End an evaluation once the spider has stalled (moved < 0.1 units) for S whole seconds: cheap long episodes. */
      'stall-stop': { type: 'string' },
      /** Sim parameter overrides, key=value[,key=value...], on top of TRAINING_SIM_PARAMS (e.g. maxMotorVelocity=0,fallUpright=-1 for session 1's physics). */
      sim: { type: 'string' },
      io: { type: 'string' },
      draws: { type: 'string' },
      aggregate: { type: 'string' },
      'no-racing': { type: 'boolean', default: false },
      kicks: { type: 'string' },
      /** No progress bar (for logs); the per-generation lines still print. */
      quiet: { type: 'boolean', default: false },
      /** Evaluate through a BullMQ queue on this Redis (src/dist/queue-evaluator.ts) instead of local threads. */
      redis: { type: 'string' },
      queue: { type: 'string', default: 'arachne-eval' },
    },
  });
  if (!values.out) throw new Error('--out DIR is required');
  const out = values.out;
  const checkpointPath = join(out, 'checkpoint.json');
  const statsPath = join(out, 'stats.json');
  const workers = intArg('workers', values.workers, 1, 256);
  let trainer: Trainer;
  let timed: TimedRecord[] = [];
  if (values.resume) {
    if (!existsSync(checkpointPath)) throw new Error(`--resume: no checkpoint at ${checkpointPath}`);
    trainer = Trainer.fromCheckpoint(JSON.parse(readFileSync(checkpointPath, 'utf8')) as TrainerCheckpoint);
    if (existsSync(statsPath)) timed = (JSON.parse(readFileSync(statsPath, 'utf8')) as TimedRecord[]).slice(0, trainer.records.length);
    const generations = argv.includes('--generations') ? intArg('generations', values.generations, 1, 1e6) : trainer.config.generations;
    if (generations !== trainer.config.generations) trainer.config.generations = generations;
    if (values.lead !== undefined || values['lead-seconds'] !== undefined) log('--resume: ignoring --lead / --lead-seconds; the checkpoint records its lead');
    if (values['stall-stop'] !== undefined) log('--resume: ignoring --stall-stop; the checkpoint records its own');
    log(`resuming ${trainer.config.task} from generation ${trainer.generation} of ${trainer.config.generations}`);
  } else {
    if (!isTaskName(values.task)) throw new Error(`--task must be one of ${TASKS.join(', ')} (got ${values.task})`);
    const task = values.task;
    if (values['lead-seconds'] !== undefined && values.lead === undefined) throw new Error('--lead-seconds needs --lead FILE');
    const leadPaths = values.lead ?? [];
    if (leadPaths.length > MAX_LEADS) throw new Error(`--lead: at most ${MAX_LEADS} files`);
    const leadFiles = leadPaths.map((p) => readGenomeFile(p));
    const leadFile = leadFiles[0];
    const config = defaultTrainConfig(task, {
      seed: intArg('seed', values.seed, 0, 0xffffffff),
      generations: intArg('generations', values.generations, 1, 1e6),
      seconds: numArg('seconds', values.seconds, 0.1, 600),
      populationSize: intArg('population', values.population, 4, 10000),
      ...(values['stall-stop'] !== undefined ? { stallSeconds: intArg('stall-stop', values['stall-stop'], 1, 3600) } : {}),
      ...(leadFile ? {
        lead: {
          file: leadFile, seconds: leadSecondsArg(values['lead-seconds']), path: leadPaths[0],
          ...(leadFiles.length > 1 ? { others: leadFiles.slice(1).map((file, k) => ({ file, path: leadPaths[k + 1] })) } : {}),
        },
      } : {}),
      ...(values.io !== undefined ? { io: ioArg(values.io) } : {}),
      ...(values.draws !== undefined ? { robust: { draws: intArg('draws', values.draws, 1, 64), aggregate: aggregateArg(values.aggregate), racing: !values['no-racing'], keep: 0.5 } } : {}),
      ...(values.kicks !== undefined ? { kicks: kicksArg(values.kicks) } : {}),
    });
    if (values.draws === undefined && (values.aggregate !== undefined || values['no-racing'])) throw new Error('--aggregate / --no-racing need --draws K');
    if (values.sim !== undefined) config.sim = { ...config.sim, ...simOverridesArg(values.sim) };
    const simCheck = validateSimParams(config.sim);
    if (!simCheck.ok) throw new Error(`--sim: ${simCheck.errors.join('; ')}`);
    if (leadFile) {
      const own = simCheck;
      leadFiles.forEach((f, k) => {
        const theirs = validateSimParams(f.params.sim);
        if (own.ok && theirs.ok && JSON.stringify(own.params) !== JSON.stringify(theirs.params)) {
          log(`warning: ${leadPaths[k]} records different sim params; the lead runs in this run's physics`);
        }
      });
      const want = baseTask(task) === 'stand' ? 'walk' : baseTask(task) === 'walk' ? 'stand' : null;
      if (leadFiles.length === 1 && want && isTaskName(leadFile.task) && baseTask(leadFile.task) !== want) log(`warning: --lead is a ${leadFile.task} controller; ${task} usually follows a ${want} controller`);
    } else if (task === 'stand_after_walk' || task === 'walk_after_stand') {
      log(`warning: ${task} without --lead starts from the prepared pose (no handover)`);
    }
    if (values.init !== undefined) {
      const initFile = readGenomeFile(values.init);
      if (JSON.stringify(initFile.substrate) !== JSON.stringify(config.substrate)) {
        log(`warning: ${values.init} was decoded on another substrate; its CPPN will be decoded on this task's`);
      }
      config.initialGenome = initFile.cppn.genome;
    }
    if (existsSync(checkpointPath)) throw new Error(`${checkpointPath} exists: pass --resume to continue that run, or choose another --out`);
    trainer = Trainer.create(config);
  }
  mkdirSync(out, { recursive: true });

  const evaluator: Evaluator = values.redis !== undefined ? await openQueueEvaluator(values.redis, values.queue, log)
    : workers === 1 ? new SerialEvaluator(await loadAmmoNode()) : createNodePool(workers);
  let stopRequested = false;
  const onSigint = (): void => {
    if (stopRequested) process.exit(130);
    stopRequested = true;
    process.stderr.write('\nstopping after this generation (Ctrl-C again to stop now; the last checkpoint is kept)\n');
  };
  process.on('SIGINT', onSigint);
  const size = trainer.config.neat.populationSize;
  const bar = values.quiet ? null : new cliProgress.SingleBar({
    format: 'gen {gen} |{bar}| {value}/{total} genomes | ETA {eta_formatted} | best {best} | species {species}',
    hideCursor: true,
  }, cliProgress.Presets.shades_classic);
  try {
    while (!trainer.done && !stopRequested) {
      const last = trainer.records.at(-1);
      bar?.start(size, 0, { gen: trainer.generation, best: last ? last.best.toFixed(3) : '-', species: last ? last.species : '-' });
      const t0 = performance.now();
      let episodes = 0;
      let ticks = 0;
      const record = await trainer.runGeneration(evaluator, (r, done, total) => { episodes = done; ticks += r.ticks ?? 0; bar?.setTotal(total); bar?.update(done); });
      const seconds = (performance.now() - t0) / 1000;
      bar?.stop();
      // Episodes per second (with robust scoring a genome takes several).
      timed.push({ ...record, seconds, evalsPerSecond: episodes / seconds, ticksPerSecond: ticks / seconds });
      writeOutputs(out, trainer, timed);
      log(`gen ${record.generation}: best ${record.best.toFixed(4)} mean ${record.mean.toFixed(4)} species ${record.species} ` +
        `(${episodes} episodes, ${(episodes / seconds).toFixed(1)} evals/s, ${seconds.toFixed(1)} s)${record.failures ? `, ${record.failures} failed` : ''}`);
    }
  } finally {
    bar?.stop();
    process.off('SIGINT', onSigint);
    await evaluator.close();
  }
  log(trainer.done ? `done: ${trainer.records.length} generations, champion fitness ${trainer.champion?.fitness.toFixed(4)}` : `stopped at generation ${trainer.generation}; resume with --resume`);
  return 0;
}

function writeOutputs(out: string, trainer: Trainer, timed: TimedRecord[]): void {
  writeFileAtomic(join(out, 'checkpoint.json'), JSON.stringify(trainer.toCheckpoint()));
  writeFileAtomic(join(out, 'stats.json'), JSON.stringify(timed, null, 1));
  const rows = timed.map((r) => CSV_COLUMNS.map((c) => String(r[c] ?? '')).join(',')); // rows from before a column: empty
  writeFileAtomic(join(out, 'stats.csv'), [CSV_COLUMNS.join(','), ...rows].join('\n') + '\n');
  if (trainer.champion) writeGenomeFile(join(out, 'champion.json'), championFile(trainer.config, trainer.champion, new Date().toISOString()));
}

function log(msg: string): void {
  process.stdout.write(msg + '\n');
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

/** "lo,hi" or one number (a fixed lead-in). */
function leadSecondsArg(s: string | undefined): [number, number] {
  if (s === undefined) return [DEFAULT_LEAD_SECONDS[0], DEFAULT_LEAD_SECONDS[1]];
  const parts = s.split(',').map((p) => Number(p.trim()));
  const range: [number, number] = parts.length === 1 ? [parts[0], parts[0]] : [parts[0], parts[1]];
  const problems = parts.length > 2 ? ['expected lo,hi'] : leadRangeProblems(range);
  if (problems.length) throw new Error(`--lead-seconds ${s}: ${problems.join('; ')}`);
  return range;
}

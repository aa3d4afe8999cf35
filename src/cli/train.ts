/**
 * `arachne train --task stand|walk|turn_left|turn_right --population 150 --generations 300
 *   --workers N --seed S --out DIR [--seconds 10] [--resume]`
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
import { Trainer, defaultTrainConfig, type GenerationRecord, type TrainerCheckpoint } from '../evolve/trainer.js';
import { isTaskName } from '../evolve/tasks.js';
import { SerialEvaluator, type Evaluator } from '../evolve/evaluator.js';
import { createNodePool } from '../workers/node-pool.js';
import { loadAmmoNode } from '../sim/load-ammo-node.js';
import { championFile, writeFileAtomic, writeGenomeFile } from './genome-io.js';

interface TimedRecord extends GenerationRecord {
  seconds: number;
  evalsPerSecond: number;
}

const CSV_COLUMNS: (keyof TimedRecord)[] = ['generation', 'best', 'mean', 'species', 'compatThreshold', 'bestEver', 'failures', 'meanNodes', 'meanConnections', 'seconds', 'evalsPerSecond'];

export async function run(argv: string[]): Promise<number> {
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
      /** No progress bar (for logs); the per-generation lines still print. */
      quiet: { type: 'boolean', default: false },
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
    log(`resuming ${trainer.config.task} from generation ${trainer.generation} of ${trainer.config.generations}`);
  } else {
    if (!isTaskName(values.task)) throw new Error(`--task must be one of stand, walk, turn_left, turn_right (got ${values.task})`);
    const config = defaultTrainConfig(values.task, {
      seed: intArg('seed', values.seed, 0, 0xffffffff),
      generations: intArg('generations', values.generations, 1, 1e6),
      seconds: numArg('seconds', values.seconds, 0.1, 600),
      populationSize: intArg('population', values.population, 4, 10000),
    });
    if (existsSync(checkpointPath)) throw new Error(`${checkpointPath} exists: pass --resume to continue that run, or choose another --out`);
    trainer = Trainer.create(config);
  }
  mkdirSync(out, { recursive: true });

  const evaluator: Evaluator = workers === 1 ? new SerialEvaluator(await loadAmmoNode()) : createNodePool(workers);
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
      const record = await trainer.runGeneration(evaluator, (_r, done) => bar?.update(done));
      const seconds = (performance.now() - t0) / 1000;
      bar?.stop();
      timed.push({ ...record, seconds, evalsPerSecond: size / seconds });
      writeOutputs(out, trainer, timed);
      log(`gen ${record.generation}: best ${record.best.toFixed(4)} mean ${record.mean.toFixed(4)} species ${record.species} ` +
        `(${(size / seconds).toFixed(1)} evals/s, ${seconds.toFixed(1)} s)${record.failures ? `, ${record.failures} failed` : ''}`);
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
  const rows = timed.map((r) => CSV_COLUMNS.map((c) => String(r[c])).join(','));
  writeFileAtomic(join(out, 'stats.csv'), [CSV_COLUMNS.join(','), ...rows].join('\n') + '\n');
  if (trainer.champion) writeGenomeFile(join(out, 'champion.json'), championFile(trainer.config, trainer.champion));
}

function log(msg: string): void {
  process.stdout.write(msg + '\n');
}

function intArg(name: string, s: string | undefined, lo: number, hi: number): number {
  const n = Number(s);
  if (!Number.isInteger(n) || n < lo || n > hi) throw new Error(`--${name} must be an integer in [${lo}, ${hi}] (got ${s})`);
  return n;
}

function numArg(name: string, s: string | undefined, lo: number, hi: number): number {
  const n = Number(s);
  if (!Number.isFinite(n) || n < lo || n > hi) throw new Error(`--${name} must be a number in [${lo}, ${hi}] (got ${s})`);
  return n;
}

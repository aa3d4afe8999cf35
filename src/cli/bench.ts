/**
 * `arachne bench [--ticks N] [--rounds R] [--parallel-rounds P] [--max-workers W]
 *   [--no-native] [--no-stock] [--json]`: control ticks per second
 * (one tick = observe + act + two substeps of 1/120 s) of the arachnoid holding
 * its rest pose, measured in one run for
 *   - ours: SpiderWorld on the project's Bullet 3.24 wasm build, one thread;
 *   - native: the same scene in Debian's libbullet-dev 3.24 (bench/native,
 *     built here with g++ -O3 on first use);
 *   - stock ammo: the same scene in the npm ammo.js build (ammojs-typed),
 *     read through its bindings (bench/stock-ammo.ts);
 *   - ours with 1..N worker_threads (N = os.availableParallelism()), each with
 *     its own ammo instance and world, started together: total ticks/s.
 * Each engine runs R rounds, interleaved (native, ours, stock, native, ...) so
 * that load from other processes falls on all of them alike; each round is a
 * fresh episode (build, the 61 preparation ticks untimed, then N timed ticks).
 * The ratios use the best round of each engine (the least disturbed window);
 * medians are printed too, and rates per CPU-second of the process (steadier
 * when other processes share the cores; the targets are about wall time).
 * The load average is printed with the figures.
 *
 * Without g++, pkg-config or Debian's libbullet-dev the native row is skipped with what to
 * install, and the other rows still run.
 *
 * `arachne bench --evolve [--json]` runs bench/evolve-bench.ts (a script that reads its options
 * from process.argv); `arachne bench --neat ...` runs bench/neat-bench.ts; `arachne bench --redis URL` runs
 * bench/queue-bench.ts (the queue against the local pool).
 */
import { availableParallelism, loadavg } from 'node:os';
import { parseArgs } from 'node:util';
import { printHelp } from './args.js';
import { loadEngines, timeEngines, timeParallel, warmUp } from './bench-physics.js';
import { benchReport, benchTables, type BenchMeasured } from './bench-report.js';

export { NATIVE_INSTALL } from './bench-physics.js';

const HELP = `usage: arachne bench [--ticks N] [--rounds R] [--parallel-rounds P] [--max-workers W]
                     [--no-native] [--no-stock] [--json]
       arachne bench --evolve [--json]
       arachne bench --neat [--json] [--task xor|pole|both] [--xor-runs N] [--pole-runs N] [--generations G]
                     [--variant default|code|text]
       arachne bench --redis URL [--json] [--evals N] [--seconds T] [--rounds R] [--max-workers W]
       arachne bench --profile [--json] [--genome FILE] [--recipe NAME|FILE] [--stage K] [--rounds R]
                     [--genomes N] [--checkpoint FILE] [--workers W] [--no-pool]
       arachne bench --racing [--json] [--checkpoint FILE] [--genomes N] [--recipe NAME|FILE] [--stage K]
       arachne bench --time-to-walker [--seeds N] [--first-seed S] [--workers N] [--json] [--recipe NAME|FILE] [--save DIR]
                     [--max-minutes M] [--distance D] [--starts K] [--check-seconds T] [--noise X] [--falls F]

Control ticks per second (one tick: read the state, set the motors, two 1/120 s substeps) of the
spider holding its rest pose, for Arachne's Bullet 3.24 wasm build on one thread, native Bullet 3.24
(Debian's libbullet-dev, built here with g++ -O3 on first use), stock ammo.js (npm ammojs-typed), and
Arachne with 1..W worker threads started together. The engines' rounds are interleaved; the ratios
use each engine's best round. The native row needs g++, pkg-config and libbullet-dev
(apt-get install g++ pkg-config libbullet-dev); without them it is skipped and says so.

options:
  --ticks N            timed control ticks per round, 1-1000000 (default 1200)
  --rounds R           rounds per engine, 1-100 (default 5)
  --parallel-rounds P  rounds per worker count (the best is kept), 1-100 (default 3)
  --max-workers W      up to W workers, 1-256 (default: the cores, ${availableParallelism()} here)
  --no-native          leave out native Bullet
  --no-stock           leave out stock ammo.js
  --json               after the tables, one line of JSON with every figure
  --evolve             instead: HyperNEAT decode and network-tick times, against PyPI MultiNEAT
                       when python3 with multineat and numpy is installed
  --neat               instead: NEAT on XOR (100 seeds) and double-pole balancing with velocities
                       (120 seeds), evaluations, failures and hidden nodes next to the paper's and
                       NEAT 1.2.1's (bench/neat-bench.ts); --variant code: NEAT 1.2.1's code details,
                       text: the paper's wording (both only change the benchmarks' NEAT parameters)
  --redis URL          instead: evaluations/s through the BullMQ queue on that Redis (1..W \`arachne
                       worker\` processes started here) against the local pool (1..W threads), the
                       same walk evaluations (--evals 24 of --seconds 10, --rounds 3) (bench/queue-bench.ts)
  --profile            instead: where a robust evaluation's time goes (decode, world reset, preparation,
                       physics, network ticks, the rest, hash, GC, worker protocol) for --genome
                       (default public/genomes/arachne-walker-rhythm.json) on --recipe's --stage
                       (default walker, 3), then robust evaluations/s per core with and without the
                       phenome cache over --genomes N (default 16) raced genomes, --rounds R
                       (default 2) interleaved; --checkpoint FILE: the genomes of a training
                       checkpoint; --workers W: also through a W-worker pool; --no-pool: skip the
                       one-worker round trip (bench/profile-bench.ts)
  --racing             instead: genomes robustly scored per CPU-second, every draw (as when issue 10 was
                       filed: no phenome cache, JS network; and with both) against raced (successive
                       halving) and raced with the stall stop, on one population (the first
                       --genomes (64) of --checkpoint, or mutated copies of NEAT's seed) and a recipe
                       stage (default walker stage 3), and whether each selects the same champion and
                       top tenth as scoring every draw (bench/racing-bench.ts)
  --time-to-walker     instead: run --recipe (default walker_checked) from NEAT's minimal seed for run seeds
                       S..S+N-1 (--first-seed S, default 1; --seeds N, default 3) until the champion
                       first passes the walker criterion,
                       at most --max-minutes (default 30) per seed; prints per seed wall seconds and
                       generations, the success rate and evals/s (--json: seconds, generations and
                       success per seed, success_rate, evals_per_s). The criterion (the project's
                       walker target, >= 15 units in 10 s without falling, from perturbed starts):
                       after each generation the stage's champion, if new, is re-evaluated from
                       --starts (8) starts perturbed by --noise (restNoise 0.01; the same starts for
                       every seed), --check-seconds (10) each, no stall stop or kicks, in its stage's
                       physics; it passes with a mean forward distance >= --distance (15) units per
                       10 s and at most --falls (0) falls (bench/time-to-walker.ts); --save DIR writes
                       each champion that passed as DIR/walker-seed-S.json. A recipe with restarts
                       (e.g. walker_restart) may start a seed over; --json's restarts counts them
  -h, --help           this text

example:
  npx arachne bench --rounds 3 --json
`;

export async function run(argv: string[]): Promise<number> {
  if (printHelp(argv, HELP)) return 0;
  const other = otherBench(argv);
  if (other) return other();
  const args = parseBenchArgs(argv);
  const measured = await measure(args);
  const out = benchReport(measured);
  process.stdout.write(benchTables(measured, out.cpu) + '\n');
  if (args.json) process.stdout.write(JSON.stringify(out) + '\n');
  return 0;
}

/** The benchmarks that are scripts of their own in bench/ (each reads the flags it knows). */
function otherBench(argv: string[]): (() => Promise<number>) | null {
  const without = (flag: string): string[] => argv.filter((a) => a !== flag);
  if (argv.includes('--evolve')) return runEvolve;
  if (argv.includes('--neat')) return async () => (await import('../../bench/neat-bench.js')).run(without('--neat'));
  if (argv.includes('--redis')) return async () => (await import('../../bench/queue-bench.js')).run(argv);
  if (argv.includes('--profile')) return async () => (await import('../../bench/profile-bench.js')).run(without('--profile'));
  if (argv.includes('--time-to-walker')) return async () => (await import('../../bench/time-to-walker.js')).run(without('--time-to-walker'));
  if (argv.includes('--racing')) return async () => (await import('../../bench/racing-bench.js')).run(without('--racing'));
  return null;
}

/** bench/evolve-bench.ts is a script: importing it runs it (it reads --json from process.argv, which still holds ours). */
async function runEvolve(): Promise<number> {
  await import('../../bench/evolve-bench.js');
  return typeof process.exitCode === 'number' ? process.exitCode : 0;
}

interface BenchArgs {
  ticks: number;
  rounds: number;
  parallelRounds: number;
  maxWorkers: number;
  json: boolean;
  noNative: boolean;
  noStock: boolean;
}

/** The physics benchmark's flags, all checked before any engine is loaded. */
function parseBenchArgs(argv: string[]): BenchArgs {
  const { values } = parseArgs({
    args: argv,
    options: {
      ticks: { type: 'string', default: '1200' },
      rounds: { type: 'string', default: '5' },
      'parallel-rounds': { type: 'string', default: '3' },
      'max-workers': { type: 'string' },
      json: { type: 'boolean', default: false },
      'no-native': { type: 'boolean', default: false },
      'no-stock': { type: 'boolean', default: false },
    },
  });
  const ticks = Number(values.ticks);
  const rounds = Number(values.rounds);
  if (!(Number.isInteger(ticks) && ticks > 0 && ticks <= 1e6)) throw new Error('--ticks must be an integer in [1, 1000000]');
  if (!(Number.isInteger(rounds) && rounds > 0 && rounds <= 100)) throw new Error('--rounds must be an integer in [1, 100]');
  const maxWorkers = values['max-workers'] !== undefined ? Number(values['max-workers']) : availableParallelism();
  if (!(Number.isInteger(maxWorkers) && maxWorkers > 0 && maxWorkers <= 256)) throw new Error('--max-workers must be a positive integer');
  const parallelRounds = Number(values['parallel-rounds']);
  if (!(Number.isInteger(parallelRounds) && parallelRounds > 0 && parallelRounds <= 100)) throw new Error('--parallel-rounds must be an integer in [1, 100]');
  return { ticks, rounds, parallelRounds, maxWorkers, json: values.json, noNative: values['no-native'], noStock: values['no-stock'] };
}

/** The work: every engine loaded, warmed up and timed in rounds, then the worker counts; progress on stderr. */
async function measure(args: BenchArgs): Promise<BenchMeasured> {
  const log = (s: string): void => void process.stderr.write(s + '\n');
  const loadBefore = loadavg()[0];
  const engines = await loadEngines(args, log);
  await warmUp(engines);
  const series = await timeEngines(engines, args.ticks, args.rounds, log);
  const parallel = await timeParallel(args.maxWorkers, args.parallelRounds, args.ticks, log);
  return {
    ticks: args.ticks, rounds: args.rounds, maxWorkers: args.maxWorkers,
    engines: series, nativeSkipped: engines.nativeSkipped, parallel, load: [loadBefore, loadavg()[0]],
  };
}

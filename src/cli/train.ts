/**
 * `arachne train --task stand|walk|turn_left|turn_right|stand_after_walk|walk_after_stand|walk_steer|stop_after_walk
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
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import cliProgress from 'cli-progress';
import type { Trainer } from '../evolve/train/trainer.js';
import { TASKS } from '../evolve/episode/tasks.js';
import { DEFAULT_LEAD_SECONDS } from '../evolve/episode/lead.js';
import { SerialEvaluator, type Evaluator } from '../evolve/train/evaluator.js';
import { createNodePool } from '../workers/node-pool.js';
import { loadAmmoNode } from '../sim/load-ammo-node.js';
import { printHelp, simOverridesArg } from './args.js';
import { IO_SCHEMES } from '../evolve/episode/controller-kinds.js';
import { AGGREGATES } from '../evolve/train/robust.js';
import { isRecipeCheckpoint, runRecipe } from './train-recipe.js';
import { openQueueEvaluator } from './queue-evaluator-arg.js';
import { parseTrainArgs, type TrainArgs } from './train-args.js';
import { newTrainer, resumeTrainer } from './train-setup.js';
import { writeOutputs, type TimedRecord } from './train-output.js';

export { simOverridesArg };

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
                        candidate takes over without a reset (lead-in tasks: stand_after_walk, stop_after_walk,
                        walk_after_stand). Repeat it for a handover pool: each evaluation's lead
                        is drawn uniformly from the files (e.g. a walker trained to take over from
                        the stander and both turners, as a person switches on the page)
  --lead-seconds LO,HI  lead-in seconds, drawn per evaluation (one number: fixed; default ${DEFAULT_LEAD_SECONDS.join(',')})
  --before FILE         a chain of controllers drives before the lead, as a person's earlier keys do:
                        per evaluation --before-count LO,HI steps (default 1,2), each a file of the
                        --before pool (repeat it) for --before-seconds LO,HI (default 1,10)
  --handoff FILE        after every episode FILE's controller takes over without a reset for
                        --handoff-seconds LO,HI (default 3,4), and the fitness is scaled by
                        1 - W + W x min(1, its distance / (V x seconds)), the min term 0 if it
                        falls (--handoff-weight W, default 0.5; --handoff-speed V units/s, default 1):
                        a controller that hands over well. Repeat it for a pool (a mirrored file
                        runs mirrored). --handoff-at LO,HI: the follower takes over that many seconds
                        into the episode, drawn per evaluation (as a person's key holds vary), the
                        candidate then scored per second of its part
  --stall-stop S        walking tasks: end an episode once the sternum moved < 0.1 units over the last
                        S whole seconds (cheap long episodes); replay applies it too
  --sim K=V[,K=V...]    physics overrides, e.g. restNoise=0.05 (perturbed starts)
  --io SCHEME           controller I/O: ${IO_SCHEMES.join(' or ')} (default paper: the original's)
  --soft-start S        blend the controllers' joint commands in over S seconds (0-5) when they
                        take over: from the rest pose at a start, from the previous controller's
                        at a switch (default 0: none); written into the champion files
  --rest-offset S       the controllers' joint outputs are offsets from the rest pose, scaled by S
                        joint half ranges (0.01-1; default: absolute commands); written into the
                        champion files
  --draws K             score each genome over K derived-seed draws (robust scoring, 1-64)
  --aggregate A         with --draws: ${AGGREGATES.join(' or ')} (default lowerHalfMean)
  --fall-factor F       with --draws: a draw in which it fell counts F x its fitness, 0.01-1 (default: 1)
  --no-racing           with --draws: run every draw (no successive-halving racing)
  --kicks N[,S]         N joint-target jolts per episode, of strength S joint half ranges (default 0.5)
  --recipe NAME|FILE    run a training recipe (public/recipes/NAME.json, e.g. walker or tandem) from NEAT's
                        minimal seed through its stages; DIR/stage-K-NAME.json is each stage's champion,
                        DIR/set.json the result as a controller set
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
  if (isRecipeRun(argv)) return runRecipe(argv);
  const args = parseTrainArgs(argv);
  const { trainer, timed } = args.start.kind === 'resume' ? resumeTrainer(args.out, args.start, log) : newTrainer(args.out, args.start, log);
  mkdirSync(args.out, { recursive: true });
  const evaluator = await openEvaluator(args);
  await train(trainer, evaluator, timed, args);
  log(trainer.done ? `done: ${trainer.records.length} generations, champion fitness ${trainer.champion?.fitness.toFixed(4)}` : `stopped at generation ${trainer.generation}; resume with --resume`);
  return 0;
}

/** `--recipe`, or `--resume` of a directory whose checkpoint is a recipe run's: train-recipe.ts runs it. */
function isRecipeRun(argv: string[]): boolean {
  const outAt = argv.indexOf('--out');
  return argv.includes('--recipe') || (argv.includes('--resume') && outAt >= 0 && isRecipeCheckpoint(join(argv[outAt + 1] ?? '', 'checkpoint.json')));
}

/** Where generations are evaluated: a Redis queue, this thread (--workers 1) or a worker pool. */
async function openEvaluator(args: TrainArgs): Promise<Evaluator> {
  if (args.redis !== undefined) return openQueueEvaluator(args.redis, args.queue, log);
  return args.workers === 1 ? new SerialEvaluator(await loadAmmoNode()) : createNodePool(args.workers);
}

/**
 * The work: generations until the run is done or Ctrl-C asks it to stop, the outputs written after
 * each. The evaluator is closed at the end, however it ends.
 */
async function train(trainer: Trainer, evaluator: Evaluator, timed: TimedRecord[], args: TrainArgs): Promise<void> {
  let stopRequested = false;
  const onSigint = (): void => {
    if (stopRequested) process.exit(130);
    stopRequested = true;
    process.stderr.write('\nstopping after this generation (Ctrl-C again to stop now; the last checkpoint is kept)\n');
  };
  process.on('SIGINT', onSigint);
  const size = trainer.config.neat.populationSize;
  const bar = args.quiet ? null : new cliProgress.SingleBar({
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
      writeOutputs(args.out, trainer, timed);
      log(generationLine(timed[timed.length - 1], episodes));
    }
  } finally {
    bar?.stop();
    process.off('SIGINT', onSigint);
    await evaluator.close();
  }
}

function generationLine(r: TimedRecord, episodes: number): string {
  return `gen ${r.generation}: best ${r.best.toFixed(4)} mean ${r.mean.toFixed(4)} species ${r.species} ` +
    `(${episodes} episodes, ${r.evalsPerSecond.toFixed(1)} evals/s, ${r.seconds.toFixed(1)} s)${r.failures ? `, ${r.failures} failed` : ''}`;
}

function log(msg: string): void {
  process.stdout.write(msg + '\n');
}

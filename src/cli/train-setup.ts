/**
 * `arachne train`'s run set-up: the Trainer of a new run (its config from the flags, the lead and
 * init files read and compared with it) or of a resumed one (from DIR/checkpoint.json). Warnings
 * go to `log` as they are found, before any error that comes later.
 */
import { existsSync, readFileSync } from 'node:fs';
import { Trainer, defaultTrainConfig, type TrainConfig, type TrainerCheckpoint } from '../evolve/train/trainer.js';
import { baseTask, isTaskName, takesOverFrom } from '../evolve/episode/tasks.js';
import { validateSimParams, type SimParams } from '../sim/params.js';
import type { GenomeFile } from '../evolve/files/genome-file.js';
import { readGenomeFile } from './genome-io.js';
import type { NewRunArgs, ResumeArgs } from './train-args.js';
import { checkpointPath, readTimedRecords, type TimedRecord } from './train-output.js';

export interface TrainStart {
  trainer: Trainer;
  /** The timed records so far (a resumed run's, from DIR/stats.json). */
  timed: TimedRecord[];
}

type Log = (msg: string) => void;

export function resumeTrainer(out: string, args: ResumeArgs, log: Log): TrainStart {
  const path = checkpointPath(out);
  if (!existsSync(path)) throw new Error(`--resume: no checkpoint at ${path}`);
  const trainer = Trainer.fromCheckpoint(JSON.parse(readFileSync(path, 'utf8')) as TrainerCheckpoint);
  const timed = readTimedRecords(out, trainer.records.length);
  if (args.generations !== undefined && args.generations !== trainer.config.generations) trainer.config.generations = args.generations;
  if (args.ignoredLead) log('--resume: ignoring --lead / --lead-seconds / --handoff; the checkpoint records them');
  if (args.ignoredStallStop) log('--resume: ignoring --stall-stop; the checkpoint records its own');
  log(`resuming ${trainer.config.task} from generation ${trainer.generation} of ${trainer.config.generations}`);
  return { trainer, timed };
}

export function newTrainer(out: string, args: NewRunArgs, log: Log): TrainStart {
  const config = newRunConfig(args, log);
  if (existsSync(checkpointPath(out))) throw new Error(`${checkpointPath(out)} exists: pass --resume to continue that run, or choose another --out`);
  return { trainer: Trainer.create(config), timed: [] };
}

/** The config of a new run: the task's defaults with the flags, then --sim, --lead's and --init's files. */
function newRunConfig(args: NewRunArgs, log: Log): TrainConfig {
  const { task } = args;
  const leadPaths = args.lead?.paths ?? [];
  const leadFiles = leadPaths.map((p) => readGenomeFile(p));
  const config = defaultTrainConfig(task, {
    seed: args.seed,
    generations: args.generations,
    seconds: args.seconds,
    populationSize: args.populationSize,
    ...(args.stallSeconds !== undefined ? { stallSeconds: args.stallSeconds } : {}),
    ...(args.lead && leadFiles.length > 0 ? {
      lead: {
        file: leadFiles[0], seconds: args.lead.seconds, path: leadPaths[0],
        ...(leadFiles.length > 1 ? { others: leadFiles.slice(1).map((file, k) => ({ file, path: leadPaths[k + 1] })) } : {}),
        ...(args.lead.before ? {
          before: { pool: args.lead.before.paths.map((path) => ({ file: readGenomeFile(path), path })), count: args.lead.before.count, seconds: args.lead.before.seconds },
        } : {}),
      },
    } : {}),
    ...(args.handoff ? {
      handoff: { pool: args.handoff.paths.map((path) => ({ file: readGenomeFile(path), path })), seconds: args.handoff.seconds, weight: args.handoff.weight, speed: args.handoff.speed, ...(args.handoff.at ? { at: args.handoff.at } : {}) },
    } : {}),
    ...(args.io !== undefined ? { io: args.io } : {}),
    ...(args.softStart ? { softStart: args.softStart } : {}),
    ...(args.restOffset ? { restOffset: args.restOffset } : {}),
    ...(args.robust !== undefined ? { robust: args.robust } : {}),
    ...(args.kicks !== undefined ? { kicks: args.kicks } : {}),
  });
  if (args.sim !== undefined) config.sim = { ...config.sim, ...args.sim };
  const simCheck = validateSimParams(config.sim);
  if (!simCheck.ok) throw new Error(`--sim: ${simCheck.errors.join('; ')}`);
  if (leadFiles.length > 0) warnAboutLeads(task, simCheck.params, leadFiles, leadPaths, log);
  else if (takesOverFrom(task) !== null) log(`warning: ${task} without --lead starts from the prepared pose (no handover)`);
  if (args.init !== undefined) {
    const initFile = readGenomeFile(args.init);
    if (JSON.stringify(initFile.substrate) !== JSON.stringify(config.substrate)) {
      log(`warning: ${args.init} was decoded on another substrate; its CPPN will be decoded on this task's`);
    }
    config.initialGenome = initFile.cppn.genome;
  }
  return config;
}

/** Leads run in this run's physics, and a stander usually follows a walker (and the other way round). */
function warnAboutLeads(task: TrainConfig['task'], sim: SimParams, leadFiles: GenomeFile[], leadPaths: string[], log: Log): void {
  leadFiles.forEach((f, k) => {
    const theirs = validateSimParams(f.params.sim);
    if (theirs.ok && JSON.stringify(sim) !== JSON.stringify(theirs.params)) {
      log(`warning: ${leadPaths[k]} records different sim params; the lead runs in this run's physics`);
    }
  });
  const want = baseTask(task) === 'stand' ? 'walk' : baseTask(task) === 'walk' ? 'stand' : null;
  const lead = leadFiles[0];
  if (leadFiles.length === 1 && want && isTaskName(lead.task) && baseTask(lead.task) !== want) log(`warning: --lead is a ${lead.task} controller; ${task} usually follows a ${want} controller`);
}

/**
 * `arachne replay FILE [--seconds T] [--seed S] [--json]`: runs a genome file
 * headless and prints task, fitness, distance, fell, fell_at and the final
 * state hash. By default it uses the evaluation seed and episode length the
 * file records, so a champion replays to exactly its recorded fitness.
 * `--gain G` / `--masses paper|original` / `--sim key=value,...` override the file's physics (to compare,
 * e.g. `--sim restNoise=0.05` for a perturbed start).
 *
 * A champion trained with a lead-in embeds its lead (genome file field `lead`), and replay runs
 * it for the recorded lead-in seconds before handing over, so the fitness is reproduced with no
 * extra flag. `--lead FILE` puts another lead controller in front (any genome file);
 * `--lead-seconds S` changes the lead-in (default: the recorded one, else drawn from the seed in
 * 2-5 s); `--no-lead` runs the candidate alone from the prepared pose. A recorded chain of
 * controllers before the lead (`lead.before`) runs as recorded, before the recorded lead only.
 *
 * `--trace FILE.csv` writes the sternum at every control tick of the candidate: t (s), x, y
 * (height), z (forward), upright (world y of its up axis) and fell (0/1). The JSON output's
 * `distance_per_10s` is the forward distance in each whole 10 s of the candidate's control.
 *
 * `--stall-stop S` (default: the file's `provenance.stallSeconds`, 0 = off) ends the episode once
 * the spider stalls, as training did; the output then says when (`stalled_at`).
 *
 * The disturbances a file records (`provenance.kicks`) are replayed too; `--no-kicks` leaves them out.
 *
 * `--rules N|current` scores with another task-rules version (tasks.ts) than the one the file
 * records (`fitness.rules`): e.g. a session-1 file under today's leap rule. `--math native|portable|current`
 * likewise picks the math rule (src/core/det-math.ts) other than the file's `fitness.math`.
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../sim/load-ammo-node.js';
import { POSE_FLOATS, upAxisY, type SpiderWorld } from '../sim/world.js';
import { TASKS, TASK_RULES, TASK_RULES_VERSIONS, isTaskName, isTaskRules } from '../evolve/episode/tasks.js';
import type { AmmoModule } from '../sim/ammo-types.js';
import { EvalContext, type EvalRequest, type EvalResult } from '../evolve/train/eval-context.js';
import type { GenomeFile } from '../evolve/files/genome-file.js';
import { fileRequest } from '../evolve/train/file-request.js';
import { readGenomeFile, writeFileAtomic } from './genome-io.js';
import { printHelp, simOverridesArg } from './args.js';
import { DEFAULT_LEAD_SECONDS, MAX_LEAD_SECONDS } from '../evolve/episode/lead.js';
import { MATH_RULE, MATH_RULES, isMathRule } from '../core/det-math.js';

const HELP = `usage: arachne replay FILE [--seconds T] [--seed S] [--task TASK] [--rules N|current] [--math RULE] [options] [--json]

Runs a genome file headless and prints its task, fitness (and the recorded one), distance, fall and
the final state hash. By default it uses what the file records (physics, evaluation seed, episode
length, task rules, math rule, stall stop, lead-in, kicks), so a champion replays to exactly its recorded fitness.

options:
  --seconds T           control seconds, (0, 3600] (default: the recorded episode length)
  --seed S              evaluation seed (default: the recorded one)
  --task TASK           score on another task: ${TASKS.join(', ')}
  --rules N|current     task-rules version ${TASK_RULES_VERSIONS.join(', ')} or current (default: the file's fitness.rules)
  --math RULE           ${MATH_RULES.join(' | ')} | current: transcendental math (default: the file's fitness.math;
                        native, Node's Math, for files from before the field)
  --gain G              motor gain override (1/s)
  --masses M            mass preset override: paper or original
  --sim K=V[,K=V...]    physics overrides on top of the file's, e.g. restNoise=0.05 (a perturbed start)
  --stall-stop S        end the episode once the spider stalls for S whole seconds, 0-3600 (0: off;
                        default: the file's provenance.stallSeconds)
  --lead FILE           put FILE's controller in front for the lead-in (default: the recorded lead)
  --lead-seconds S      lead-in seconds, 0-${MAX_LEAD_SECONDS} (default: the recorded one, else drawn from the seed
                        in ${DEFAULT_LEAD_SECONDS.join('-')} s)
  --no-lead             run the candidate alone from the prepared pose
  --no-handoff          leave out the recorded follower after the candidate (its own fitness)
  --no-kicks            leave out the disturbances the file records
  --trace OUT.csv       the sternum at every control tick: t, x, y (height), z (forward), upright, fell
  --json                one line of JSON (with distance_per_10s: forward distance per whole 10 s)
  -h, --help            this text

example:
  npx arachne replay public/genomes/arachne-walker.json --seconds 60 --json
`;

export async function run(argv: string[]): Promise<number> {
  if (printHelp(argv, HELP)) return 0;
  const args = parseReplayArgs(argv);
  const done = replay(args, await loadAmmoNode());
  if (args.trace !== undefined) writeFileAtomic(args.trace, done.trace.csv());
  const out = report(args, done);
  process.stdout.write(args.json ? JSON.stringify(out) + '\n' : summary(out));
  return 0;
}

/** A replay as the command line asks for it. */
interface ReplayArgs {
  path: string;
  file: GenomeFile;
  /** --lead FILE's path, when another lead controller was given. */
  leadPath?: string;
  request: EvalRequest;
  trace?: string;
  json: boolean;
}

/** Parsing: flags checked with the command line's messages, then the file's request with them. */
function parseReplayArgs(argv: string[]): ReplayArgs {
  const { values, positionals } = parseArgs({
    args: argv,
    allowPositionals: true,
    options: {
      seconds: { type: 'string' },
      seed: { type: 'string' },
      task: { type: 'string' },
      gain: { type: 'string' },
      masses: { type: 'string' },
      lead: { type: 'string' },
      'lead-seconds': { type: 'string' },
      'no-lead': { type: 'boolean', default: false },
      json: { type: 'boolean', default: false },
      trace: { type: 'string' },
      rules: { type: 'string' },
      math: { type: 'string' },
      'stall-stop': { type: 'string' },
      sim: { type: 'string' },
      'no-kicks': { type: 'boolean', default: false },
      'no-handoff': { type: 'boolean', default: false },
    },
  });
  const path = positionals[0];
  if (!path) throw new Error('usage: arachne replay FILE [--seconds T] [--seed S] [--task walk|stand|...] [--json]');
  const file = readGenomeFile(path);
  const task = values.task ?? file.task;
  if (!isTaskName(task)) throw new Error(`cannot replay task ${task}`);
  const sim: Record<string, unknown> = {};
  if (values.gain !== undefined) sim.motorGain = Number(values.gain);
  if (values.masses !== undefined) sim.massPreset = values.masses;
  if (values.sim !== undefined) Object.assign(sim, simOverridesArg(values.sim));
  const seconds = values.seconds !== undefined ? Number(values.seconds) : undefined;
  if (seconds !== undefined && !(seconds > 0 && seconds <= 3600)) throw new Error('--seconds must be in (0, 3600]');
  const seed = values.seed !== undefined ? Number(values.seed) : undefined;
  const rules = values.rules === undefined ? undefined : values.rules === 'current' ? TASK_RULES : Number(values.rules);
  if (rules !== undefined && !isTaskRules(rules)) throw new Error(`--rules must be current or one of ${TASK_RULES_VERSIONS.join(', ')}`);
  const math = values.math === undefined ? undefined : values.math === 'current' ? MATH_RULE : values.math;
  if (math !== undefined && !isMathRule(math)) throw new Error(`--math must be current or one of ${MATH_RULES.join(', ')}`);
  const stallSeconds = values['stall-stop'] !== undefined ? Number(values['stall-stop']) : undefined;
  if (stallSeconds !== undefined && !(Number.isInteger(stallSeconds) && stallSeconds >= 0 && stallSeconds <= 3600)) throw new Error('--stall-stop must be whole seconds in [0, 3600] (0: off)');
  if (values['no-lead'] && (values.lead !== undefined || values['lead-seconds'] !== undefined)) throw new Error('--no-lead contradicts --lead / --lead-seconds');
  const leadFile = values.lead !== undefined ? readGenomeFile(values.lead) : undefined;
  const leadSeconds = values['lead-seconds'] !== undefined ? Number(values['lead-seconds']) : undefined;
  if (leadSeconds !== undefined && !leadFile && !file.lead) throw new Error(`--lead-seconds: ${path} records no lead; pass --lead FILE`);
  if (leadSeconds !== undefined && !(leadSeconds >= 0 && leadSeconds <= MAX_LEAD_SECONDS)) throw new Error(`--lead-seconds must be in [0, ${MAX_LEAD_SECONDS}]`);
  let request: EvalRequest;
  try {
    request = fileRequest(file, {
      task, sim, seconds, seed, rules, math, stallSeconds, leadSeconds,
      ...(values['no-lead'] ? { lead: null } : leadFile ? { lead: leadFile } : {}),
      ...(values['no-kicks'] ? { kicks: null } : {}),
      ...(values['no-handoff'] ? { handoff: null } : {}),
    });
  } catch (err) {
    throw new Error(`${path}: ${(err as Error).message}`);
  }
  return {
    path, file, request, json: values.json,
    ...(leadFile ? { leadPath: values.lead } : {}),
    ...(values.trace !== undefined ? { trace: values.trace } : {}),
  };
}

interface Replayed {
  result: EvalResult;
  trace: TickTrace;
  wallSeconds: number;
}

/** The work: one evaluation of the request, watched tick by tick. */
function replay(args: ReplayArgs, ammo: AmmoModule): Replayed {
  const ctx = new EvalContext(ammo);
  try {
    const t0 = performance.now();
    const trace = new TickTrace(args.trace !== undefined);
    const result = ctx.evaluate(args.request, trace.onTick);
    // A physics blow-up is a result (nan: true); anything else that failed is an error here.
    if (result.error && !result.nan) throw new Error(`${args.path}: ${result.error}`);
    return { result, trace, wallSeconds: (performance.now() - t0) / 1000 };
  } finally {
    ctx.dispose();
  }
}

/** The output: what --json prints, field by field. */
function report(args: ReplayArgs, { result: r, trace, wallSeconds }: Replayed) {
  const req = args.request;
  const stall = req.stallSeconds ?? 0;
  return {
    task: req.task,
    fitness: r.fitness,
    recorded_fitness: args.file.fitness.value,
    rules: req.rules,
    math: req.math,
    terms: r.terms,
    distance: r.distance,
    distance_per_10s: trace.per10s,
    fell: r.fell,
    fell_at: r.fellAt,
    touched_at: trace.touchedAt(),
    ...(stall > 0 ? { stall_stop: stall, stalled_at: r.terms.stalledAt >= 0 ? r.terms.stalledAt : null } : {}),
    seconds: req.seconds,
    seed: req.seed,
    ...(req.lead ? { lead: args.leadPath ?? 'recorded', lead_seconds: r.terms.leadSeconds, lead_fell: r.terms.leadFell === 1 } : {}),
    ...(req.handoff ? { handoff_seconds: r.terms.handoffSeconds, handoff_distance: r.terms.handoffDistance, handoff_fell: r.terms.handoffFell === 1 } : {}),
    // A recorded chain before the lead (lead.before) runs as recorded; lead_seconds covers it too.
    ...(req.lead?.before?.length ? { lead_before: req.lead.before.length } : {}),
    nan: r.nan,
    hash: r.hash,
    wall_seconds: Math.round(wallSeconds * 1000) / 1000,
  };
}

/** The output without --json: one line. */
function summary(out: ReturnType<typeof report>): string {
  return `${out.task}: fitness ${out.fitness.toFixed(4)} (recorded ${out.recorded_fitness.toFixed(4)}), distance ${out.distance.toFixed(3)}, ` +
    `fell ${out.fell ? `at ${out.fell_at?.toFixed(2)} s` : 'no'}${out.lead_seconds !== undefined ? `, after a ${out.lead_seconds.toFixed(3)} s lead-in` : ''}, hash ${out.hash}\n`;
}

/**
 * What replay watches tick by tick (EvalContext's onTick): the sternum per control tick for
 * --trace, the forward distance per whole 10 s of the candidate's control (a gait that stops
 * shows as a tail of ~0s), and when a vital part first touched the ground.
 */
class TickTrace {
  readonly per10s: number[] = [];
  private readonly rows: string[] = ['t,x,y,z,upright,fell'];
  private ticks = 0;
  private zMark = NaN;
  private world: SpiderWorld | null = null;
  /** Control ticks before the candidate's first (the lead-in's). */
  private leadTicks = 0;

  constructor(private readonly recordRows: boolean) {}

  readonly onTick = (w: SpiderWorld): void => {
    const s = w.model.sternum * POSE_FLOATS;
    const p = w.poses;
    const hz = w.params.controlHz;
    if (this.ticks === 0) {
      this.zMark = p[s + 2];
      this.world = w;
      this.leadTicks = w.controlTicks - 1;
    }
    this.ticks++;
    if (this.ticks % (10 * hz) === 0) { this.per10s.push(p[s + 2] - this.zMark); this.zMark = p[s + 2]; }
    if (!this.recordRows) return;
    const up = upAxisY(p[s + 3], p[s + 4], p[s + 5], p[s + 6]);
    this.rows.push(`${(this.rows.length / hz).toFixed(4)},${p[s].toFixed(4)},${p[s + 1].toFixed(4)},${p[s + 2].toFixed(4)},${up.toFixed(4)},${w.fell ? 1 : 0}`);
  };

  /** Seconds into the candidate's control of the first vital contact, as the episode counts it (null: none). */
  touchedAt(): number | null {
    const w = this.world;
    if (!w || w.touchedAtTick < this.leadTicks) return null;
    return (w.touchedAtTick - this.leadTicks) / w.params.controlHz;
  }

  csv(): string { return this.rows.join('\n') + '\n'; }
}

/**
 * `arachne drive`: plays what a person does at the page's Drive tab, headless, with the page's
 * controllers, physics and switching (src/evolve/drive/drive-session.ts), and reports falls, stalls,
 * stop / start times and turn rates (src/evolve/drive/drive-metrics.ts).
 */
import { parseArgs } from 'node:util';
import { readFileSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { loadAmmoNode } from '../sim/load-ammo-node.js';
import { SpiderWorld } from '../sim/world.js';
import { parseControllerSet, restSlots, setEntries, type SetSlot } from '../evolve/drive/controller-set.js';
import { DriveSession, driveControllers, drivePhysics, playSchedule, sessionSeeds, withRestSlots, type NamedGenome } from '../evolve/drive/drive-session.js';
import type { DriverController } from '../evolve/episode/driver.js';
import type { SpiderModel } from '../sim/model.js';
import { parseKeySchedule, randomSchedule, type Hold } from '../evolve/drive/drive-schedule.js';
import { sessionMetrics, summarize, type SessionMetrics } from '../evolve/drive/drive-metrics.js';
import { baseTask, isTaskName } from '../evolve/episode/tasks.js';
import { transitionText, type Transition } from '../evolve/drive/transitions.js';
import { steeringText, type Steering } from '../evolve/drive/steering.js';
import { readGenomeFile } from './genome-io.js';
import { intArg, numArg } from './args.js';

export const DEFAULT_SET = fileURLToPath(new URL('../../public/genomes/default-set.json', import.meta.url));

const HELP = `usage: arachne drive (--keys SCHEDULE | --random N --minutes M) [--seed S] [--set FILE] [--direct] [--json]

Plays keys on the page's controllers, as a person at the Drive tab would, and reports what they
would notice. The page switches on key-down and a switch holds until the next key, so "none"
(no key) keeps the running controller; W walk, S stand, A turn_left, D turn_right, R rest pose.
Each session starts from a fresh world holding the rest pose; the keys begin after its 1 s
preparation.

options:
  --keys SCHEDULE   one session: KEY:SECONDS,... e.g. "W:6,S:5,W:60,A:4,D:4,none:2"
  --random N        N sessions of random holds: keys uniform over W, S, A, D, none; each held
                    uniform 0.5-20 s (the last one cut to end the session on time)
  --minutes M       length of each random session (minutes)
  --seed S          run seed (default 1): session i resets its world with deriveSeed(S, i, 1)
                    and draws its schedule from deriveSeed(S, i, 2); the same command gives the
                    same figures
  --set FILE        a controller set (format "arachne-controller-set"); default: the page's,
                    public/genomes/default-set.json
  --direct          ignore the set's transitions (bridged switches: a key asking for B while A
                    runs first runs the bridge's controller for its seconds); every switch direct
  --json            after the table, one line of JSON: falls, stalls, stop_time_p50/p95 (after
                    S, until speed < 0.1), start_time_p50/p95 (after W, until speed > 1.5),
                    stop_distance_p50/p95 (units slid from S to the stop), turn_rate_left/right
                    (rad/s while the turner runs), settled_speed_p50/p95
                    (the largest speed 3 s or more into a stand held 5 s or more: how still it
                    stays once stopped), their event counts,
                    unreached counts and lower_bounds (percentiles an unreached event may hold
                    down: an unreached time counts as its hold's length), falls_by_controller,
                    falls_after_switch (within 2 s of a switch), stalls_after (the controller
                    the walk took over from), transitions (the bridges in force) and rest_slots
                    (the slots whose key holds the rest pose: a set's "stand": "rest")
  --events          after the table, every fall and stall: session, time, the controller running,
                    seconds since it took over, and the one before it (with what really ran
                    last, e.g. a steered walker, and how long that key was in force)
  -h, --help        this text

Times and turn rates follow the keys: a bridged switch is timed from the key press, and a held
turn counts its bridge. A fall names the controller that was running.

A stall is a walk hold of 3 s or more with a 1 s window, 2 s or more after the switch, of mean
speed below 0.5. A fall is SpiderWorld's, then every return of its condition after 1 s clear;
the session goes on after a fall, as the page does.

example:
  npx arachne drive --random 20 --minutes 3 --seed 1 --json
`;

/** What readSet reads: a set's genome files by slot, its physics, bridges, steered turns and the slots that hold the rest pose. */
export interface ReadSet {
  list: NamedGenome[];
  physics: 'training' | 'file';
  transitions: Transition[];
  steering: Steering[];
  rest: SetSlot[];
}

/** A controller set file and the genome files it names (paths relative to it). */
export function readSet(path: string): ReadSet {
  let text: string;
  try {
    text = readFileSync(path, 'utf8');
  } catch (err) {
    throw new Error(`cannot read ${path}: ${(err as Error).message}`);
  }
  let set;
  try {
    set = parseControllerSet(text);
  } catch (err) {
    throw new Error(`${path}: ${(err as Error).message}`);
  }
  const list = setEntries(set).map(({ slot, path: rel }) => {
    const file = readGenomeFile(resolve(dirname(path), rel));
    if (!isTaskName(file.task) || baseTask(file.task) !== slot) process.stderr.write(`warning: ${rel} was trained for ${file.task}, driven as ${slot}\n`);
    return { name: slot, file };
  });
  return { list, physics: set.physics, transitions: set.transitions, steering: set.steering, rest: restSlots(set) };
}

/** A read set's controllers for a DriveSession: its genome files decoded, and its rest-pose slots. */
export function setControllers(set: ReadSet, model: SpiderModel): Map<string, DriverController> {
  return withRestSlots(driveControllers(set.list), set.rest, model);
}

const fmt = (x: number | null, digits = 2): string => (x === null ? '-' : x.toFixed(digits));

function table(rows: { label: string; m: SessionMetrics; fellAt: number | null }[]): string {
  const head = ['session', 'seconds', 'falls', 'first fall', 'stalls', 'stop p50', 'start p50', 'turn L', 'turn R', 'walk speed'];
  const lines = rows.map(({ label, m, fellAt }) => {
    const s = summarize([m]);
    return [label, fmt(s.seconds, 0), String(s.falls), fmt(fellAt, 1), `${s.stalls}/${s.walk_periods}`,
      fmt(s.stop_time_p50), fmt(s.start_time_p50), fmt(s.turn_rate_left), fmt(s.turn_rate_right), fmt(s.walk_speed_mean)];
  });
  const widths = head.map((h, i) => Math.max(h.length, ...lines.map((l) => l[i].length)));
  return [head, ...lines].map((l) => l.map((c, i) => c.padStart(widths[i])).join('  ')).join('\n') + '\n';
}

export async function run(argv: string[]): Promise<number> {
  const { values } = parseArgs({
    args: argv,
    options: {
      keys: { type: 'string' },
      random: { type: 'string' },
      minutes: { type: 'string' },
      seed: { type: 'string', default: '1' },
      set: { type: 'string' },
      json: { type: 'boolean', default: false },
      events: { type: 'boolean', default: false },
      direct: { type: 'boolean', default: false },
      help: { type: 'boolean', short: 'h', default: false },
    },
  });
  if (values.help) {
    process.stdout.write(HELP);
    return 0;
  }
  if ((values.keys === undefined) === (values.random === undefined)) throw new Error('drive: give either --keys SCHEDULE or --random N --minutes M (see arachne drive --help)');
  if (values.keys !== undefined && values.minutes !== undefined) throw new Error('drive: --minutes goes with --random; a --keys schedule has its own length');
  const seed = intArg('seed', values.seed, 0, 0xffffffff);
  let schedules: (index: number) => Hold[];
  let count = 1;
  if (values.keys !== undefined) {
    const holds = parseKeySchedule(values.keys);
    schedules = () => holds;
  } else {
    count = intArg('random', values.random, 1, 1000);
    if (values.minutes === undefined) throw new Error('drive: --random needs --minutes M');
    const seconds = numArg('minutes', values.minutes, 1 / 60, 60) * 60;
    schedules = (i) => randomSchedule(sessionSeeds(seed, i).schedule, seconds);
  }
  const setPath = values.set ?? DEFAULT_SET;
  const set = readSet(setPath);
  const { list, physics, transitions: setTransitions, steering } = set;
  const transitions = values.direct ? [] : setTransitions;
  for (const t of transitions) process.stderr.write(`bridge: ${transitionText(t)}\n`);
  for (const s of steering) process.stderr.write(`steering: ${steeringText(s)}\n`);
  for (const slot of set.rest) process.stderr.write(`${slot}: the rest pose\n`);
  const ammo = await loadAmmoNode();
  const world = new SpiderWorld(ammo, drivePhysics(list, physics));
  try {
    // Decoded once: a substrate network keeps no state between ticks, and the page too keeps them across resets.
    const session = new DriveSession(world, setControllers(set, world.model), transitions, steering);
    const rows: { label: string; m: SessionMetrics; fellAt: number | null }[] = [];
    let nanRestarts = 0;
    let fallen = 0;
    for (let i = 0; i < count; i++) {
      const r = playSchedule(session, schedules(i), sessionSeeds(seed, i).reset);
      rows.push({ label: String(i), m: sessionMetrics(r.trace), fellAt: r.fellAt });
      nanRestarts += r.nanRestarts;
      if (r.fell) fallen++;
      if (count > 1) process.stderr.write(`session ${i + 1}/${count} done\n`);
    }
    const ms = rows.map((r) => r.m);
    process.stdout.write(table(count > 1 ? [...rows, { label: 'all', m: pooled(ms), fellAt: null }] : rows));
    if (values.events) process.stdout.write(eventList(rows));
    if (values.json) {
      const out = { ...summarize(ms), sessions_fallen: fallen, nan_restarts: nanRestarts, seed, set: values.set ?? 'public/genomes/default-set.json', physics, transitions: transitions.map(transitionText), steering: steering.map(steeringText), rest_slots: set.rest, schedule: values.keys ?? `random ${count} x ${values.minutes} min` };
      process.stdout.write(JSON.stringify(out) + '\n');
    }
    return 0;
  } finally {
    world.dispose();
  }
}

/** Every fall and stall, one line each: where it happened and what had just been switched from. */
function eventList(rows: readonly { label: string; m: SessionMetrics }[]): string {
  const lines = ['session  time (s)  event  controller   since switch (s)  after'];
  for (const r of rows) {
    for (const e of r.m.events) {
      const after = !e.from ? '(start)' : `${e.fromRan && e.fromRan !== e.from ? `${e.from} (ran ${e.fromRan})` : e.from}${e.fromSeconds !== undefined ? `, held ${e.fromSeconds.toFixed(1)} s` : ''}`;
      lines.push(`${r.label.padStart(7)}  ${e.at.toFixed(1).padStart(8)}  ${e.kind.padEnd(5)}  ${e.controller.padEnd(11)}  ${e.sinceSwitch.toFixed(2).padStart(16)}  ${after}`);
    }
  }
  return lines.length > 1 ? lines.join('\n') + '\n' : 'no falls and no stalls\n';
}

/** All sessions' metrics as one (for the table's total row; summarize pools them the same way). */
function pooled(ms: readonly SessionMetrics[]): SessionMetrics {
  const add = (f: (m: SessionMetrics) => number) => ms.reduce((a, m) => a + f(m), 0);
  return {
    seconds: add((m) => m.seconds), falls: add((m) => m.falls), stalls: add((m) => m.stalls), walkPeriods: add((m) => m.walkPeriods),
    stops: ms.flatMap((m) => m.stops), stopDistances: ms.flatMap((m) => m.stopDistances), starts: ms.flatMap((m) => m.starts), settled: ms.flatMap((m) => m.settled),
    turnLeft: { radians: add((m) => m.turnLeft.radians), seconds: add((m) => m.turnLeft.seconds) },
    turnRight: { radians: add((m) => m.turnRight.radians), seconds: add((m) => m.turnRight.seconds) },
    walkTicks: add((m) => m.walkTicks), walkSpeedSum: add((m) => m.walkSpeedSum),
    events: ms.flatMap((m) => m.events),
  };
}

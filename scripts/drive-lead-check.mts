/**
 * Session 10 (issue 9): the drive test (20 random 3-minute sessions, as `arachne drive --random 20
 * --minutes 3 --seed S`) with A and D holding the walker's heading input at --left / --right rad
 * instead of the set's own turns; prints the summary's main figures as JSON.
 *   npx tsx scripts/drive-lead-check.mts [--set public/genomes/default-set.json] --left 2.5 --right 1.5 [--seed 1]
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { readSet, setControllers } from '../src/cli/drive.js';
import { DriveSession, drivePhysics, playSchedule, sessionSeeds } from '../src/evolve/drive/drive-session.js';
import { randomSchedule } from '../src/evolve/drive/drive-schedule.js';
import { sessionMetrics, summarize } from '../src/evolve/drive/drive-metrics.js';
import type { DriverController } from '../src/evolve/episode/driver.js';
const { values } = parseArgs({ options: { set: { type: 'string', default: 'public/genomes/default-set.json' }, left: { type: 'string', default: '3' }, right: { type: 'string', default: '1.5' }, seed: { type: 'string', default: '1' }, n: { type: 'string', default: '20' } } });
const set = readSet(values.set);
const { list, physics } = set;
const world = new SpiderWorld(await loadAmmoNode(), drivePhysics(list, physics));
const base = setControllers(set, world.model);
const walk = base.get('walk')!;
// As a set's steering by a held lead does it (ControlLoop's lead), on the walker's own phenome.
const held = (lead: number): DriverController => ({ ...walk, lead });
const all = new Map(base);
all.set('turn_left', held(Number(values.left)));
all.set('turn_right', held(-Number(values.right)));
const session = new DriveSession(world, all);
const seed = Number(values.seed);
const ms = [];
for (let i = 0; i < Number(values.n); i++) ms.push(sessionMetrics(playSchedule(session, randomSchedule(sessionSeeds(seed, i).schedule, 180), sessionSeeds(seed, i).reset).trace));
const s = summarize(ms) as Record<string, unknown>;
console.log(JSON.stringify({ left: values.left, right: values.right, seed, falls: s.falls, stalls: s.stalls, stop: [s.stop_time_p50, s.stop_time_p95], start: [s.start_time_p50, s.start_time_p95], turn: [s.turn_rate_left, s.turn_rate_right], fbc: s.falls_by_controller, sa: s.stalls_after }));
world.dispose();

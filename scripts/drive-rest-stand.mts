/**
 * A probe (session 21, issue 9): `arachne drive --random N --minutes M --seed S --json` with the set's
 * stander replaced by the built-in rest pose (S holds the rest angles), and optionally without the
 * set's bridges, to see what the rest pose would give a person as the stand controller.
 * --phase P (session 22) replaces the bridges by one tick of the rest pose from stand to walk that sets
 * the walker's clock to phase P: with the rest pose as the stand, the walker takes over at once, at P.
 *   npx tsx scripts/drive-rest-stand.mts [--set FILE] [--random 20] [--minutes 3] [--seed 1] [--direct | --phase P]
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { DriveSession, drivePhysics, playSchedule, sessionSeeds } from '../src/evolve/drive/drive-session.js';
import { randomSchedule } from '../src/evolve/drive/drive-schedule.js';
import { sessionMetrics, summarize } from '../src/evolve/drive/drive-metrics.js';
import { restController } from '../src/evolve/episode/rest-phenome.js';
import { DEFAULT_SET, readSet, setControllers } from '../src/cli/drive.js';
import type { Transition } from '../src/evolve/drive/transitions.js';

const { values } = parseArgs({ options: { set: { type: 'string' }, random: { type: 'string', default: '20' }, minutes: { type: 'string', default: '3' }, seed: { type: 'string', default: '1' }, direct: { type: 'boolean', default: false }, phase: { type: 'string' } } });
const set = readSet(values.set ?? DEFAULT_SET);
const { list, physics, transitions, steering } = set;
const world = new SpiderWorld(await loadAmmoNode(), drivePhysics(list, physics));
const controllers = setControllers(set, world.model);
controllers.set('stand', restController(world.model));
const phase = values.phase === undefined ? undefined : Number(values.phase);
const bridges: Transition[] = phase !== undefined ? [{ from: 'stand', to: 'walk', via: 'rest', seconds: 1 / world.params.controlHz, phase }] : values.direct ? [] : transitions;
const session = new DriveSession(world, controllers, bridges, steering);
const seed = Number(values.seed);
const ms = [];
for (let i = 0; i < Number(values.random); i++) {
  ms.push(sessionMetrics(playSchedule(session, randomSchedule(sessionSeeds(seed, i).schedule, Number(values.minutes) * 60), sessionSeeds(seed, i).reset).trace));
}
world.dispose();
process.stdout.write(JSON.stringify({ ...summarize(ms), seed, stand: 'rest', direct: values.direct, phase }) + '\n');

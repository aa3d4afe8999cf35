/**
 * A probe (session 21, issue 9): `arachne drive --random N --minutes M --seed S --json` with the set's
 * stander replaced by the built-in rest pose (S holds the rest angles), and optionally without the
 * set's bridges, to see what the rest pose would give a person as the stand controller.
 *   npx tsx scripts/drive-rest-stand.mts [--set FILE] [--random 20] [--minutes 3] [--seed 1] [--direct]
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { DriveSession, driveControllers, drivePhysics, playSchedule, sessionSeeds } from '../src/evolve/drive/drive-session.js';
import { randomSchedule } from '../src/evolve/drive/drive-schedule.js';
import { sessionMetrics, summarize } from '../src/evolve/drive/drive-metrics.js';
import { restPhenome } from '../src/evolve/episode/rest-phenome.js';
import { DEFAULT_SET, readSet } from '../src/cli/drive.js';

const { values } = parseArgs({ options: { set: { type: 'string' }, random: { type: 'string', default: '20' }, minutes: { type: 'string', default: '3' }, seed: { type: 'string', default: '1' }, direct: { type: 'boolean', default: false } } });
const { list, physics, transitions, steering } = readSet(values.set ?? DEFAULT_SET);
const world = new SpiderWorld(await loadAmmoNode(), drivePhysics(list, physics));
const controllers = driveControllers(list);
controllers.set('stand', { phenome: restPhenome(world.model), oscillator: 'constant' });
const session = new DriveSession(world, controllers, values.direct ? [] : transitions, steering);
const seed = Number(values.seed);
const ms = [];
for (let i = 0; i < Number(values.random); i++) {
  ms.push(sessionMetrics(playSchedule(session, randomSchedule(sessionSeeds(seed, i).schedule, Number(values.minutes) * 60), sessionSeeds(seed, i).reset).trace));
}
world.dispose();
process.stdout.write(JSON.stringify({ ...summarize(ms), seed, stand: 'rest', direct: values.direct }) + '\n');

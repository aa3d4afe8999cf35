/**
 * One drive-test session, up close: plays session I of `arachne drive --random N --minutes M --seed S`
 * (the same schedule and start, the default set or --set) and prints the keys held around a time
 * window, then the speed (units/s) and heading (rad) every 0.25 s in it. For looking at a stall or a
 * fall the drive test's --events lists (session 24: seed 7's session 1, a stall 2.3 s after W that
 * followed 12 s of a steered left turn, is the walker veering right at about 0.5 rad/s as it slows).
 *   npx tsx scripts/session-trace.mts --seed 7 --session 1 --from 55 --to 75 [--set FILE] [--minutes 3]
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { DriveSession, drivePhysics, playSchedule, sessionSeeds } from '../src/evolve/drive/drive-session.js';
import { randomSchedule } from '../src/evolve/drive/drive-schedule.js';
import { DEFAULT_SET, readSet, setControllers } from '../src/cli/drive.js';

const { values } = parseArgs({
  options: {
    set: { type: 'string' }, seed: { type: 'string', default: '1' }, session: { type: 'string', default: '0' },
    minutes: { type: 'string', default: '3' }, from: { type: 'string', default: '0' }, to: { type: 'string', default: '20' },
  },
});
const set = readSet(values.set ?? DEFAULT_SET);
const world = new SpiderWorld(await loadAmmoNode(), drivePhysics(set.list, set.physics));
const session = new DriveSession(world, setControllers(set, world.model), set.transitions, set.steering);
const [seed, i, from, to] = [values.seed, values.session, values.from, values.to].map(Number);
const seeds = sessionSeeds(seed, i);
const schedule = randomSchedule(seeds.schedule, Number(values.minutes) * 60);
let t = 0;
for (const h of schedule) {
  if (t + h.seconds > from && t < to) console.log(`${t.toFixed(1)} s: ${h.key} for ${h.seconds.toFixed(1)} s`);
  t += h.seconds;
}
const { trace } = playSchedule(session, schedule, seeds.reset);
const every = Math.round(trace.hz / 4);
const rows: string[] = [];
for (let k = Math.round(from * trace.hz); k < Math.min(to * trace.hz, trace.speed.length); k += every) {
  rows.push(`${(k / trace.hz).toFixed(2)} ${trace.speed[k].toFixed(2)} ${trace.heading[k].toFixed(2)}`);
}
console.log('time speed heading\n' + rows.join('\n'));
world.dispose();

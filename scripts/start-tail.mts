/**
 * Where the drive test's slow starts come from (session 23, issue 9): plays `arachne drive --random N
 * --minutes M --seed S` (the same sessions, the same set) and lists every start after W (drive-metrics'
 * start time: from a stand or the rest pose until the speed first exceeds 1.5) with what ran before
 * it, for how long, and the speed at the press, slowest first.
 *   npx tsx scripts/start-tail.mts [--set FILE] [--random 20] [--minutes 3] [--seed 1] [--top 12]
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { DriveSession, drivePhysics, playSchedule, sessionSeeds } from '../src/evolve/drive/drive-session.js';
import { randomSchedule } from '../src/evolve/drive/drive-schedule.js';
import { sessionMetrics } from '../src/evolve/drive/drive-metrics.js';
import { DEFAULT_SET, readSet, setControllers } from '../src/cli/drive.js';

const { values } = parseArgs({ options: { set: { type: 'string' }, random: { type: 'string', default: '20' }, minutes: { type: 'string', default: '3' }, seed: { type: 'string', default: '1' }, top: { type: 'string', default: '12' } } });
const set = readSet(values.set ?? DEFAULT_SET);
const world = new SpiderWorld(await loadAmmoNode(), drivePhysics(set.list, set.physics));
const session = new DriveSession(world, setControllers(set, world.model), set.transitions, set.steering);
const seed = Number(values.seed);
const rows: { seconds: number; line: string }[] = [];
for (let i = 0; i < Number(values.random); i++) {
  const { trace } = playSchedule(session, randomSchedule(sessionSeeds(seed, i).schedule, Number(values.minutes) * 60), sessionSeeds(seed, i).reset);
  for (const e of sessionMetrics(trace).starts) {
    const k = Math.round(e.at * trace.hz);
    let j = k - 1;
    while (j > 0 && trace.active[j - 1] === trace.active[k - 1]) j--;
    const before = k === 0 ? 'nothing (the first tick)' : `${trace.active[k - 1]} held ${((k - j) / trace.hz).toFixed(2)} s`;
    rows.push({ seconds: e.seconds, line: `session ${i} at ${e.at.toFixed(1)} s: start ${e.seconds.toFixed(2)} s${e.reached ? '' : ' (unreached)'} after ${before}, speed at the press ${(k > 0 ? trace.speed[k - 1] : 0).toFixed(2)}` });
  }
}
world.dispose();
rows.sort((a, b) => b.seconds - a.seconds);
for (const r of rows.slice(0, Number(values.top))) process.stdout.write(r.line + '\n');

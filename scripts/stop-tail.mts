/**
 * Where the drive test's slow stops come from: plays `arachne drive --random N --minutes M --seed S`
 * (the same sessions, the same set) and lists every switch to stand with what ran before it, the
 * speed at the press and the seconds until the speed first fell below 0.1 (drive-metrics' stop time),
 * then the stop times grouped by what ran before. (How still a stand stays once stopped is the drive
 * test's own settled_speed_p50/p95.)
 *   npx tsx scripts/stop-tail.mts [--set FILE] [--random 20] [--minutes 3] [--seed 1]
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { DriveSession, drivePhysics, playSchedule, sessionSeeds } from '../src/evolve/drive/drive-session.js';
import { randomSchedule } from '../src/evolve/drive/drive-schedule.js';
import { nearestRank as q, sessionMetrics } from '../src/evolve/drive/drive-metrics.js';
import { DEFAULT_SET, readSet, setControllers } from '../src/cli/drive.js';

const { values } = parseArgs({ options: { set: { type: 'string' }, random: { type: 'string', default: '20' }, minutes: { type: 'string', default: '3' }, seed: { type: 'string', default: '1' } } });
const set = readSet(values.set ?? DEFAULT_SET);
const { list, physics, transitions, steering } = set;
const world = new SpiderWorld(await loadAmmoNode(), drivePhysics(list, physics));
const session = new DriveSession(world, setControllers(set, world.model), transitions, steering);
const seed = Number(values.seed);
const rows: { from: string; heldBefore: number; speed0: number; seconds: number; reached: boolean }[] = [];
for (let i = 0; i < Number(values.random); i++) {
  const { trace } = playSchedule(session, randomSchedule(sessionSeeds(seed, i).schedule, Number(values.minutes) * 60), sessionSeeds(seed, i).reset);
  const running = trace.running ?? trace.active;
  // The drive test's own stop times (drive-metrics), with what ran before each and for how long.
  for (const e of sessionMetrics(trace).stops) {
    const k = Math.round(e.at * trace.hz);
    if (k === 0) continue; // S as the session's first key: nothing ran before it
    let j = k - 1;
    while (j > 0 && trace.active[j - 1] === trace.active[k - 1]) j--;
    const heldBefore = (k - j) / trace.hz;
    rows.push({ from: running[k - 1], heldBefore, speed0: trace.speed[k - 1], seconds: e.seconds, reached: e.reached });
    process.stdout.write(`session ${i} t ${e.at.toFixed(1)} from ${running[k - 1]} (held ${heldBefore.toFixed(1)} s) speed ${trace.speed[k - 1].toFixed(2)} -> stop ${e.seconds.toFixed(2)} s${e.reached ? '' : ' (not reached)'}\n`);
  }
}
world.dispose();
for (const from of [...new Set(rows.map((r) => r.from))]) {
  const t = rows.filter((r) => r.from === from).map((r) => r.seconds);
  process.stdout.write(`${from}: ${t.length} stops, p50 ${q(t, 0.5).toFixed(2)} p95 ${q(t, 0.95).toFixed(2)} max ${Math.max(...t).toFixed(2)}\n`);
}
const all = rows.map((r) => r.seconds);
process.stdout.write(`all: ${all.length} stops, p50 ${q(all, 0.5).toFixed(2)} p95 ${q(all, 0.95).toFixed(2)}\n`);


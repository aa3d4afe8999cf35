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
import { DriveSession, driveControllers, drivePhysics, playSchedule, sessionSeeds } from '../src/evolve/drive/drive-session.js';
import { randomSchedule } from '../src/evolve/drive/drive-schedule.js';
import { STOP_BELOW, nearestRank as q } from '../src/evolve/drive/drive-metrics.js';
import { DEFAULT_SET, readSet } from '../src/cli/drive.js';

const { values } = parseArgs({ options: { set: { type: 'string' }, random: { type: 'string', default: '20' }, minutes: { type: 'string', default: '3' }, seed: { type: 'string', default: '1' } } });
const { list, physics, transitions, steering } = readSet(values.set ?? DEFAULT_SET);
const world = new SpiderWorld(await loadAmmoNode(), drivePhysics(list, physics));
const session = new DriveSession(world, driveControllers(list), transitions, steering);
const seed = Number(values.seed);
const rows: { from: string; heldBefore: number; speed0: number; seconds: number; reached: boolean }[] = [];
for (let i = 0; i < Number(values.random); i++) {
  const { trace } = playSchedule(session, randomSchedule(sessionSeeds(seed, i).schedule, Number(values.minutes) * 60), sessionSeeds(seed, i).reset);
  const running = trace.running ?? trace.active;
  let since = 0;
  for (let k = 1; k < trace.active.length; k++) {
    if (trace.active[k] === trace.active[k - 1]) { since++; continue; }
    const heldBefore = (since + 1) / trace.hz;
    since = 0;
    if (trace.active[k] !== 'stand') continue;
    let end = k;
    while (end < trace.active.length && trace.active[end] === 'stand') end++;
    let j = k;
    while (j < end && trace.speed[j] >= STOP_BELOW) j++;
    rows.push({ from: running[k - 1], heldBefore, speed0: trace.speed[k - 1], seconds: (Math.min(j, end - 1) + 1 - k) / trace.hz, reached: j < end });
    process.stdout.write(`session ${i} t ${(k / trace.hz).toFixed(1)} from ${running[k - 1]} (held ${heldBefore.toFixed(1)} s) speed ${trace.speed[k - 1].toFixed(2)} -> stop ${rows[rows.length - 1].seconds.toFixed(2)} s${j < end ? '' : ' (not reached)'}\n`);
  }
}
world.dispose();
for (const from of [...new Set(rows.map((r) => r.from))]) {
  const t = rows.filter((r) => r.from === from).map((r) => r.seconds);
  process.stdout.write(`${from}: ${t.length} stops, p50 ${q(t, 0.5).toFixed(2)} p95 ${q(t, 0.95).toFixed(2)} max ${Math.max(...t).toFixed(2)}\n`);
}
const all = rows.map((r) => r.seconds);
process.stdout.write(`all: ${all.length} stops, p50 ${q(all, 0.5).toFixed(2)} p95 ${q(all, 0.95).toFixed(2)}\n`);


// Which handovers of a controller set fall (issue 9, session 11): short fixed key schedules, each
// earlier holds of 1-6 s (--holds LO,HI; varied per seed; "W>S>A": W, S, then A) and then the key under test for --seconds, played with
// the set's bridges and steering as `arachne drive` plays them (restNoise 0.01), over --seeds
// seeds. Prints, per schedule, the sessions that fell or stalled (drive-metrics.ts), the mean turn
// rate of the last hold, and for a last W the median seconds from the press to speed 1.5:
// a minute's check of the switches the drive test's random sessions reach only now and then.
//   npx tsx scripts/handover-check.mts --set FILE [--seeds 8] [--seconds 8] [--holds 1,6] [--pairs A>D,D>A,S>A,S>D,>A,>D,A>W,D>W]
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { readSet, setControllers } from '../src/cli/drive.js';
import { DriveSession, drivePhysics, playSchedule } from '../src/evolve/drive/drive-session.js';
import { START_ABOVE, percentile, sessionMetrics } from '../src/evolve/drive/drive-metrics.js';
import type { Hold } from '../src/evolve/drive/drive-schedule.js';

const { values } = parseArgs({ options: { set: { type: 'string' }, seeds: { type: 'string', default: '8' }, seconds: { type: 'string', default: '8' }, holds: { type: 'string', default: '1,6' }, pairs: { type: 'string', default: 'A>D,D>A,S>A,S>D,>A,>D,A>W,D>W' } } });
const set = readSet(values.set!);
const { list, physics, transitions, steering } = set;
const world = new SpiderWorld(await loadAmmoNode(), { ...drivePhysics(list, physics), restNoise: 0.01 });
const session = new DriveSession(world, setControllers(set, world.model), transitions, steering);
const seeds = Number(values.seeds);
const seconds = Number(values.seconds);
const [holdLo, holdHi] = values.holds.split(',').map(Number);
let total = 0;
let totalStalled = 0;

/** Seconds from tick `from` until the speed first exceeds START_ABOVE (Infinity: never). */
function startSeconds(speed: number[], from: number, hz: number): number {
  for (let k = from; k < speed.length; k++) if (speed[k] > START_ABOVE) return (k + 1 - from) / hz;
  return Infinity;
}

for (const pair of values.pairs.split(',')) {
  const keys = pair.split('>') as (Hold['key'] | '')[];
  const key = keys.pop() as Hold['key'];
  const before = keys.filter((k): k is Hold['key'] => k !== '');
  let fell = 0;
  let stalled = 0;
  let turn = 0;
  const starts: number[] = [];
  for (let seed = 1; seed <= seeds; seed++) {
    const holds: Hold[] = [...before.map((k, i) => ({ key: k, seconds: holdLo + (((seed * 7 + i * 5) % 11) / 10) * (holdHi - holdLo) })), { key, seconds }];
    const r = playSchedule(session, holds, 1000 + seed);
    const m = sessionMetrics(r.trace);
    if (m.falls > 0) fell++;
    if (m.stalls > 0) stalled++;
    if (key === 'W') starts.push(startSeconds(r.trace.speed, r.trace.active.length - Math.round(seconds * r.trace.hz), r.trace.hz));
    turn += key === 'A' ? m.turnLeft.radians / Math.max(m.turnLeft.seconds, 1e-9) : key === 'D' ? -m.turnRight.radians / Math.max(m.turnRight.seconds, 1e-9) : 0;
  }
  total += fell;
  totalStalled += stalled;
  const turning = key === 'A' || key === 'D' ? `, turning ${(turn / seeds).toFixed(2)} rad/s` : '';
  const start = starts.length ? `, start p50 ${percentile(starts.map((seconds) => ({ at: 0, seconds, reached: Number.isFinite(seconds) })), 0.5)!.seconds.toFixed(2)} s` : '';
  console.log(`${pair.padEnd(9)} fell in ${fell}/${seeds}, stalled in ${stalled}/${seeds}${turning}${start}`);
}
console.log(`all: ${total} sessions fell, ${totalStalled} stalled`);
world.dispose();

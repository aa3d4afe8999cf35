/**
 * How fast a set's walker gets going after W (or its stander stops after S), session 10 (issue 9):
 * per seed (restNoise 0.01), --first seconds under the stander (--from stand|rest) or the walker,
 * then the switch; prints the seconds to speed > 1.5 (start) or < 0.1 (stop) and the mean speed
 * per 0.25 s (mean over the seeds). The set's bridges are not applied.
 *   npx tsx scripts/start-trace.mts --set public/genomes/default-set.json [--seeds 8] [--from rest] [--mode stop]
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { readSet, setControllers } from '../src/cli/drive.js';
import { DriveSession, drivePhysics } from '../src/evolve/drive/drive-session.js';
const { values } = parseArgs({ options: { set: { type: 'string' }, seeds: { type: 'string', default: '8' }, first: { type: 'string', default: '5' }, mode: { type: "string", default: "start" }, from: { type: 'string', default: 'stand' } } });
const set = readSet(values.set!);
const { list, physics } = set;
const world = new SpiderWorld(await loadAmmoNode(), { ...drivePhysics(list, physics), restNoise: 0.01 });
const session = new DriveSession(world, setControllers(set, world.model));
const hz = world.params.controlHz;
const N = Number(values.seeds), first = Number(values.first);
const start = values.mode === 'start';
const sums = new Float64Array(8 * 4);
const times: number[] = [];
for (let seed = 1; seed <= N; seed++) {
  session.reset(seed, start ? values.from! : 'walk');
  while (!world.inControl) session.tick();
  for (let t = 0; t < first * hz; t++) session.tick();
  session.use(start ? 'walk' : 'stand');
  let hit = -1;
  for (let t = 0; t < 8 * hz; t++) {
    session.tick();
    const s = session.speed();
    sums[Math.floor(t / (hz / 4))] += s / N / (hz / 4);
    if (hit < 0 && (start ? s > 1.5 : s < 0.1)) hit = (t + 1) / hz;
  }
  times.push(hit);
}
console.log('times', times.map((x) => x.toFixed(2)).join(' '));
console.log('speed per 0.25 s', Array.from(sums).map((x) => x.toFixed(2)).join(' '));
world.dispose();

/**
 * How fast can the spider stop at all? Walks the set's walker from perturbed starts for a drawn
 * time, then switches to one of several "brakes" and times the stop as the drive test does (speed
 * over the 10-tick window first below 0.1): the set's stander, the rest pose, or "freeze" (every
 * joint's target held at the angle it had at the switch; a probe of the motors, not a controller
 * anyone trains). A physical bound for issue 9's stop target, not part of the app.
 * `--trace` also prints, for the stander, each stop's speed every 0.1 s of its first 3 s (session 24:
 * the slow stops are those where the body sways back after the first drop).
 *   npx tsx scripts/stop-probe.mts [--set FILE] [--seeds 16] [--restNoise 0.01] [--trace]
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { SpiderDriver, type DriverController } from '../src/evolve/episode/driver.js';
import { drivePhysics } from '../src/evolve/drive/drive-session.js';
import { restPhenome } from '../src/evolve/episode/rest-phenome.js';
import { JOINT_SLOT } from '../src/sim/sensors.js';
import { stopStateWalkSeconds } from './probe-states.mjs';
import { DEFAULT_SET, readSet, setControllers } from '../src/cli/drive.js';
import { nearestRank as q } from '../src/evolve/drive/drive-metrics.js';

const { values } = parseArgs({ options: { set: { type: 'string' }, seeds: { type: 'string', default: '16' }, restNoise: { type: 'string', default: '0.01' }, trace: { type: 'boolean', default: false } } });
const set = readSet(values.set ?? DEFAULT_SET);
const { list, physics } = set;
const sim = { ...drivePhysics(list, physics), restNoise: Number(values.restNoise) };
const world = new SpiderWorld(await loadAmmoNode(), sim);
const m = world.model;
const base = setControllers(set, world.model);
let frozen = new Float64Array(m.actuated.length);
const freeze: DriverController = { phenome: { tick: (_i, out) => out.set(frozen, JOINT_SLOT) }, oscillator: 'constant' };
const brakes: Record<string, DriverController> = { stander: base.get('stand')!, rest: { phenome: restPhenome(m), oscillator: 'constant' }, freeze };
const hz = world.params.controlHz;
for (const [name, brake] of Object.entries(brakes)) {
  const driver = new SpiderDriver(world, new Map([['walk', base.get('walk')!], ['brake', brake]]));
  const times: number[] = [];
  let falls = 0;
  for (let s = 1; s <= Number(values.seeds); s++) {
    const walkSeconds = stopStateWalkSeconds(s);
    driver.reset(s);
    while (!world.inControl) driver.tick();
    driver.use('walk');
    for (let t = 0; t < Math.round(walkSeconds * hz); t++) driver.tick();
    const angles = world.angles;
    frozen = Float64Array.from(m.actuated, (h, j) => (angles[h] - m.jointMid[j]) / m.jointHalf[j]);
    const atS = driver.speed();
    driver.use('brake');
    // The stop: the first tick whose speed is below 0.1 (5 s if none); the episode runs its 5 s either way.
    const speeds: number[] = [];
    let k = -1;
    for (let t = 0; t < 5 * hz; t++) {
      driver.tick();
      const v = driver.speed();
      if (t < 3 * hz) speeds.push(v);
      if (k < 0 && v < 0.1) k = t + 1;
    }
    if (k < 0) k = 5 * hz;
    if (world.fell) falls++;
    times.push(k / hz);
    if (values.trace && name === 'stander') {
      const every = Math.round(hz / 10);
      const sampled = speeds.filter((_, i) => i % every === every - 1).map((v) => v.toFixed(2));
      process.stdout.write(`  start ${s}: walked ${walkSeconds.toFixed(2)} s, speed at S ${atS.toFixed(2)}, stop ${(k / hz).toFixed(2)} s | ${sampled.join(' ')}\n`);
    }
  }
  process.stdout.write(`${name.padEnd(8)} stop p50 ${q(times, 0.5).toFixed(2)} p95 ${q(times, 0.95).toFixed(2)} min ${Math.min(...times).toFixed(2)} max ${Math.max(...times).toFixed(2)} falls ${falls}  [${times.map((t) => t.toFixed(2)).join(' ')}]\n`);
}
world.dispose();

/**
 * How fast can the spider stop at all? Walks the set's walker from perturbed starts for a drawn
 * time, then switches to one of several "brakes" and times the stop as the drive test does (speed
 * over the 10-tick window first below 0.1): the set's stander, the rest pose, or "freeze" (every
 * joint's target held at the angle it had at the switch; a probe of the motors, not a controller
 * anyone trains). A physical bound for issue 9's stop target, not part of the app.
 *   npx tsx scripts/stop-probe.mts [--set FILE] [--seeds 16] [--restNoise 0.01]
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { SpiderDriver, type DriverController } from '../src/evolve/episode/driver.js';
import { drivePhysics } from '../src/evolve/drive/drive-session.js';
import { restPhenome } from '../src/evolve/episode/rest-phenome.js';
import { JOINT_SLOT } from '../src/sim/sensors.js';
import { Rng, deriveSeed } from '../src/core/rng.js';
import { DEFAULT_SET, readSet, setControllers } from '../src/cli/drive.js';
import { nearestRank as q } from '../src/evolve/drive/drive-metrics.js';

const { values } = parseArgs({ options: { set: { type: 'string' }, seeds: { type: 'string', default: '16' }, restNoise: { type: 'string', default: '0.01' } } });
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
    const walkSeconds = 5 + 15 * new Rng(deriveSeed(21, s, 1)).next();
    driver.reset(s);
    while (!world.inControl) driver.tick();
    driver.use('walk');
    for (let t = 0; t < Math.round(walkSeconds * hz); t++) driver.tick();
    const angles = world.angles;
    frozen = Float64Array.from(m.actuated, (h, j) => (angles[h] - m.jointMid[j]) / m.jointHalf[j]);
    driver.use('brake');
    let k = 0;
    while (k < 5 * hz) { driver.tick(); k++; if (driver.speed() < 0.1) break; }
    for (let t = k; t < 5 * hz; t++) driver.tick();
    if (world.fell) falls++;
    times.push(k / hz);
  }
  process.stdout.write(`${name.padEnd(8)} stop p50 ${q(times, 0.5).toFixed(2)} p95 ${q(times, 0.95).toFixed(2)} min ${Math.min(...times).toFixed(2)} max ${Math.max(...times).toFixed(2)} falls ${falls}  [${times.map((t) => t.toFixed(2)).join(' ')}]\n`);
}
world.dispose();

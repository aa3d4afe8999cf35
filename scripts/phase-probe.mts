/**
 * Does the walker's start after W depend on where its rhythm clock is? (session 21, issue 9). Per seed
 * (restNoise 0.01): the set's walker walks 5-20 s, the stander stands 1-10 s (both drawn from the
 * seed), then, optionally, the rest pose holds --via seconds, then the walker takes over with its
 * clock inputs (slots 3 and 7: sin and cos of the rhythm's angle) either as they are (the world's
 * control time) or set to phase P cycles (SpiderDriver.alignClock, as a set's bridge `phase` does). Prints the
 * seconds from the switch until the speed first exceeds 1.5, per phase.
 * --from SLOT: after the stand, 0.75 s of the rest pose and 1-10 s of the set's SLOT (a turner from a stand, as
 * the turners set runs one); --stand rest: the rest pose stands in for the set's stander.
 *   npx tsx scripts/phase-probe.mts [--set FILE] [--seeds 16] [--via 0] [--phases 0,0.1,...] [--stand rest] [--from SLOT]
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { SpiderDriver } from '../src/evolve/episode/driver.js';
import { drivePhysics } from '../src/evolve/drive/drive-session.js';
import { restController } from '../src/evolve/episode/rest-phenome.js';
import { startState } from './probe-states.mjs';
import { DEFAULT_SET, readSet, setControllers } from '../src/cli/drive.js';
import { nearestRank as q } from '../src/evolve/drive/drive-metrics.js';

const { values } = parseArgs({ options: { set: { type: 'string' }, seeds: { type: 'string', default: '16' }, via: { type: 'string', default: '0' }, phases: { type: 'string', default: 'none,0,0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9' }, stand: { type: 'string', default: 'set' }, from: { type: 'string', default: 'stand' } } });
const set = readSet(values.set ?? DEFAULT_SET);
const { list, physics } = set;
const world = new SpiderWorld(await loadAmmoNode(), { ...drivePhysics(list, physics), restNoise: 0.01 });
const base = setControllers(set, world.model);
const walk = base.get('walk')!;
if (walk.oscillator !== 'rhythm') throw new Error('the walker has no rhythm clock');
const hz = world.params.controlHz;
const rest = restController(world.model);
// --stand rest: the rest pose stands in for the set's stander (what scripts/drive-rest-stand.mts drives).
const stand = values.stand === 'rest' ? rest : base.get('stand')!;
// --from SLOT (session 22): after the stand, 0.75 s of the rest pose and then the set's SLOT (a turner from a stand).
const from = values.from === 'stand' ? undefined : base.get(values.from);
if (values.from !== 'stand' && !from) throw new Error(`the set has no controller ${values.from}`);
const driver = new SpiderDriver(world, new Map([['walk', walk], ['stand', stand], ['rest', rest], ...(from ? [['from', from] as const] : [])]));
const run = (ticks: number) => { for (let t = 0; t < ticks; t++) driver.tick(); };
for (const phase of values.phases.split(',')) {
  const times: number[] = [];
  for (let s = 1; s <= Number(values.seeds); s++) {
    const { walkSeconds, standSeconds, rng } = startState(s);
    driver.reset(s);
    while (!world.inControl) driver.tick();
    driver.use('walk'); run(Math.round(walkSeconds * hz));
    driver.use('stand'); run(Math.round(standSeconds * hz));
    if (from) { driver.use('rest'); run(Math.round(0.75 * hz)); driver.use('from'); run(Math.round((1 + 9 * rng.next()) * hz)); }
    const via = Math.round(Number(values.via) * hz);
    if (via > 0) { driver.use('rest'); run(via); }
    driver.use('walk');
    if (phase !== 'none') driver.alignClock(Number(phase));
    let k = 0;
    while (k < 8 * hz) { driver.tick(); k++; if (driver.speed() > 1.5) break; }
    times.push(k / hz + Number(values.via));
  }
  process.stdout.write(`phase ${phase.padEnd(4)} start p50 ${q(times, 0.5).toFixed(2)} p95 ${q(times, 0.95).toFixed(2)} max ${Math.max(...times).toFixed(2)}  [${times.map((t) => t.toFixed(2)).join(' ')}]\n`);
}
world.dispose();

/**
 * Probe (session 23, issue 9): does a turner taking over from a held rest pose fall less at some
 * clock phase? The turners set's left turner fell 0.3 s after A from a long stand (drive seeds 2, 4).
 * Per seed (restNoise 0.01): the walker walks 5-20 s, the rest pose holds 1-20 s (drawn from the
 * seed), then the set's SLOT takes over with its clock as it is or set to phase P, for --seconds.
 * Prints falls, the turn rate (rad/s, in the slot's direction) and its worst start, per phase.
 *   npx tsx scripts/turner-phase-probe.mts [--set public/genomes/turners-set.json] [--slot turn_left] [--seeds 32] [--seconds 6] [--phases none,0,...]
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { SpiderDriver } from '../src/evolve/episode/driver.js';
import { drivePhysics, sternumHeading } from '../src/evolve/drive/drive-session.js';
import { restController } from '../src/evolve/episode/rest-phenome.js';
import { Rng, deriveSeed } from '../src/core/rng.js';
import { readSet, setControllers } from '../src/cli/drive.js';
import { headingStep } from '../src/evolve/episode/tasks.js';

const { values } = parseArgs({ options: { set: { type: 'string', default: 'public/genomes/turners-set.json' }, slot: { type: 'string', default: 'turn_left' }, seeds: { type: 'string', default: '32' },
  seconds: { type: 'string', default: '6' }, phases: { type: 'string', default: 'none,0,0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9' } } });
const set = readSet(values.set);
const world = new SpiderWorld(await loadAmmoNode(), { ...drivePhysics(set.list, set.physics), restNoise: 0.01 });
const base = setControllers(set, world.model);
const turner = base.get(values.slot);
if (!turner) throw new Error(`the set has no ${values.slot}`);
const driver = new SpiderDriver(world, new Map([['walk', base.get('walk')!], ['rest', restController(world.model)], ['turner', turner]]));
const hz = world.params.controlHz;
const e = [0, 0, 0];
const yaw = () => sternumHeading(world, e);
const sign = values.slot === 'turn_right' ? -1 : 1;
for (const phase of values.phases.split(',')) {
  let falls = 0;
  const rates: number[] = [];
  const fellAt: number[] = [];
  for (let s = 1; s <= Number(values.seeds); s++) {
    const r = new Rng(deriveSeed(23, s, 1));
    const walkS = 5 + 15 * r.next(), standS = 1 + 19 * r.next();
    driver.reset(s);
    while (!world.inControl) driver.tick();
    driver.use('walk');
    for (let t = 0; t < Math.round(walkS * hz); t++) driver.tick();
    driver.use('rest');
    for (let t = 0; t < Math.round(standS * hz); t++) driver.tick();
    driver.use('turner');
    if (phase !== 'none') driver.alignClock(Number(phase));
    let turned = 0, last = yaw(), fell = -1;
    for (let t = 0; t < Math.round(Number(values.seconds) * hz); t++) {
      driver.tick();
      const y = yaw(); turned += headingStep(last, y); last = y;
      if (world.fell && fell < 0) fell = (t + 1) / hz;
    }
    if (fell >= 0) { falls++; fellAt.push(fell); }
    rates.push(sign * turned / Number(values.seconds));
  }
  rates.sort((a, b) => a - b);
  process.stdout.write(`phase ${phase.padEnd(4)} falls ${falls}/${values.seeds} ${fellAt.length ? `(at ${fellAt.map((t) => t.toFixed(2)).join(' ')} s) ` : ''}turn p50 ${rates[rates.length >> 1].toFixed(2)} worst ${rates[0].toFixed(2)} rad/s\n`);
}
world.dispose();

/**
 * How a walker turns when its heading input is steered (issue 9, session 9): FILE's controller walks
 * 5 s from a start perturbed by restNoise 0.01, then for 30 s either its heading frame turns at RATE
 * rad/s (--rate: what a set's `steering` does, src/evolve/drive/steering.ts) or its heading input is
 * held at -LEAD rad (--lead: a fixed commanded offset, + left, beyond the frame's saturation too);
 * prints per start the turn rate over the 30 s, the falls and the mean speed.
 *
 *   npx tsx scripts/steer-check.mts public/genomes/arachne-walker-handover.json --rate 1 [--seeds 3]   (right: --rate=-1)
 *   npx tsx scripts/steer-check.mts public/genomes/arachne-walker-handover.json --lead 2.5 [--seeds 3]
 */
import { readFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { validateGenomeFile } from '../src/evolve/files/genome-file.js';
import { DriveSession, driveControllers, drivePhysics } from '../src/evolve/drive/drive-session.js';
import type { DriverController } from '../src/evolve/episode/driver.js';

const { values, positionals } = parseArgs({ allowPositionals: true, options: { rate: { type: 'string' }, lead: { type: 'string' }, seeds: { type: 'string', default: '3' } } });
if (!positionals[0] || (values.rate === undefined) === (values.lead === undefined)) throw new Error('usage: steer-check.mts FILE (--rate R | --lead L) [--seeds N]');
const file = validateGenomeFile(JSON.parse(readFileSync(positionals[0], 'utf8')));
const list = [{ name: 'walk', file }];
const world = new SpiderWorld(await loadAmmoNode(), { ...drivePhysics(list, 'file'), restNoise: 0.01 });
const base = driveControllers(list).get('walk')!;
const hz = world.params.controlHz;
let on = false;
// --rate: the set's steering, a steered slot sharing the walker's phenome; --lead: the input overwritten.
const lead = Number(values.lead ?? 0);
const steered: DriverController = values.rate !== undefined
  ? { ...base, steer: Number(values.rate) }
  : { phenome: { tick: (i, o) => { if (on) i[2] = -lead; base.phenome.tick(i, o); } }, oscillator: base.oscillator };
const plain: DriverController = values.rate !== undefined ? base : steered;
const session = new DriveSession(world, new Map([['walk', plain], ['steer', steered]]));
for (let seed = 1; seed <= Number(values.seeds); seed++) {
  session.reset(seed, 'walk');
  on = false;
  while (!world.inControl) session.tick();
  let falls = 0, down = false, turned = 0, speed = 0, last = session.heading();
  for (let t = 0; t < 35 * hz; t++) {
    if (t === 5 * hz) { on = true; session.use('steer'); }
    session.tick();
    const h = session.heading();
    let d = h - last;
    if (d > Math.PI) d -= 2 * Math.PI;
    else if (d < -Math.PI) d += 2 * Math.PI;
    last = h;
    if (on) { turned += d; speed += session.speed(); }
    const dn = session.downNow();
    if (dn && !down) falls++;
    down = dn;
  }
  console.log(`${values.rate !== undefined ? `rate ${values.rate}` : `lead ${lead}`} seed ${seed}: ${(turned / 30).toFixed(2)} rad/s (+ left), falls ${falls}, mean speed ${(speed / (30 * hz)).toFixed(2)}`);
}
world.dispose();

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
import { turnRun } from './session-watch.mjs';

const { values, positionals } = parseArgs({ allowPositionals: true, options: { rate: { type: 'string' }, lead: { type: 'string' }, seeds: { type: 'string', default: '3' } } });
if (!positionals[0] || (values.rate === undefined) === (values.lead === undefined)) throw new Error('usage: steer-check.mts FILE (--rate R | --lead L) [--seeds N]');
const file = validateGenomeFile(JSON.parse(readFileSync(positionals[0], 'utf8')));
const list = [{ name: 'walk', file }];
const world = new SpiderWorld(await loadAmmoNode(), { ...drivePhysics(list, 'file'), restNoise: 0.01 });
const base = driveControllers(list).get('walk')!;
// Both as a set's steering does it, the walker's own phenome: --rate turns its heading frame, --lead holds its heading input (ControlLoop).
const lead = Number(values.lead ?? 0);
const steered: DriverController = values.rate !== undefined ? { ...base, steer: Number(values.rate) } : { ...base, lead };
const session = new DriveSession(world, new Map([['walk', base], ['steer', steered]]));
for (let seed = 1; seed <= Number(values.seeds); seed++) {
  const r = turnRun(session, seed, 'steer');
  console.log(`${values.rate !== undefined ? `rate ${values.rate}` : `lead ${lead}`} seed ${seed}: ${r.rate.toFixed(2)} rad/s (+ left), falls ${r.falls}, mean speed ${r.speed.toFixed(2)}`);
}
world.dispose();

/**
 * A probe (session 22, issue 9): can a rhythm walker turn by an asymmetry in its evolved rhythm, as
 * CPG-driven robots steer (a longer stroke on the outer side), instead of only following a turning
 * heading frame (0.22-0.24 rad/s in the default set)? FILE's walker walks 5 s from a start perturbed
 * by restNoise 0.01, then for 30 s runs with its rhythm amplitudes scaled by (1 + K) on the right
 * legs and (1 - K) on the left (K > 0 should turn left if a longer stroke pushes the body round),
 * optionally with its heading frame turning at RATE rad/s too (a set's steering), so its heading
 * input does not fight the turn. Prints per K the turn rate (+ left), mean speed and falls per start.
 *   npx tsx scripts/rhythm-steer-probe.mts [FILE] [--k 0,0.3,-0.3,...] [--rate 0] [--seeds 4]
 */
import { readFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { validateGenomeFile } from '../src/evolve/files/genome-file.js';
import { DriveSession, driveControllers, drivePhysics } from '../src/evolve/drive/drive-session.js';
import { RhythmPhenome } from '../src/evolve/hyperneat/rhythm.js';
import { SoftStartPhenome } from '../src/evolve/hyperneat/soft-start.js';
import { LEGS } from '../src/sim/model.js';
import type { Phenome } from '../src/evolve/hyperneat/phenome.js';
import { turnRun } from './session-watch.mjs';

const { values, positionals } = parseArgs({ allowPositionals: true, options: { k: { type: 'string', default: '0,0.3,-0.3,0.6,-0.6,1,-1' }, rate: { type: 'string', default: '0' }, seeds: { type: 'string', default: '4' } } });
const file = validateGenomeFile(JSON.parse(readFileSync(positionals[0] ?? 'public/genomes/arachne-walker-handover.json', 'utf8')));
const list = [{ name: 'walk', file }];
const world = new SpiderWorld(await loadAmmoNode(), { ...drivePhysics(list, 'file'), restNoise: 0.01 });
const base = driveControllers(list).get('walk')!;
let rhythmic: Phenome = base.phenome;
if (rhythmic instanceof SoftStartPhenome) rhythmic = rhythmic.inner;
if (!(rhythmic instanceof RhythmPhenome)) throw new Error('the walker has no evolved rhythm (oscillator "rhythm")');
const { inner, rhythm } = rhythmic;
const half = LEGS.length / 2;
const rate = Number(values.rate);
for (const k of values.k.split(',').map(Number)) {
  // Joint j drives leg j % LEGS.length (sensors.ts: joints in leg order L1..L4, R1..R4 per joint kind).
  const amplitude = rhythm.amplitude.map((a, j) => Math.max(0, a * (j % LEGS.length < half ? 1 - k : 1 + k)));
  const steered = { ...base, phenome: new RhythmPhenome(inner, { amplitude, phase: rhythm.phase }), steer: rate };
  const session = new DriveSession(world, new Map([['walk', base], ['turn', steered]]));
  const rows: string[] = [];
  let sumRate = 0, falls = 0;
  for (let seed = 1; seed <= Number(values.seeds); seed++) {
    const r = turnRun(session, seed, 'turn');
    sumRate += r.rate; falls += r.falls;
    rows.push(`${r.rate.toFixed(2)} rad/s ${r.speed.toFixed(2)} u/s${r.falls ? ` ${r.falls} fall` : ''}`);
  }
  console.log(`K ${k.toFixed(2).padStart(5)} rate ${rate}: mean ${(sumRate / Number(values.seeds)).toFixed(2)} rad/s, falls ${falls}  [${rows.join(' | ')}]`);
}
world.dispose();

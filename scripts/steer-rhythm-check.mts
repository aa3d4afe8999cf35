/**
 * Session 10 (issue 9), not kept: steering by an asymmetric rhythm, the walker's evolved per-joint
 * sine scaled by (1 - k) on the inner legs and (1 + k) on the outer ones (--kinds: joint kinds 0-4),
 * with the heading frame turning at --rate or not; 5 s of walking, then --secs of it, per seed.
 *   npx tsx scripts/steer-rhythm-check.mts FILE --k=-0.5 [--dir=-1] [--rate 1] [--seeds 3]
 */
import { readFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { validateGenomeFile } from '../src/evolve/files/genome-file.js';
import { DriveSession, driveControllers, drivePhysics } from '../src/evolve/drive/drive-session.js';
import { RhythmPhenome } from '../src/evolve/hyperneat/rhythm.js';
import { SessionWatch } from './session-watch.mjs';
const { values, positionals } = parseArgs({ allowPositionals: true, options: { k: { type: 'string', default: '0.5' }, kinds: { type: 'string', default: '0,1,2,3,4' }, rate: { type: 'string', default: '0' }, dir: { type: 'string', default: '1' }, seeds: { type: 'string', default: '3' }, secs: { type: 'string', default: '30' } } });
const file = validateGenomeFile(JSON.parse(readFileSync(positionals[0], 'utf8')));
const list = [{ name: 'walk', file }];
const world = new SpiderWorld(await loadAmmoNode(), { ...drivePhysics(list, 'file'), restNoise: 0.01 });
const base = driveControllers(list).get('walk')!;
const rp = base.phenome as RhythmPhenome;
const k = Number(values.k), dir = Number(values.dir), kinds = values.kinds.split(',').map(Number);
const amp = rp.rhythm.amplitude.slice();
for (let j = 0; j < 40; j++) {
  if (!kinds.includes(Math.floor(j / 8))) continue;
  const left = j % 8 < 4;
  const inner = dir > 0 ? left : !left;
  amp[j] *= inner ? 1 - k : 1 + k;
}
const steered = { phenome: new RhythmPhenome(rp.inner, { amplitude: amp, phase: rp.rhythm.phase }), oscillator: base.oscillator, steer: Number(values.rate) * dir };
const session = new DriveSession(world, new Map([['walk', base], ['steer', steered]]));
const hz = world.params.controlHz, T = Number(values.secs);
for (let seed = 1; seed <= Number(values.seeds); seed++) {
  session.reset(seed, 'walk');
  while (!world.inControl) session.tick();
  const watch = new SessionWatch(session);
  let turned = 0, speed = 0;
  for (let t = 0; t < (5 + T) * hz; t++) {
    if (t === 5 * hz) session.use('steer');
    session.tick();
    const d = watch.step();
    if (t >= 5 * hz) { turned += d; speed += session.speed(); }
  }
  console.log(`k ${k} kinds ${values.kinds} rate ${values.rate} dir ${dir} seed ${seed}: ${(turned / T * dir).toFixed(2)} rad/s (the asked way), falls ${watch.falls}, speed ${(speed / (T * hz)).toFixed(2)}`);
}
world.dispose();

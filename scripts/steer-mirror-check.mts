/**
 * Session 10 (issue 9), not kept: a walker steered left for A and its mirror image steered for D,
 * so both turns are its better one; random holds of W/A/D (1-8 s) for --secs per seed; prints falls,
 * turn rate per key and walk speed. --plain: D steers the walker itself (no mirror).
 *   npx tsx scripts/steer-mirror-check.mts FILE [--plain] [--rate 1] [--seeds 4] [--secs 120]
 */
import { readFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { validateGenomeFile } from '../src/evolve/files/genome-file.js';
import { DriveSession, driveControllers, drivePhysics } from '../src/evolve/drive/drive-session.js';
import { MirroredPhenome } from '../src/evolve/hyperneat/mirror.js';
import { Rng } from '../src/core/rng.js';
import { SessionWatch } from './session-watch.mjs';
const { values, positionals } = parseArgs({ allowPositionals: true, options: { rate: { type: 'string', default: '1' }, seeds: { type: 'string', default: '4' }, secs: { type: 'string', default: '120' }, plain: { type: 'boolean', default: false } } });
const file = validateGenomeFile(JSON.parse(readFileSync(positionals[0], 'utf8')));
const list = [{ name: 'walk', file }];
const world = new SpiderWorld(await loadAmmoNode(), { ...drivePhysics(list, 'file'), restNoise: 0.01 });
const base = driveControllers(list).get('walk')!;
const rate = Number(values.rate);
const right = values.plain ? { ...base, steer: -rate } : { phenome: new MirroredPhenome(base.phenome), oscillator: base.oscillator, steer: -rate };
const session = new DriveSession(world, new Map([['W', base], ['A', { ...base, steer: rate }], ['D', right]]));
const hz = world.params.controlHz, T = Number(values.secs);
const tot: Record<string, [number, number]> = { W: [0, 0], A: [0, 0], D: [0, 0] };
let allFalls = 0; let wspeed = 0, wn = 0;
for (let seed = 1; seed <= Number(values.seeds); seed++) {
  const rng = new Rng(seed * 7919);
  session.reset(seed, 'W');
  while (!world.inControl) session.tick();
  const watch = new SessionWatch(session);
  let key = 'W', left = 0;
  for (let t = 0; t < T * hz; t++) {
    if (left <= 0) { key = ['W', 'A', 'D'][Math.floor(rng.next() * 3)]; left = Math.round((1 + 7 * rng.next()) * hz); session.use(key); }
    left--;
    session.tick();
    const d = watch.step();
    tot[key][0] += key === 'D' ? -d : d; tot[key][1] += 1 / hz;
    if (key === 'W') { wspeed += session.speed(); wn++; }
  }
  allFalls += watch.falls;
}
console.log(`${values.plain ? 'plain' : 'mirror'} rate ${rate}: falls ${allFalls} in ${values.seeds} x ${T} s; A ${(tot.A[0] / tot.A[1]).toFixed(2)} rad/s left, D ${(tot.D[0] / tot.D[1]).toFixed(2)} right, W turn ${(tot.W[0] / tot.W[1]).toFixed(2)}, W speed ${(wspeed / wn).toFixed(2)}`);
world.dispose();

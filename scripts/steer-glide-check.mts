/**
 * Session 10 (issue 9), not kept: a walker made glide-symmetric, the mean (weight --w of the mirror)
 * of the controller and its mirror image run half a clock period later (inputs 3 and 7 negated), so
 * its left and right turns are alike by construction; 30 s of walking, then 30 s with a held lead.
 *   npx tsx scripts/steer-glide-check.mts FILE [--w 0.5] [--lead 3] [--seeds 3]
 */
import { readFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { validateGenomeFile } from '../src/evolve/files/genome-file.js';
import { DriveSession, driveControllers, drivePhysics } from '../src/evolve/drive/drive-session.js';
import { MirroredPhenome } from '../src/evolve/hyperneat/mirror.js';
import { GRID_SIZE } from '../src/sim/sensors.js';
import type { Phenome } from '../src/evolve/episode/control-loop.js';
import { SessionWatch } from './session-watch.mjs';
const { values, positionals } = parseArgs({ allowPositionals: true, options: { lead: { type: 'string', default: '0' }, seeds: { type: 'string', default: '3' }, w: { type: 'string', default: '0.5' } } });
const file = validateGenomeFile(JSON.parse(readFileSync(positionals[0], 'utf8')));
const list = [{ name: 'walk', file }];
const world = new SpiderWorld(await loadAmmoNode(), { ...drivePhysics(list, 'file'), restNoise: 0.01 });
const base = driveControllers(list).get('walk')!;
const wm = Number(values.w);
/** (1 - wm) x the controller + wm x its mirror image run with the clock half a period on (sin and cos negated). */
class Glide implements Phenome {
  private readonly a = new Float64Array(GRID_SIZE);
  private readonly b = new Float64Array(GRID_SIZE);
  private readonly shifted = new Float64Array(GRID_SIZE);
  private readonly mirrored: MirroredPhenome;
  constructor(readonly inner: Phenome) { this.mirrored = new MirroredPhenome(inner); }
  tick(inputs: Float64Array, outputs: Float64Array): void {
    this.a.set(outputs);
    this.inner.tick(inputs, this.a);
    this.shifted.set(inputs);
    this.shifted[3] = -inputs[3];
    this.shifted[7] = -inputs[7];
    this.b.set(outputs);
    this.mirrored.tick(this.shifted, this.b);
    for (let i = 0; i < GRID_SIZE; i++) outputs[i] = wm * this.b[i] + (1 - wm) * this.a[i];
  }
}
const g = new Glide(base.phenome);
const lead = Number(values.lead);
const plain = { phenome: g, oscillator: base.oscillator };
const turn = { phenome: g, oscillator: base.oscillator, lead };
const session = new DriveSession(world, new Map([['walk', plain], ['turn', turn]]));
const hz = world.params.controlHz;
for (let seed = 1; seed <= Number(values.seeds); seed++) {
  session.reset(seed, 'walk');
  while (!world.inControl) session.tick();
  const watch = new SessionWatch(session);
  let turned = 0;
  const sp = [0, 0];
  for (let t = 0; t < 60 * hz; t++) {
    if (t === 30 * hz && lead !== 0) session.use('turn');
    session.tick();
    const d = watch.step();
    if (t >= 30 * hz) turned += d;
    sp[t < 30 * hz ? 0 : 1] += session.speed() / (30 * hz);
  }
  console.log(`w ${wm} seed ${seed}: speed ${sp[0].toFixed(2)} then ${sp[1].toFixed(2)}, turn ${(turned / 30).toFixed(2)} rad/s (lead ${lead}), falls ${watch.falls}`);
}
world.dispose();

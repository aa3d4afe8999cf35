/**
 * How mirror-symmetric the physics is for a controller (src/evolve/hyperneat/mirror.ts): runs FILE's
 * controller and its mirror image from the same rest pose (restNoise 0) and prints, at a few ticks,
 * the largest difference between the mirrored run's inputs and the mirror M of the original's.
 * Near 0 for the first ticks means the body and the map M agree; later the runs part by chaos.
 *
 *   npx tsx scripts/mirror-check.mts public/genomes/arachne-turn-left-handover.json [ticks]
 */
import { readFileSync } from 'node:fs';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { validateGenomeFile } from '../src/evolve/files/genome-file.js';
import { driveControllers, drivePhysics } from '../src/evolve/drive/drive-session.js';
import { ControlLoop, type Phenome } from '../src/evolve/episode/control-loop.js';
import { MIRROR_NEGATED_INPUTS, MirroredPhenome, mirrorSlot } from '../src/evolve/hyperneat/mirror.js';

const file = validateGenomeFile(JSON.parse(readFileSync(process.argv[2], 'utf8')));
const ticks = Number(process.argv[3] ?? 40);
const list = [{ name: 'c', file }];
const ctl = driveControllers(list).get('c')!;
const world = new SpiderWorld(await loadAmmoNode(), { ...drivePhysics(list, 'file'), restNoise: 0 });

function inputsOf(p: Phenome): Float64Array[] {
  const seen: Float64Array[] = [];
  const watched: Phenome = { tick(i, o) { seen.push(Float64Array.from(i)); p.tick(i, o); } };
  world.reset(1);
  while (!world.inControl) world.step(null);
  const loop = new ControlLoop();
  for (let t = 0; t < ticks; t++) loop.tick(world, watched, ctl.oscillator);
  return seen;
}
const a = inputsOf(ctl.phenome);
const b = inputsOf(new MirroredPhenome(ctl.phenome));
for (const t of [0, 1, 2, 5, 10, 20, ticks - 1].filter((t) => t < ticks)) {
  let worst = 0;
  let at = -1;
  for (let i = 0; i < 56; i++) {
    const m = MIRROR_NEGATED_INPUTS.includes(i) ? -a[t][i] : a[t][i];
    const d = Math.abs(b[t][mirrorSlot(i)] - m);
    if (d > worst) { worst = d; at = mirrorSlot(i); }
  }
  console.log(`tick ${t}: largest |mirrored - M(original)| ${worst.toExponential(2)} (input slot ${at})`);
}
world.dispose();

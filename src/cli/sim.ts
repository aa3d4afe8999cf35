/**
 * `arachne sim --seconds 10 [--gain G] [--masses paper|original] [--seed S] [--json]`:
 * prepares the spider, holds the rest pose for the given time, prints its state.
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../sim/load-ammo-node.js';
import { SpiderWorld, POSE_FLOATS } from '../sim/world.js';
import { restPoseActions } from '../sim/rest-pose.js';
import type { MassPreset } from '../sim/params.js';
import { printHelp } from './args.js';

const HELP = `usage: arachne sim [--seconds 10] [--gain G] [--masses paper|original] [--seed S] [--json]

Prepares the spider (1 s into the rest pose), holds the rest pose for the given time in the default
physics and prints the sternum's height (final and lowest), whether it fell and when, control ticks
per second and the final state hash.

options:
  --seconds T    seconds to hold the rest pose, (0, 3600] (default 10)
  --gain G       joint motor gain (1/s; default 16, the paper's is 1)
  --masses M     body masses: paper (default) or original (the original code's)
  --seed S       world reset seed (default 0)
  --json         one line of JSON: sternum_height, min_sternum_height, fell, fell_at, ticks_per_s, hash, ...
  -h, --help     this text

example:
  npx arachne sim --seconds 60 --gain 1 --masses original --json
`;

export async function run(argv: string[]): Promise<number> {
  if (printHelp(argv, HELP)) return 0;
  const { values } = parseArgs({
    args: argv,
    options: {
      seconds: { type: 'string', default: '10' },
      gain: { type: 'string' },
      masses: { type: 'string' },
      order: { type: 'string' },
      seed: { type: 'string', default: '0' },
      json: { type: 'boolean', default: false },
    },
  });
  const seconds = Number(values.seconds);
  if (!(seconds > 0 && seconds <= 3600)) throw new Error('--seconds must be in (0, 3600]');
  const params: Record<string, unknown> = {};
  if (values.gain !== undefined) params.motorGain = Number(values.gain);
  if (values.masses !== undefined) params.massPreset = values.masses as MassPreset;
  if (values.order !== undefined) params.insertionOrder = values.order; // json | original (validated by SpiderWorld)
  const ammo = await loadAmmoNode();
  const world = new SpiderWorld(ammo, params);
  try {
    world.reset(Number(values.seed));
    world.prepare();
    const actions = restPoseActions(world.model);
    const ticks = Math.round(seconds * world.params.controlHz);
    const s = world.model.sternum * POSE_FLOATS;
    let minHeight = Infinity;
    const t0 = performance.now();
    for (let t = 0; t < ticks; t++) {
      world.step(actions);
      minHeight = Math.min(minHeight, world.poses[s + 1]);
    }
    const elapsed = (performance.now() - t0) / 1000;
    const pose = world.poses;
    const out = {
      seconds,
      sternum_height: round(pose[s + 1]),
      min_sternum_height: round(minHeight),
      sternum: [round(pose[s]), round(pose[s + 1]), round(pose[s + 2])],
      fell: world.fell,
      fell_at: world.fell ? world.fellAtTick / world.params.controlHz : null,
      motor_gain: world.params.motorGain,
      masses: world.params.massPreset,
      insertion_order: world.params.insertionOrder,
      ticks,
      ticks_per_s: Math.round(ticks / elapsed),
      hash: world.hash(),
    };
    if (values.json) process.stdout.write(JSON.stringify(out) + '\n');
    else {
      process.stdout.write(`sternum height ${out.sternum_height} (min ${out.min_sternum_height}) after ${seconds} s, fell: ${out.fell}` +
        `${out.fell ? ` at ${out.fell_at?.toFixed(2)} s` : ''}\n${out.ticks_per_s} control ticks/s, hash ${out.hash}\n`);
    }
    return 0;
  } finally {
    world.dispose();
  }
}

function round(v: number): number {
  return Math.round(v * 1e4) / 1e4;
}

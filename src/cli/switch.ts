/**
 * `arachne switch --stand FILE --walk FILE [--interval 5] [--duration 60] [--seed S] [--trace OUT.csv] [--json]`:
 * the paper's loop of walking and standing; prints the four response times
 * averaged over all switches, the number of falls and of switches.
 */
import { parseArgs } from 'node:util';
import { writeFileSync } from 'node:fs';
import { loadAmmoNode } from '../sim/load-ammo-node.js';
import { SpiderWorld } from '../sim/world.js';
import { validateSimParams } from '../sim/params.js';
import { buildPhenome } from '../evolve/hyperneat/controller.js';
import { runSwitchExperiment } from '../evolve/drive/switching.js';
import { controllerSpecOf, type GenomeFile } from '../evolve/files/genome-file.js';
import { readGenomeFile } from './genome-io.js';
import { printHelp } from './args.js';
import { REST_POSE } from '../evolve/drive/controller-set.js';
import { restController } from '../evolve/episode/rest-phenome.js';

const HELP = `usage: arachne switch --stand FILE --walk FILE [--interval 5] [--duration 60] [--seed S] [--trace OUT.csv] [--json]

The paper's control-strategy experiment (section 3.3): one spider, walking first, its controller
switched between the walker and the stander every --interval seconds of simulation time. Both
controllers run in the walker's physics (the walk file's params.sim; a warning says when the stand
file records other physics). Prints the mean response times at the paper's thresholds (walk -> stand:
speed below 1 and below 0.1; stand -> walk: above 0.5 and above 1.5; speed: the horizontal sternum
speed over 1/6 s windows), how many switches reached each, the paper's figures, falls and switches.
A run of D seconds has ceil(D / interval) - 1 switches: 60 s gives 11, 65 s gives 12.

options:
  --stand FILE     the standing controller (a genome file, or "rest": the built-in rest pose, as a
                   controller set's "stand": "rest"; required)
  --walk FILE      the walking controller (a genome file; required); its physics are used for both
  --interval S     seconds between switches, > 0 (default 5)
  --duration D     seconds of control, (0, 3600] (default 60)
  --seed S         world reset seed (default 0)
  --trace OUT.csv  the speed at every control tick: t, speed, mode
  --json           one line of JSON (otherwise the same, indented)
  -h, --help       this text

example:
  npx arachne switch --stand public/genomes/arachne-stander.json --walk public/genomes/arachne-walker.json --interval 5 --duration 65 --json
`;

export async function run(argv: string[]): Promise<number> {
  if (printHelp(argv, HELP)) return 0;
  const { values } = parseArgs({
    args: argv,
    options: {
      stand: { type: 'string' },
      walk: { type: 'string' },
      interval: { type: 'string', default: '5' },
      duration: { type: 'string', default: '60' },
      seed: { type: 'string', default: '0' },
      trace: { type: 'string' },
      json: { type: 'boolean', default: false },
    },
  });
  if (!values.stand || !values.walk) throw new Error('usage: arachne switch --stand FILE --walk FILE [--interval 5] [--duration 60] [--json]');
  const interval = Number(values.interval);
  const duration = Number(values.duration);
  if (!(interval > 0) || !(duration > 0 && duration <= 3600)) throw new Error('--interval must be > 0 and --duration in (0, 3600]');
  const walkFile = readGenomeFile(values.walk);
  // --stand rest: the built-in rest pose, as a controller set's `"stand": "rest"` (controller-set.ts).
  const standFile = values.stand === REST_POSE ? null : readGenomeFile(values.stand);
  // One spider runs both controllers, so one set of physics: the walker's.
  const sim = validateSimParams(walkFile.params.sim);
  if (!sim.ok) throw new Error(`${values.walk}: ${sim.errors.join('; ')}`);
  const standSim = standFile ? validateSimParams(standFile.params.sim) : null;
  const warning = standSim?.ok && JSON.stringify(standSim.params) !== JSON.stringify(sim.params)
    ? 'stand and walk files record different sim params; using the walker\'s' : undefined;
  const ammo = await loadAmmoNode();
  const world = new SpiderWorld(ammo, sim.params);
  try {
    const controller = (f: GenomeFile) => ({
      phenome: buildPhenome(controllerSpecOf({ genome: f.cppn.genome, substrate: f.substrate, controller: f.controller })),
      oscillator: f.controller.oscillator,
    });
    const stand = standFile ? controller(standFile) : restController(world.model);
    const r = runSwitchExperiment(world, controller(walkFile), stand, { interval, duration, seed: Number(values.seed) });
    if (values.trace) {
      writeFileSync(values.trace, 't,speed,mode\n' + r.trace.map((s) => `${s.t.toFixed(4)},${s.speed.toFixed(5)},${s.mode}`).join('\n') + '\n');
    }
    const rt = (k: string) => r.responseTimes[k]?.mean ?? null;
    const out = {
      response_times: {
        walk_to_stand_below_1: rt('walk->stand below 1'),
        walk_to_stand_below_0_1: rt('walk->stand below 0.1'),
        stand_to_walk_above_0_5: rt('stand->walk above 0.5'),
        stand_to_walk_above_1_5: rt('stand->walk above 1.5'),
      },
      reached: Object.fromEntries(Object.entries(r.responseTimes).map(([k, v]) => [k, `${v.reached}/${v.switches}`])),
      paper: { walk_to_stand_below_1: 0.41, walk_to_stand_below_0_1: 1.54, stand_to_walk_above_0_5: 0.09, stand_to_walk_above_1_5: 0.65 },
      falls: r.falls,
      switches: r.switches,
      interval,
      duration,
      ...(warning ? { warning } : {}),
    };
    if (values.json) process.stdout.write(JSON.stringify(out) + '\n');
    else process.stdout.write(JSON.stringify(out, null, 2) + '\n');
    return 0;
  } finally {
    world.dispose();
  }
}

/**
 * Probe (session 23, issue 9): the drive test with a stall watchdog. While W is held and the walker
 * runs, once it has run G s and its mean speed over the last N s is below B, the walker restarts
 * through the set's stand > walk bridge (one tick of the rest pose, clock at its phase).
 *   npx tsx scripts/stall-recover-probe.mts [--set FILE] [--seed 1] [--grace 1.5] [--window 0.5] [--below 0.5] [--off]
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { DriveSession, drivePhysics, sessionSeeds } from '../src/evolve/drive/drive-session.js';
import { randomSchedule, KEY_CONTROLLER } from '../src/evolve/drive/drive-schedule.js';
import { sessionMetrics, summarize, type DriveTrace } from '../src/evolve/drive/drive-metrics.js';
import { DEFAULT_SET, readSet, setControllers } from '../src/cli/drive.js';

const { values } = parseArgs({ options: { set: { type: 'string' }, random: { type: 'string', default: '20' }, minutes: { type: 'string', default: '3' }, seed: { type: 'string', default: '1' },
  grace: { type: 'string', default: '1.5' }, window: { type: 'string', default: '0.5' }, below: { type: 'string', default: '0.5' }, off: { type: 'boolean', default: false } } });
const set = readSet(values.set ?? DEFAULT_SET);
const world = new SpiderWorld(await loadAmmoNode(), drivePhysics(set.list, set.physics));
const session = new DriveSession(world, setControllers(set, world.model), set.transitions, set.steering);
const hz = world.params.controlHz;
const grace = Math.round(Number(values.grace) * hz), win = Math.round(Number(values.window) * hz), below = Number(values.below);
let restarts = 0;
const ms = [];
for (let i = 0; i < Number(values.random); i++) {
  const seeds = sessionSeeds(Number(values.seed), i);
  const holds = randomSchedule(seeds.schedule, Number(values.minutes) * 60);
  session.reset(seeds.reset, 'rest');
  while (!world.inControl) session.tick();
  const trace: DriveTrace = { hz, initial: session.requested, heading0: session.heading(), active: [], running: [], speed: [], heading: [], down: [] };
  let elapsed = 0, tick = 0, walked = 0;
  const ring: number[] = [];
  for (const h of holds) {
    if (h.key !== 'none') session.use(KEY_CONTROLLER[h.key]);
    elapsed += h.seconds;
    for (const end = Math.round(elapsed * hz); tick < end; tick++) {
      const wasFell = world.fell;
      const ran = session.running;
      session.tick();
      const s = session.speed();
      if (session.running === 'walk' && session.requested === 'walk') { walked++; ring.push(s); if (ring.length > win) ring.shift(); } else { walked = 0; ring.length = 0; }
      if (!values.off && walked >= grace && ring.length === win && ring.reduce((a, b) => a + b, 0) / win < below) {
        (session as any).switchTo('walk', 'stand', 'walk');
        restarts++;
        walked = 0; ring.length = 0;
      }
      trace.active.push(session.requested);
      trace.running!.push(ran);
      trace.speed.push(s);
      trace.heading.push(session.heading());
      trace.down.push((world.fell && !wasFell) || (world.fell && session.downNow()));
    }
  }
  ms.push(sessionMetrics(trace));
}
world.dispose();
const r = summarize(ms);
process.stdout.write(JSON.stringify({ seed: values.seed, restarts, falls: r.falls, stalls: r.stalls, stop_p95: r.stop_time_p95, start_p50: r.start_time_p50, start_p95: r.start_time_p95, turn: [r.turn_rate_left, r.turn_rate_right], walk_speed: r.walk_speed_mean }) + '\n');

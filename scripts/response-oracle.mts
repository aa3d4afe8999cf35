/**
 * How fast could any controller stop, or start, the walker from a given state? Bounds for issue 9's
 * stop and start targets, not part of the app.
 *
 * Stops (the default). For each stop-probe state (the set's walker for 5-20 s from a perturbed start, as
 * scripts/stop-probe.mts draws them), a small evolution strategy optimises an open-loop brake for that
 * one state: every joint's target at rest + an offset (40 values) for a held time (1 value, 0-1 s),
 * then the rest pose. Its cost is the drive test's stop time (speed over 1/6 s first below 0.1, 2.5 s
 * if never), plus 1 if the speed rises above 0.15 again 0.3 s or more after the stop, plus 5 for a
 * fall. `--shared` optimises one brake for all the states together (cost: the mean of the worst and
 * the mean of the states' costs; `--test SEEDS` then measures it on other states). Prints one JSON line per state (or one for --shared): the set's
 * stander's stop time, the rest pose's, the optimised brake's, its held time and largest offset.
 *
 * Starts (`--start`). The state: the walker for 5-20 s, then the set's stander for 1-10 s
 * (phase-probe.mts's draw). The open-loop kick is a pose held for 0-1 s, then the walker at a clock
 * phase (a 42nd value, mod 1). Its cost is the drive test's start time (speed first above 1.5, 3 s
 * if never), plus 1 if the walk that follows averages below 1 unit/s over 3 s, plus 5 for a fall.
 * Printed beside it: the set's own start (one tick of the rest pose, then the walker at phase 0.1).
 *   npx tsx scripts/response-oracle.mts [--set FILE] [--seeds 21,23,20,10] [--generations 12] [--shared [--test 9,10,...]] [--start]
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../src/sim/world.js';
import { SpiderDriver, type DriverController } from '../src/evolve/episode/driver.js';
import { drivePhysics } from '../src/evolve/drive/drive-session.js';
import { restController } from '../src/evolve/episode/rest-phenome.js';
import { restPoseActions } from '../src/sim/rest-pose.js';
import { JOINT_SLOT } from '../src/sim/sensors.js';
import { Rng, deriveSeed } from '../src/core/rng.js';
import { startState, stopStateWalkSeconds } from './probe-states.mjs';
import { DEFAULT_SET, readSet, setControllers } from '../src/cli/drive.js';

const { values } = parseArgs({
  options: {
    set: { type: 'string' }, seeds: { type: 'string', default: '21,23,20,10' }, generations: { type: 'string', default: '12' },
    shared: { type: 'boolean', default: false }, test: { type: 'string' }, start: { type: 'boolean', default: false },
  },
});
const seeds = values.seeds.split(',').map(Number);
const generations = Number(values.generations);
const set = readSet(values.set ?? DEFAULT_SET);
const world = new SpiderWorld(await loadAmmoNode(), { ...drivePhysics(set.list, set.physics), restNoise: 0.01 });
const m = world.model;
const J = m.actuated.length;
const hz = world.params.controlHz;
const base = setControllers(set, m);
const rest = restPoseActions(m);

// The open-loop controller: `pose` for `holdTicks` control ticks after it takes over, then the rest pose.
let pose = new Float64Array(J);
let holdTicks = 0;
let ticks = 0;
const openLoop: DriverController = { phenome: { tick: (_in, out) => out.set(ticks++ < holdTicks ? pose : rest, JOINT_SLOT) }, oscillator: 'constant' };
const controllers: [string, DriverController][] = [['walk', base.get('walk')!], ['stand', base.get('stand')!], ['open', openLoop], ['rest', restController(m)]];
const driver = new SpiderDriver(world, new Map(controllers));
const run = (n: number) => { for (let t = 0; t < n; t++) driver.tick(); };

/** Sets the open-loop pose and held time from x (40 offsets from the rest pose, then seconds) and runs it. */
function useOpenLoop(x: Float64Array): void {
  pose = Float64Array.from(rest, (r, j) => Math.max(-1, Math.min(1, r + x[j])));
  holdTicks = Math.round(Math.max(0, Math.min(1, x[J])) * hz);
  ticks = 0;
  driver.use('open');
}

/** Walks state `s`'s lead, then brakes with `x` or, for null, the set's stander. */
function stopCost(s: number, x: Float64Array | null): { seconds: number; cost: number } {
  const walkSeconds = stopStateWalkSeconds(s);
  driver.reset(s);
  while (!world.inControl) driver.tick();
  driver.use('walk');
  run(Math.round(walkSeconds * hz));
  if (x) useOpenLoop(x);
  else driver.use('stand');
  let stop = -1;
  let rebound = 0;
  for (let k = 1; k <= 2.5 * hz; k++) {
    driver.tick();
    const v = driver.speed();
    if (stop < 0 && v < 0.1) stop = k / hz;
    else if (stop > 0 && k / hz > stop + 0.3) rebound = Math.max(rebound, v);
  }
  const seconds = stop < 0 ? 2.5 : stop;
  return { seconds, cost: seconds + (rebound > 0.15 ? 1 : 0) + (world.fell ? 5 : 0) };
}

/** Walks and stands state `s`'s lead, then kicks with `x` before the walker or, for null, starts as the set does. */
function startCost(s: number, x: Float64Array | null): { seconds: number; cost: number } {
  const { walkSeconds, standSeconds } = startState(s);
  driver.reset(s);
  while (!world.inControl) driver.tick();
  driver.use('walk');
  run(Math.round(walkSeconds * hz));
  driver.use('stand');
  run(Math.round(standSeconds * hz));
  let k = 0;
  let start = -1;
  const sample = () => { k++; if (start < 0 && driver.speed() > 1.5) start = k / hz; };
  if (x) useOpenLoop(x);
  else driver.use('rest');
  for (let t = 0; t < (x ? holdTicks : 1); t++) { driver.tick(); sample(); }
  driver.use('walk');
  driver.alignClock(x ? ((x[J + 1] % 1) + 1) % 1 : 0.1);
  const from = k;
  const [x0, , z0] = driver.sternum();
  while (k < from + 3 * hz) { driver.tick(); sample(); }
  const [x1, , z1] = driver.sternum();
  const distance = Math.hypot(x1 - x0, z1 - z0);
  const seconds = start < 0 ? 3 : start;
  return { seconds, cost: seconds + (distance / 3 < 1 ? 1 : 0) + (world.fell ? 5 : 0) };
}

function gauss(r: Rng): number {
  return Math.sqrt(-2 * Math.log(1 - r.next())) * Math.cos(2 * Math.PI * r.next());
}

/** A (3, 10) evolution strategy with one step size, shrunk by 0.85 in a generation that finds nothing better. */
function optimise(cost: (x: Float64Array) => number, x0: Float64Array, rng: Rng, label: string): { x: Float64Array; cost: number } {
  let mean = x0;
  let best = { x: mean, cost: cost(mean) };
  let sigma = 0.15;
  for (let g = 0; g < generations; g++) {
    const pop = Array.from({ length: 10 }, () => {
      const x = Float64Array.from(mean, (v) => v + sigma * gauss(rng));
      return { x, cost: cost(x) };
    }).sort((a, b) => a.cost - b.cost);
    if (pop[0].cost < best.cost) best = pop[0];
    else sigma *= 0.85;
    mean = Float64Array.from(mean, (_, j) => (pop[0].x[j] + pop[1].x[j] + pop[2].x[j]) / 3);
    process.stderr.write(`${label} generation ${g}: best ${best.cost.toFixed(3)}, sigma ${sigma.toFixed(3)}\n`);
  }
  return best;
}

const measure = values.start ? startCost : stopCost;
const x0 = new Float64Array(values.start ? J + 2 : J + 1);
x0[J] = values.start ? 0.2 : 0.3;
if (values.start) x0[J + 1] = 0.1;
const summary = (x: Float64Array) => ({
  held: +x[J].toFixed(3), ...(values.start ? { phase: +(((x[J + 1] % 1) + 1) % 1).toFixed(3) } : {}),
  largest_offset: +Math.max(...Array.from(x.subarray(0, J), Math.abs)).toFixed(3), x: Array.from(x, (v) => +v.toFixed(3)),
});
if (values.shared) {
  const cost = (x: Float64Array) => {
    const c = seeds.map((s) => measure(s, x).cost);
    return 0.5 * Math.max(...c) + 0.5 * (c.reduce((a, b) => a + b, 0) / c.length);
  };
  const b = optimise(cost, x0, new Rng(deriveSeed(99, 0)), 'shared');
  console.log(JSON.stringify({ seeds, set: seeds.map((s) => measure(s, null).seconds), optimised: seeds.map((s) => measure(s, b.x).seconds), ...summary(b.x) }));
  // --test SEEDS: the shared result on states it was not optimised on.
  const test = values.test?.split(',').map(Number) ?? [];
  if (test.length) console.log(JSON.stringify({ test, set: test.map((s) => measure(s, null).seconds), optimised: test.map((s) => measure(s, b.x).seconds), falls: test.filter((s) => measure(s, b.x).cost >= 5).length }));
} else {
  for (const s of seeds) {
    const own = measure(s, null).seconds;
    const restPose = values.start ? undefined : measure(s, new Float64Array(J + 1)).seconds;
    const b = optimise((x) => measure(s, x).cost, Float64Array.from(x0), new Rng(deriveSeed(99, s)), `state ${s}`);
    console.log(JSON.stringify({ seed: s, set: own, ...(restPose !== undefined ? { rest: restPose } : {}), optimised: measure(s, b.x).seconds, cost: b.cost, ...summary(b.x) }));
  }
}
world.dispose();

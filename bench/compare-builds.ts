/**
 * Compares wasm builds of the project's Bullet on the arachnoid scene:
 *   tsx bench/compare-builds.ts [--ticks N] [--rounds R] DIR...
 * Each DIR holds an arachne-ammo.js + arachne-ammo.wasm pair (wasm/dist, or the
 * output of a build.sh run with other flags). Rounds are interleaved across the
 * builds; each round is a fresh SpiderWorld episode (preparation untimed, then
 * N timed control ticks holding the rest pose). Prints best and median ticks
 * per CPU-second of the process (steady when other processes share the cores)
 * and best wall-clock ticks/s,
 * the sternum height and the state hash per build (a flag that changes the
 * physics shows there), and the ratio of each build's best to the first's.
 */
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { parseArgs } from 'node:util';
import type { AmmoModule } from '../src/sim/ammo-types.js';
import { SpiderWorld, POSE_FLOATS } from '../src/sim/world.js';
import { restPoseActions } from '../src/sim/rest-pose.js';

async function loadBuild(dir: string): Promise<AmmoModule> {
  const mod = (await import(pathToFileURL(resolve(dir, 'arachne-ammo.js')).href)) as { default: (o: object) => Promise<AmmoModule> };
  return mod.default({ wasmBinary: readFileSync(resolve(dir, 'arachne-ammo.wasm')), print: () => {}, printErr: () => {} });
}

function episode(ammo: AmmoModule, ticks: number): { rate: number; cpuRate: number; height: number; hash: string } {
  const w = new SpiderWorld(ammo);
  try {
    w.reset(0);
    w.prepare();
    const a = restPoseActions(w.model);
    const c0 = process.cpuUsage();
    const t0 = performance.now();
    for (let t = 0; t < ticks; t++) w.step(a);
    const rate = ticks / ((performance.now() - t0) / 1000);
    const c = process.cpuUsage(c0);
    return { rate, cpuRate: ticks / ((c.user + c.system) / 1e6), height: w.poses[w.model.sternum * POSE_FLOATS + 1], hash: w.hash() };
  } finally {
    w.dispose();
  }
}

const { values, positionals } = parseArgs({
  args: process.argv.slice(2),
  allowPositionals: true,
  options: { ticks: { type: 'string', default: '1200' }, rounds: { type: 'string', default: '7' } },
});
if (positionals.length === 0) {
  process.stderr.write('usage: tsx bench/compare-builds.ts [--ticks N] [--rounds R] DIR...\n');
  process.exit(2);
}
const ticks = Number(values.ticks);
const rounds = Number(values.rounds);
const builds = await Promise.all(positionals.map(loadBuild));
for (const b of builds) episode(b, 120); // warm-up: let the engine tier the code up
const rates = builds.map(() => [] as number[]);
const cpu = builds.map(() => [] as number[]);
const last = builds.map(() => ({ height: 0, hash: '' }));
for (let r = 0; r < rounds; r++) {
  builds.forEach((b, i) => {
    const e = episode(b, ticks);
    rates[i].push(e.rate);
    cpu[i].push(e.cpuRate);
    last[i] = e;
  });
}
const best = rates.map((r) => Math.max(...r));
const cpuBest = cpu.map((r) => Math.max(...r));
const median = (r: number[]): number => [...r].sort((a, b) => a - b)[Math.floor(r.length / 2)];
positionals.forEach((dir, i) => {
  process.stdout.write(`${dir}\tper CPU-s best ${cpuBest[i].toFixed(0)} median ${median(cpu[i]).toFixed(0)} (x first ${(cpuBest[i] / cpuBest[0]).toFixed(3)})` +
    `\twall best ${best[i].toFixed(0)} (x first ${(best[i] / best[0]).toFixed(3)})\tsternum ${last[i].height.toFixed(4)}\thash ${last[i].hash}\n`);
});

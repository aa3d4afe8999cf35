/**
 * One benchmark worker (worker_threads): its own ammo instance and SpiderWorld.
 * Protocol: on start it runs an untimed warm-up episode, builds the world,
 * prepares it and posts {type:'ready'};
 * on {type:'go'} it times `ticks` control ticks holding the rest pose and posts
 * {type:'done', start, end, cpuNs, height, fell, hash} (start/end in epoch ms;
 * cpuNs: CPU time this thread got during the loop, from /proc/thread-self/
 * schedstat on Linux, else null).
 */
import { readFileSync } from 'node:fs';
import { parentPort, workerData } from 'node:worker_threads';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld, POSE_FLOATS } from '../src/sim/world.js';
import { restPoseActions } from '../src/sim/rest-pose.js';
import { createSpiderModel } from '../src/sim/model.js';

/** Nanoseconds this thread has run on a CPU (Linux), or null. Sync fs calls run on the calling thread. */
function threadCpuNs(): number | null {
  try {
    return Number(readFileSync('/proc/thread-self/schedstat', 'utf8').split(' ')[0]);
  } catch {
    return null;
  }
}

const { ticks } = workerData as { ticks: number; entry: string };
const port = parentPort!;
const ammo = await loadAmmoNode();
const actions = restPoseActions(createSpiderModel());
// Warm-up episode (untimed), as the main thread's: V8 first runs wasm in its
// baseline tier and moves hot functions to the optimising tier as they run.
{
  const warm = new SpiderWorld(ammo);
  warm.reset(0);
  warm.prepare();
  for (let t = 0; t < 240; t++) warm.step(actions);
  warm.dispose();
}
const world = new SpiderWorld(ammo);
world.reset(0);
world.prepare();
port.on('message', (msg: { type: string }) => {
  if (msg.type !== 'go') return;
  const cpu0 = threadCpuNs();
  const start = performance.timeOrigin + performance.now();
  for (let t = 0; t < ticks; t++) world.step(actions);
  const end = performance.timeOrigin + performance.now();
  const cpu1 = threadCpuNs();
  const cpuNs = cpu0 === null || cpu1 === null ? null : cpu1 - cpu0;
  const height = world.poses[world.model.sternum * POSE_FLOATS + 1];
  port.postMessage({ type: 'done', start, end, cpuNs, height, fell: world.fell, hash: world.hash() });
  world.dispose();
  port.close();
});
port.postMessage({ type: 'ready' });

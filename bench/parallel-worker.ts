/**
 * One benchmark worker (worker_threads): its own ammo instance and SpiderWorld.
 * Protocol: on start it builds the world, prepares it and posts {type:'ready'};
 * on {type:'go'} it times `ticks` control ticks holding the rest pose and posts
 * {type:'done', start, end, height, fell, hash} (start/end in epoch ms).
 */
import { parentPort, workerData } from 'node:worker_threads';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SpiderWorld, POSE_FLOATS } from '../src/sim/world.js';
import { restPoseActions } from '../src/sim/rest-pose.js';

const { ticks } = workerData as { ticks: number; entry: string };
const port = parentPort!;
const ammo = await loadAmmoNode();
const world = new SpiderWorld(ammo);
world.reset(0);
world.prepare();
const actions = restPoseActions(world.model);
port.on('message', (msg: { type: string }) => {
  if (msg.type !== 'go') return;
  const start = performance.timeOrigin + performance.now();
  for (let t = 0; t < ticks; t++) world.step(actions);
  const end = performance.timeOrigin + performance.now();
  const height = world.poses[world.model.sternum * POSE_FLOATS + 1];
  port.postMessage({ type: 'done', start, end, height, fell: world.fell, hash: world.hash() });
  world.dispose();
  port.close();
});
port.postMessage({ type: 'ready' });

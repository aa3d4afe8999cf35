/**
 * A test-only evaluation worker that misbehaves on purpose: it exits on genome
 * index 1 and never answers genome index 2; everything else is the real handler.
 */
import { parentPort } from 'node:worker_threads';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';
import { createEvalHandler } from '../../src/workers/eval-handler.js';

const port = parentPort!;
const handle = createEvalHandler(() => loadAmmoNode(), (m) => port.postMessage(m));
port.on('message', (m: { type?: string; request?: { index: number } }) => {
  if (m.type === 'evaluate' && m.request?.index === 1) process.exit(3);
  if (m.type === 'evaluate' && m.request?.index === 2) return;
  void handle(m);
});

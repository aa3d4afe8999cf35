/**
 * Evaluation worker for `arachne bench --profile`: the pool's worker (eval-worker-node.ts) with the
 * phenome cache and the wasm network kernel on or off by the entry URL's query (?cache=0|1&kernel=0|1),
 * so one run can compare both.
 */
import { parentPort } from 'node:worker_threads';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { createEvalHandler } from '../src/workers/eval-handler.js';
import { useDenseKernel } from '../src/evolve/hyperneat/dense-kernel.js';

if (!parentPort) throw new Error('profile-worker must run in a worker thread');
const port = parentPort;
const query = new URL(import.meta.url).searchParams;
const cache = query.get('cache') !== '0';
useDenseKernel(query.get('kernel') !== '0');
const handle = createEvalHandler(() => loadAmmoNode(), (m) => port.postMessage(m), cache ? {} : { phenomeCache: 0 });
port.on('message', (m) => void handle(m));

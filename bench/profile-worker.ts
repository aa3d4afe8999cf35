/**
 * Evaluation worker for `arachne bench --profile`: the pool's worker (eval-worker-node.ts) with the
 * phenome cache on or off by the entry URL's query (?cache=0|1), so one run can compare both.
 */
import { parentPort } from 'node:worker_threads';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { createEvalHandler } from '../src/workers/eval-handler.js';

if (!parentPort) throw new Error('profile-worker must run in a worker thread');
const port = parentPort;
const cache = new URL(import.meta.url).searchParams.get('cache') !== '0';
const handle = createEvalHandler(() => loadAmmoNode(), (m) => port.postMessage(m), cache ? {} : { phenomeCache: 0 });
port.on('message', (m) => void handle(m));

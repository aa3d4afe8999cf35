/** Node worker_threads entry for evaluation (the CLI's pool). */
import { parentPort } from 'node:worker_threads';
import { loadAmmoNode } from '../sim/load-ammo-node.js';
import { createEvalHandler } from './eval-handler.js';

if (!parentPort) throw new Error('eval-worker-node must run in a worker thread');
const port = parentPort;
const handle = createEvalHandler(() => loadAmmoNode(), (m) => port.postMessage(m));
port.on('message', (m) => void handle(m));

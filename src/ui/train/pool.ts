/**
 * The page's evaluation pool: the lead's WorkerPool over browser module
 * workers (src/workers/eval-worker.ts), each handed the compiled Bullet module
 * in its init message so no worker fetches or compiles the wasm again.
 */
import { WorkerPool, type PoolWorker } from '../../workers/pool.js';
import { PROTOCOL_VERSION } from '../../workers/protocol.js';
import { ammoModule } from '../wasm.js';

function spawnBrowserWorker(): PoolWorker {
  const w = new Worker(new URL('../../workers/eval-worker.ts', import.meta.url), { type: 'module', name: 'arachne-eval' });
  return {
    postMessage: (m) => w.postMessage(m),
    terminate: () => w.terminate(),
    onMessage: (cb) => w.addEventListener('message', (e) => cb(e.data)),
    onFailure: (cb) => {
      w.addEventListener('error', (e) => { e.preventDefault(); cb(`worker error: ${e.message || 'failed to load'}`); });
      w.addEventListener('messageerror', () => cb('unreadable message from worker'));
    },
  };
}

/** Cores minus one (the page and the live view keep one), at least one. */
export function defaultWorkerCount(): number {
  return Math.max(1, (navigator.hardwareConcurrency || 2) - 1);
}

export async function createBrowserPool(workers: number): Promise<WorkerPool> {
  const wasmModule = await ammoModule();
  return new WorkerPool(spawnBrowserWorker, workers, { init: { v: PROTOCOL_VERSION, type: 'init', wasmModule } });
}

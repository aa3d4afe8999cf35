/** Node side of the pool: worker_threads running eval-worker-node.ts (tsx registered in-thread by the bootstrap). */
import { Worker } from 'node:worker_threads';
import { availableParallelism } from 'node:os';
import { WorkerPool, type PoolOptions, type PoolWorker } from './pool.js';

const ENTRY = new URL('./eval-worker-node.ts', import.meta.url);
const BOOTSTRAP = new URL('./node-worker-bootstrap.mjs', import.meta.url);

/**
 * A worker thread running the TypeScript module `entry`. worker_threads cannot start from a .ts
 * file, so every TypeScript worker (this pool's, the benchmark's, the tests') starts through the
 * one bootstrap, which registers tsx in the thread and imports `entry`; `data` goes along in
 * workerData (with `entry`).
 */
export function startTsWorker(entry: URL, data: Record<string, unknown> = {}): Worker {
  return new Worker(BOOTSTRAP, { workerData: { ...data, entry: entry.href } });
}

export function spawnNodeWorker(entry: URL = ENTRY): PoolWorker {
  const w = startTsWorker(entry);
  return {
    postMessage: (m) => w.postMessage(m),
    terminate: () => void w.terminate(),
    onMessage: (cb) => w.on('message', cb),
    onFailure: (cb) => {
      w.on('error', (e) => cb(`worker error: ${e.message}`));
      w.on('exit', (code) => cb(`worker exited with code ${code}`));
      w.on('messageerror', () => cb('worker sent an unreadable message'));
    },
  };
}

export function createNodePool(workers = Math.max(1, availableParallelism() - 1), options: PoolOptions = {}, entry?: URL): WorkerPool {
  return new WorkerPool(() => spawnNodeWorker(entry), workers, options);
}

// worker_threads cannot start from a .ts file: this plain module (the project's one bootstrap, started by
// startTsWorker in node-pool.ts) registers tsx's loader in the thread, then imports workerData.entry.
import { register } from 'tsx/esm/api';
import { workerData } from 'node:worker_threads';

register();
await import(workerData.entry);

// worker_threads cannot start from a .ts file: this plain module registers tsx's
// loader inside the worker thread, then imports the TypeScript entry named in workerData.
import { register } from 'tsx/esm/api';
import { workerData } from 'node:worker_threads';

register();
await import(workerData.entry);

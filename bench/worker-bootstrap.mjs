// worker_threads cannot start from a .ts file: register tsx's loader inside the
// worker thread, then import the TypeScript entry named in workerData.entry.
import { register } from 'tsx/esm/api';
import { workerData } from 'node:worker_threads';

register();
await import(workerData.entry);

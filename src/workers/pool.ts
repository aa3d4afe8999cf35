/**
 * A pool of evaluation workers behind the Evaluator interface. Platform
 * neutral: it is handed a spawn function (Node worker_threads or browser
 * module workers). Jobs go to whichever worker is free; results are stored by
 * genome index, so the outcome never depends on the number of workers.
 *
 * A worker that crashes, exits or exceeds the timeout is terminated and
 * replaced, and its genome evaluated again (up to maxAttempts); after that the
 * genome scores 0 with the reason recorded and the run goes on.
 */
import type { Evaluator } from '../evolve/train/evaluator.js';
import { failedResult, type EvalRequest, type EvalResult } from '../evolve/train/eval-context.js';
import { PROTOCOL_VERSION, parseFromWorker, type ToWorkerMessage } from './protocol.js';

export interface PoolWorker {
  postMessage(message: ToWorkerMessage): void;
  terminate(): void;
  onMessage(cb: (message: unknown) => void): void;
  /** Crash, exit, or an unreadable message: the worker is no longer usable. */
  onFailure(cb: (reason: string) => void): void;
}

export interface PoolOptions {
  /** Longest one evaluation may take before its worker is replaced (ms). @default 120000 */
  timeoutMs?: number;
  /** Attempts per genome before it scores 0. @default 3 */
  maxAttempts?: number;
  /** Sent to every new worker first (e.g. the compiled wasm module in the browser). */
  init?: ToWorkerMessage;
}

interface Slot {
  worker: PoolWorker;
  job: number | null;
  timer: ReturnType<typeof setTimeout> | null;
}

interface Batch {
  requests: readonly EvalRequest[];
  results: (EvalResult | undefined)[];
  attempts: number[];
  queue: number[];
  done: number;
  onResult?: (r: EvalResult, done: number) => void;
  resolve: (r: EvalResult[]) => void;
  reject: (e: Error) => void;
}

export class BatchCancelledError extends Error {
  override name = 'BatchCancelledError';
}

export class WorkerPool implements Evaluator {
  private readonly slots: Slot[] = [];
  private batch: Batch | null = null;
  private readonly timeoutMs: number;
  private readonly maxAttempts: number;
  /** Workers replaced after a crash or timeout, over the pool's life. */
  replaced = 0;
  private closed = false;

  constructor(private readonly spawn: () => PoolWorker, readonly workers: number, private readonly options: PoolOptions = {}) {
    if (!(workers >= 1)) throw new RangeError('WorkerPool needs at least one worker');
    this.timeoutMs = options.timeoutMs ?? 120_000;
    this.maxAttempts = options.maxAttempts ?? 3;
    for (let i = 0; i < workers; i++) this.slots.push(this.startSlot());
  }

  evaluate(requests: readonly EvalRequest[], onResult?: (r: EvalResult, done: number) => void): Promise<EvalResult[]> {
    if (this.closed) return Promise.reject(new Error('WorkerPool is closed'));
    if (this.batch) return Promise.reject(new Error('WorkerPool: one batch at a time'));
    if (requests.length === 0) return Promise.resolve([]);
    return new Promise((resolve, reject) => {
      this.batch = {
        requests, results: new Array(requests.length), attempts: new Array(requests.length).fill(0),
        queue: requests.map((_, i) => i), done: 0, onResult, resolve, reject,
      };
      for (const slot of this.slots) this.dispatch(slot);
    });
  }

  /**
   * Abandons the current batch: its promise rejects with BatchCancelledError,
   * busy workers are replaced (their answers would arrive late), idle ones stay.
   */
  cancel(): void {
    const b = this.batch;
    if (!b) return;
    this.batch = null;
    for (const slot of this.slots) {
      if (slot.job === null) continue;
      if (slot.timer) clearTimeout(slot.timer);
      slot.timer = null;
      slot.job = null;
      slot.worker.terminate();
      if (!this.closed) this.startSlot(slot);
    }
    b.reject(new BatchCancelledError('evaluation batch cancelled'));
  }

  async close(): Promise<void> {
    this.closed = true;
    for (const s of this.slots) {
      if (s.timer) clearTimeout(s.timer);
      s.worker.terminate();
    }
    this.slots.length = 0;
  }

  /** Spawns a worker into `slot` (a new slot when none is given); callbacks of replaced workers go quiet. */
  private startSlot(existing?: Slot): Slot {
    const worker = this.spawn();
    const slot: Slot = existing ?? { worker, job: null, timer: null };
    slot.worker = worker;
    worker.onMessage((m) => { if (slot.worker === worker) this.handleMessage(slot, m); });
    worker.onFailure((reason) => { if (slot.worker === worker) this.handleFailure(slot, reason); });
    if (this.options.init) worker.postMessage(this.options.init);
    return slot;
  }

  private dispatch(slot: Slot): void {
    const b = this.batch;
    if (!b || slot.job !== null || this.closed) return;
    const job = b.queue.shift();
    if (job === undefined) return;
    slot.job = job;
    b.attempts[job]++;
    slot.timer = setTimeout(() => this.handleFailure(slot, `timed out after ${this.timeoutMs} ms`), this.timeoutMs);
    slot.worker.postMessage({ v: PROTOCOL_VERSION, type: 'evaluate', job, request: b.requests[job] });
  }

  private handleMessage(slot: Slot, raw: unknown): void {
    let msg;
    try {
      msg = parseFromWorker(raw);
    } catch (err) {
      this.handleFailure(slot, (err as Error).message);
      return;
    }
    if (msg.type === 'ready') return;
    if (msg.type === 'error' && msg.job < 0) {
      this.handleFailure(slot, msg.message);
      return;
    }
    if (slot.job === null || msg.job !== slot.job) return; // a late answer to a job already given up
    const job = slot.job;
    // An 'error' for a job is the genome's own fault (e.g. it failed validation): retrying cannot help.
    const result = msg.type === 'result' ? msg.result : failedResult(job, msg.message);
    this.finishJob(slot, job, result);
  }

  private handleFailure(slot: Slot, reason: string): void {
    if (this.closed) return;
    const job = slot.job;
    if (slot.timer) clearTimeout(slot.timer);
    slot.timer = null;
    slot.job = null;
    slot.worker.terminate();
    this.replaced++;
    this.startSlot(slot);
    const b = this.batch;
    if (b && job !== null && b.results[job] === undefined) {
      if (b.attempts[job] < this.maxAttempts) b.queue.unshift(job);
      else this.finishJob(slot, job, failedResult(job, `worker failed ${b.attempts[job]} times (${reason}); fitness set to 0`));
    }
    this.dispatch(slot);
  }

  private finishJob(slot: Slot, job: number, result: EvalResult): void {
    const b = this.batch;
    if (slot.timer) clearTimeout(slot.timer);
    slot.timer = null;
    slot.job = null;
    if (!b) return;
    if (b.results[job] === undefined) {
      b.results[job] = { ...result, index: job };
      b.done++;
      b.onResult?.(b.results[job]!, b.done);
    }
    if (b.done === b.requests.length) {
      this.batch = null;
      b.resolve(b.results as EvalResult[]);
      return;
    }
    this.dispatch(slot);
  }
}

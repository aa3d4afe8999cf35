/**
 * The Evaluator that sends a generation's requests as BullMQ jobs to `arachne worker` processes on
 * any machines, and collects their results in request order, so the Trainer cannot tell it from the
 * local pool, and its results equal a local run's to the bit (evaluation is a pure function of the
 * request).
 *
 * Faults: a job whose worker died is put back by BullMQ's stalled-job check (counted in the batch
 * summary); results arrive as queue events and are also looked up every sweepMs, which catches events
 * missed while Redis was away and re-adds jobs that a Redis restart lost. A job id is a hash of
 * (code, request) (jobs.ts), so a result is counted once however often it is seen, and the jobs a
 * killed trainer left are reused when `--resume` asks for them again. With no worker, it waits and
 * says so.
 */
import { Queue, QueueEvents } from 'bullmq';
import type { Evaluator } from '../evolve/train/evaluator.js';
import { failedResult, type EvalRequest, type EvalResult } from '../evolve/train/eval-context.js';
import { codeFingerprint } from './code-fingerprint.js';
import { CODE_MISMATCH, JOB_FORMAT, JOB_NAME, jobId, parseJobResult, type JobData } from './jobs.js';
import { connectionFor, redactRedisUrl } from './redis-url.js';
import { pingRedis } from './redis-check.js';

export interface QueueEvaluatorOptions {
  url: string;
  queue: string;
  log: (line: string) => void;
  /** How often unfinished jobs are looked up directly. @default 5000 */
  sweepMs?: number;
  /** Time without a result before the trainer says it is waiting (and again every as long). @default 15000 */
  waitNoticeMs?: number;
}

/** What happened to one batch's jobs: results === jobs when it ends. */
export interface BatchCounts {
  jobs: number;
  results: number;
  /** Already done in the queue when the batch was sent (a killed trainer's generation, resumed). */
  reused: number;
  /** Put back in the queue by BullMQ after their worker stopped answering. */
  stalled: number;
  /** Sent again: lost from Redis (restart), or refused by a worker running other code. */
  resent: number;
  /** Failed on a worker (bad job, or its worker died too often): scored 0 with the reason. */
  failed: number;
}

interface Batch {
  ids: string[];
  requests: readonly EvalRequest[];
  positions: Map<string, number[]>;
  results: (EvalResult | undefined)[];
  counts: BatchCounts;
  lastProgress: number;
  lastNotice: number;
  onResult?: (r: EvalResult, done: number) => void;
  resolve: (r: EvalResult[]) => void;
}

const KEEP = { age: 7 * 24 * 3600 };

export class QueueEvaluator implements Evaluator {
  /** Worker processes last seen on the queue (at least 1: the interface counts parallel evaluators). */
  workers = 1;
  lastBatch: BatchCounts | null = null;
  private batch: Batch | null = null;
  private cleanup: Promise<unknown> = Promise.resolve();
  private timer: ReturnType<typeof setInterval> | null = null;
  private sweeping = false;
  /** Jobs being removed and sent again (refused by a worker on other code). */
  private readonly resending = new Set<string>();
  private readonly code = codeFingerprint();
  private readonly sweepMs: number;
  private readonly waitNoticeMs: number;

  private constructor(private readonly queue: Queue, private readonly events: QueueEvents, private readonly opts: QueueEvaluatorOptions) {
    this.sweepMs = opts.sweepMs ?? 5000;
    this.waitNoticeMs = opts.waitNoticeMs ?? 15_000;
    events.on('completed', ({ jobId: id, returnvalue }) => this.settle(id, { value: returnvalue }));
    events.on('failed', ({ jobId: id, failedReason }) => this.settle(id, { failedReason }));
    events.on('stalled', ({ jobId: id }) => {
      const b = this.batch;
      if (!b || !b.positions.has(id) || this.isDone(b, id)) return;
      b.counts.stalled++;
      opts.log(`queue: job ${id} stalled (its worker stopped answering); BullMQ put it back in the queue`);
    });
  }

  static async open(opts: QueueEvaluatorOptions): Promise<QueueEvaluator> {
    await pingRedis(opts.url);
    const connection = connectionFor(opts.url);
    const queue = new Queue(opts.queue, { connection });
    const events = new QueueEvents(opts.queue, { connection });
    let lastError = 0;
    const onError = (err: Error): void => {
      if (Date.now() - lastError < 10_000) return;
      lastError = Date.now();
      opts.log(`redis ${redactRedisUrl(opts.url)}: ${err.message} (retrying)`);
    };
    queue.on('error', onError);
    events.on('error', onError);
    await Promise.all([queue.waitUntilReady(), events.waitUntilReady()]);
    return new QueueEvaluator(queue, events, opts);
  }

  evaluate(requests: readonly EvalRequest[], onResult?: (r: EvalResult, done: number) => void): Promise<EvalResult[]> {
    if (this.batch) return Promise.reject(new Error('QueueEvaluator: one batch at a time'));
    if (requests.length === 0) return Promise.resolve([]);
    const ids = requests.map((r) => jobId(this.code, r));
    const positions = new Map<string, number[]>();
    ids.forEach((id, at) => positions.set(id, [...(positions.get(id) ?? []), at]));
    return new Promise((resolve) => {
      const now = Date.now();
      this.batch = {
        ids, requests, positions, results: new Array(requests.length), onResult, resolve, lastProgress: now, lastNotice: now,
        counts: { jobs: requests.length, results: 0, reused: 0, stalled: 0, resent: 0, failed: 0 },
      };
      void this.start(this.batch);
    });
  }

  async close(): Promise<void> {
    if (this.timer) clearInterval(this.timer);
    this.timer = null;
    await this.cleanup;
    await this.events.close();
    await this.queue.close();
  }

  private async start(b: Batch): Promise<void> {
    this.timer = setInterval(() => void this.sweep(b), this.sweepMs);
    this.sweeping = true; // the look-ups wait until the jobs are sent
    try {
      await this.cleanup;
      // Adding a job whose id exists leaves the existing one as it is: a reused result, or a job under way.
      await this.queue.addBulk([...b.positions.keys()].map((id) => this.job(id, b)));
      const found = await this.lookUp(b, [...b.positions.keys()]);
      b.counts.reused = found;
      if (found) this.opts.log(`queue: ${found} of ${b.counts.jobs} result(s) already in the queue, reused`);
      if (this.batch === b && (await this.countWorkers()) === 0) this.noticeWaiting(b, 0);
    } catch (err) {
      this.opts.log(`queue: sending the jobs failed: ${(err as Error).message} (the next look-up sends what is missing)`);
    } finally {
      this.sweeping = false;
    }
  }

  private job(id: string, b: Batch): { name: string; data: JobData; opts: { jobId: string; attempts: number; removeOnComplete: typeof KEEP; removeOnFail: typeof KEEP } } {
    const request = b.requests[b.positions.get(id)![0]];
    return { name: JOB_NAME, data: { v: JOB_FORMAT, code: this.code, request }, opts: { jobId: id, attempts: 1, removeOnComplete: KEEP, removeOnFail: KEEP } };
  }

  /** Settles the jobs among `ids` that are finished in Redis and re-adds the missing ones; returns how many were finished. */
  private async lookUp(b: Batch, ids: string[]): Promise<number> {
    let finished = 0;
    const missing: string[] = [];
    // The state first (one small call); the job itself, with its data, only once it is finished.
    await Promise.all(ids.map(async (id) => {
      const state = await this.queue.getJobState(id);
      if (state === 'unknown') { missing.push(id); return; }
      if (state !== 'completed' && state !== 'failed') return;
      const job = await this.queue.getJob(id);
      if (!job) { missing.push(id); return; }
      finished++;
      this.settle(id, state === 'completed' ? { value: job.returnvalue } : { failedReason: job.failedReason });
    }));
    const lost = missing.filter((id) => this.batch === b && !this.isDone(b, id));
    if (lost.length) {
      b.counts.resent += lost.length;
      this.opts.log(`queue: ${lost.length} job(s) missing from Redis (restarted or flushed?): sent again`);
      await this.queue.addBulk(lost.map((id) => this.job(id, b)));
    }
    return finished;
  }

  private async sweep(b: Batch): Promise<void> {
    if (this.sweeping || this.batch !== b) return;
    this.sweeping = true;
    try {
      await this.lookUp(b, b.ids.filter((id, at) => b.positions.get(id)![0] === at && !this.isDone(b, id)));
      const now = Date.now();
      if (this.batch === b && now - b.lastProgress >= this.waitNoticeMs && now - b.lastNotice >= this.waitNoticeMs) this.noticeWaiting(b, await this.countWorkers());
    } catch (err) {
      this.opts.log(`queue: looking up jobs failed: ${(err as Error).message} (trying again)`);
    } finally {
      this.sweeping = false;
    }
  }

  private noticeWaiting(b: Batch, workers: number | null): void {
    b.lastNotice = Date.now();
    const left = b.counts.jobs - b.counts.results;
    this.opts.log(workers === 0
      ? `queue: waiting for workers: none is serving queue ${this.opts.queue} (start one: npx arachne worker --redis ${redactRedisUrl(this.opts.url)} --queue ${this.opts.queue}); ${left} job(s) waiting`
      : `queue: waiting: ${left} of ${b.counts.jobs} job(s) unfinished, ${workers ?? 'an unknown number of'} worker(s) on queue ${this.opts.queue}`);
  }

  /** Worker processes on the queue (BullMQ reads Redis' CLIENT LIST); null when the server does not allow it. */
  private async countWorkers(): Promise<number | null> {
    try {
      const n = await this.queue.getWorkersCount();
      this.workers = Math.max(1, n);
      return n;
    } catch {
      return null;
    }
  }

  private isDone(b: Batch, id: string): boolean {
    return b.results[b.positions.get(id)![0]] !== undefined;
  }

  private settle(id: string, outcome: { value: unknown } | { failedReason: string }): void {
    const b = this.batch;
    const at = b?.positions.get(id);
    if (!b || !at || this.isDone(b, id)) return;
    if ('failedReason' in outcome && outcome.failedReason?.startsWith(CODE_MISMATCH)) {
      if (!this.resending.has(id)) void this.resend(b, id, outcome.failedReason);
      return;
    }
    for (const pos of at) {
      let result: EvalResult;
      if ('value' in outcome) {
        try {
          result = parseJobResult(outcome.value, pos);
        } catch (err) {
          result = failedResult(pos, `job ${id}: unreadable result from a worker: ${(err as Error).message}`);
        }
      } else {
        result = failedResult(pos, `job ${id} failed on a worker: ${outcome.failedReason}`);
      }
      if (result.error && 'failedReason' in outcome) b.counts.failed++;
      b.results[pos] = result;
      b.counts.results++;
      b.lastProgress = Date.now();
      b.onResult?.(result, b.counts.results);
    }
    if (b.counts.results === b.requests.length) this.finish(b);
  }

  /** A worker on other code refused the job: remove it and send it again for the workers that match. */
  private async resend(b: Batch, id: string, reason: string): Promise<void> {
    this.resending.add(id);
    b.counts.resent++;
    this.opts.log(`queue: a worker refused job ${id} (${reason}); sent again for the other workers`);
    try {
      await this.queue.remove(id);
      if (this.batch === b && !this.isDone(b, id)) await this.queue.addBulk([this.job(id, b)]);
    } catch (err) {
      this.opts.log(`queue: re-sending ${id} failed: ${(err as Error).message} (the next look-up tries again)`);
    } finally {
      this.resending.delete(id);
    }
  }

  private finish(b: Batch): void {
    if (this.timer) clearInterval(this.timer);
    this.timer = null;
    this.batch = null;
    this.lastBatch = { ...b.counts };
    const c = this.lastBatch;
    this.opts.log(`queue: ${c.jobs} job(s), ${c.results} result(s): ${c.reused} reused, ${c.stalled} stalled and retried, ${c.resent} sent again, ${c.failed} failed`);
    // The batch's jobs are no longer needed once its results are in: remove them (in the background;
    // the next batch and close() wait for it). A half-done batch stays, for a resumed run to reuse.
    const ids = [...b.positions.keys()];
    this.cleanup = Promise.all(ids.map((id) => this.queue.remove(id).catch(() => 0)));
    b.resolve(b.results as EvalResult[]);
  }
}

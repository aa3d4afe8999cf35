/**
 * The serving side of `arachne worker`: a BullMQ Worker whose jobs run in the local evaluation
 * pool's worker threads, one single-thread WorkerPool per unit of concurrency (a WorkerPool runs one
 * batch at a time; here every job is a batch of one). Evaluating off the main thread keeps it free to
 * renew the jobs' locks, so a long episode is never taken for a stalled job.
 *
 * A bad job fails with its reason (UnrecoverableError: no retry) and the worker goes on. A job made
 * by other code fails too, and then the worker stops: its results would differ from the trainer's.
 * A worker killed outright leaves its jobs locked; once the lock expires (stallMs), any other worker's
 * stalled-job check puts them back in the queue.
 */
import { UnrecoverableError, Worker, type Job } from 'bullmq';
import { createNodePool } from '../workers/node-pool.js';
import type { WorkerPool } from '../workers/pool.js';
import type { EvalResult } from '../evolve/train/eval-context.js';
import { codeFingerprint } from './code-fingerprint.js';
import { JobRejected, parseJob } from './jobs.js';
import { connectionFor } from './redis-url.js';
import { pingRedis } from './redis-check.js';

export interface ServeOptions {
  url: string;
  queue: string;
  concurrency: number;
  /** How long a job's lock lasts without renewal: a dead worker's jobs are retried about this long after. @default 30000 */
  stallMs?: number;
  log: (line: string) => void;
}

export interface QueueService {
  /** Stops taking jobs, finishes the running ones, then closes. */
  stop(): Promise<void>;
  /** Resolves with the reason the service stopped by itself (a job made by other code), if it did. */
  readonly stopped: Promise<string | null>;
  readonly served: { completed: number; failed: number };
}

export async function serveQueue(opts: ServeOptions): Promise<QueueService> {
  await pingRedis(opts.url);
  const code = codeFingerprint();
  const pools: WorkerPool[] = Array.from({ length: opts.concurrency }, () => createNodePool(1));
  const free = [...pools];
  const stallMs = opts.stallMs ?? 30_000;
  const served = { completed: 0, failed: 0 };
  /** Seconds each job's evaluation took, by job id, for the log line. */
  const took = new Map<string, number>();
  let stopping: Promise<void> | null = null;
  let resolveStopped: (reason: string | null) => void = () => {};
  const stopped = new Promise<string | null>((resolve) => { resolveStopped = resolve; });

  const processJob = async (job: Job): Promise<EvalResult> => {
    let request;
    try {
      request = parseJob(job.data, code);
    } catch (err) {
      const e = err as Error;
      if (e instanceof JobRejected && e.codeMismatch) void stop(e.message);
      throw new UnrecoverableError(e.message);
    }
    const pool = free.pop();
    // BullMQ runs at most `concurrency` jobs at once, so a pool is always free.
    if (!pool) throw new Error('no free evaluation thread (concurrency exceeded)');
    const t0 = performance.now();
    try {
      const [result] = await pool.evaluate([request]);
      took.set(job.id ?? '', (performance.now() - t0) / 1000);
      return { ...result, index: request.index }; // the pool numbers its batch of one 0
    } finally {
      free.push(pool);
    }
  };

  const worker = new Worker(opts.queue, processJob, {
    connection: connectionFor(opts.url),
    concurrency: opts.concurrency,
    lockDuration: stallMs,
    stalledInterval: Math.max(500, Math.round(stallMs / 2)),
    // A job whose worker died this many times fails (scored 0 by the trainer, as the local pool does).
    maxStalledCount: 3,
    autorun: false,
  });
  let lastError = 0;
  worker.on('error', (err) => {
    if (Date.now() - lastError < 10_000) return;
    lastError = Date.now();
    opts.log(`redis: ${err.message} (retrying)`);
  });
  worker.on('completed', (job, result: EvalResult) => {
    served.completed++;
    const seconds = took.get(job.id ?? '');
    took.delete(job.id ?? '');
    opts.log(`done ${job.id} in ${seconds === undefined ? '?' : seconds.toFixed(2)} s: fitness ${result.fitness.toFixed(4)}${result.error ? ` (${result.error})` : ''}`);
  });
  worker.on('failed', (job, err) => {
    served.failed++;
    opts.log(`rejected ${job?.id ?? '(unknown job)'}: ${err.message}`);
  });

  async function stop(reason: string | null = null): Promise<void> {
    stopping ??= (async () => {
      await worker.close(); // waits for the running jobs
      await Promise.all(pools.map((p) => p.close()));
      resolveStopped(reason);
    })();
    return stopping;
  }

  await worker.waitUntilReady();
  void worker.run().catch((err: Error) => opts.log(`worker loop ended: ${err.message}`));
  return { stop: () => stop(null), stopped, served };
}

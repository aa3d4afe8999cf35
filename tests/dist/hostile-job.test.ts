/**
 * `arachne worker` against jobs nobody should send: each fails with a reason that says what is
 * wrong, and the worker goes on to evaluate the next good job exactly as a local evaluation does.
 * A job made by other evaluation code fails too, and then the worker stops (exit code 3).
 * SIGTERM during a job: the worker finishes it, then exits 0.
 */
import { fileURLToPath } from 'node:url';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { Queue, QueueEvents } from 'bullmq';
import { startRedis, type RedisServer } from './redis-server.js';
import { arachne, type CliProcess } from './cli-process.js';
import { Trainer, defaultTrainConfig } from '../../src/evolve/train/trainer.js';
import { EvalContext } from '../../src/evolve/train/eval-context.js';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';
import { codeFingerprint } from '../../src/dist/code-fingerprint.js';
import { JOB_NAME, jobId } from '../../src/dist/jobs.js';
import { readGenomeFile } from '../../src/cli/genome-io.js';
import { fileRequest } from '../../src/evolve/train/file-request.js';

let redis: RedisServer;
let queue: Queue;
let events: QueueEvents;
let worker: CliProcess;

beforeAll(async () => {
  redis = await startRedis();
  queue = new Queue('hostile', { connection: { url: redis.url } });
  events = new QueueEvents('hostile', { connection: { url: redis.url } });
  await Promise.all([queue.waitUntilReady(), events.waitUntilReady()]);
  worker = arachne(['worker', '--redis', redis.url, '--queue', 'hostile', '--concurrency', '1']);
  await worker.waitFor(/serving queue hostile/);
});

afterAll(async () => {
  worker?.signal('SIGKILL');
  await worker?.exited;
  await events?.close();
  await queue?.close();
  await redis?.stop();
});

/** Adds a job and resolves with its return value, or with `failed: reason`. */
async function outcome(data: unknown, id: string): Promise<unknown> {
  const job = await queue.add(JOB_NAME, data, { jobId: id });
  try {
    return await job.waitUntilFinished(events, 60_000);
  } catch (err) {
    return `failed: ${(err as Error).message}`;
  }
}

describe('arachne worker and hostile jobs', () => {
  it('fails each bad job with its reason and keeps serving; a job from other code stops it', async () => {
    const request = Trainer.create(defaultTrainConfig('walk', { seed: 2, seconds: 1, populationSize: 4 })).requests()[0];
    const code = codeFingerprint();
    const [first, ...rest] = request.genome.connections;
    const dangling = { ...request, genome: { ...request.genome, connections: [{ ...first, to: 99999 }, ...rest] } };

    expect(await outcome({ hello: 'world' }, 'h-shape')).toMatch(/^failed: bad job: v: /);
    expect(await outcome({ v: 1, code, request: { ...request, task: 'fly' } }, 'h-task')).toMatch(/^failed: bad job: bad message to worker: request\.task/);
    expect(await outcome({ v: 1, code, request: dangling }, 'h-genome')).toMatch(/^failed: bad job: bad genome in request 0: .*99999/);
    expect(await outcome({ v: 1, code, request: { ...request, seconds: 1e9 } }, 'h-seconds')).toMatch(/^failed: bad job: .*request\.seconds/);

    // Still serving: a good job's result equals this thread's own evaluation, to the bit.
    const got = await outcome({ v: 1, code, request }, jobId(code, request));
    const ctx = new EvalContext(await loadAmmoNode());
    try {
      expect(got).toEqual(JSON.parse(JSON.stringify(ctx.evaluate(request))));
    } finally {
      ctx.dispose();
    }
    expect(worker.text()).toMatch(/rejected h-genome: bad job: bad genome/);

    expect(await outcome({ v: 1, code: '0123456789abcdef', request }, 'h-code')).toMatch(/^failed: code mismatch: the job was made by evaluation code 0123456789abcdef/);
    expect(await worker.exited).toBe(3);
    expect(worker.text()).toMatch(/stopped: 1 job\(s\) done, 5 rejected; code mismatch/);
  });

  it('SIGTERM during a job: the worker finishes it, then exits 0', async () => {
    const late = arachne(['worker', '--redis', redis.url, '--queue', 'hostile', '--concurrency', '1']);
    try {
      await late.waitFor(/serving queue hostile/);
      // The shipped stander keeps standing: 40 s of physics is a job of a second or more.
      const request = fileRequest(readGenomeFile(fileURLToPath(new URL('../../public/genomes/arachne-stander.json', import.meta.url))), { seconds: 40, stallSeconds: 0, seed: 11 });
      const code = codeFingerprint();
      const job = await queue.add(JOB_NAME, { v: 1, code, request }, { jobId: jobId(code, request) });
      while ((await queue.getActiveCount()) === 0) await new Promise((r) => setTimeout(r, 10));
      late.signal('SIGTERM');
      const result = (await job.waitUntilFinished(events, 60_000)) as { fitness: number };
      expect(result.fitness).toBeGreaterThan(0);
      expect(await late.exited).toBe(0);
      expect(late.text()).toMatch(/SIGTERM: stopping after the running jobs[\s\S]*done eval-0-[\s\S]*stopped: 1 job\(s\) done, 0 rejected/);
    } finally {
      late.signal('SIGKILL');
    }
  });
});

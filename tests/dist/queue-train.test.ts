/**
 * `arachne train --redis` with `arachne worker` processes on a real Redis gives what a local
 * `--workers 2` run gives, to the bit: the same stats (all but the timings), champion and checkpoint;
 * also when a worker is SIGKILLed mid-generation (BullMQ's stalled-job check retries its job, and the
 * jobs done add up to the jobs sent), and when the trainer is SIGKILLed mid-generation and resumed
 * (the jobs it left in the queue are reused), and when Redis restarts mid-generation, losing its jobs.
 *
 * Kept small for a 2-core machine: 8 genomes, 2 generations, 1 s episodes; one worker thread each.
 */
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { startRedis, type RedisServer } from './redis-server.js';
import { arachne, type CliProcess } from './cli-process.js';

const RUN = ['train', '--task', 'walk', '--population', '8', '--generations', '2', '--seconds', '1', '--seed', '5', '--quiet'];

let redis: RedisServer;
let dir: string;
const started: CliProcess[] = [];

function start(args: string[]): CliProcess {
  const p = arachne(args);
  started.push(p);
  return p;
}

function worker(queue: string, ...more: string[]): CliProcess {
  return start(['worker', '--redis', redis.url, '--queue', queue, '--concurrency', '1', '--stall-ms', '2000', ...more]);
}

async function finished(p: CliProcess): Promise<void> {
  const code = await p.exited;
  expect(code, p.text()).toBe(0);
}

/** What must equal the local run: stats without the timings, the champion without its date, the checkpoint. */
function outcome(out: string): { stats: unknown; champion: unknown; checkpoint: string } {
  const stats = (JSON.parse(readFileSync(join(out, 'stats.json'), 'utf8')) as Record<string, unknown>[])
    .map((r) => Object.fromEntries(Object.entries(r).filter(([k]) => !/second/i.test(k)))); // timings differ
  const champion = JSON.parse(readFileSync(join(out, 'champion.json'), 'utf8')) as { provenance?: Record<string, unknown> };
  delete champion.provenance?.date;
  delete champion.provenance?.createdAt;
  return { stats, champion, checkpoint: readFileSync(join(out, 'checkpoint.json'), 'utf8') };
}

/** The trainer's per-batch summaries: `queue: J job(s), R result(s): ...`. */
function summaries(p: CliProcess): { jobs: number; results: number; stalled: number; reused: number }[] {
  return p.lines.flatMap((l) => {
    const m = /^queue: (\d+) job\(s\), (\d+) result\(s\): (\d+) reused, (\d+) stalled/.exec(l);
    return m ? [{ jobs: Number(m[1]), results: Number(m[2]), reused: Number(m[3]), stalled: Number(m[4]) }] : [];
  });
}

const doneLines = (p: CliProcess): number => p.lines.filter((l) => / done eval-/.test(l)).length;

let local: ReturnType<typeof outcome>;

beforeAll(async () => {
  redis = await startRedis();
  dir = mkdtempSync(join(tmpdir(), 'arachne-dist-'));
  const ref = start([...RUN, '--workers', '2', '--out', join(dir, 'local')]);
  await finished(ref);
  local = outcome(join(dir, 'local'));
});

afterAll(async () => {
  for (const p of started) p.signal('SIGKILL');
  await Promise.all(started.map((p) => p.exited));
  await redis?.stop();
  if (dir) rmSync(dir, { recursive: true, force: true });
});

describe('train --redis with arachne worker processes', () => {
  it('waits for workers, saying so, then gives the local run\'s stats, champion and checkpoint; workers stop on SIGTERM', async () => {
    const out = join(dir, 'two');
    const trainer = start([...RUN, '--redis', redis.url, '--queue', 'two', '--out', out]);
    await trainer.waitFor(/waiting for workers: none is serving queue two/);
    const a = worker('two');
    const b = worker('two');
    await finished(trainer);
    expect(outcome(out)).toEqual(local);
    for (const s of summaries(trainer)) expect(s.results).toBe(s.jobs);
    a.signal('SIGTERM');
    b.signal('SIGTERM');
    await Promise.all([finished(a), finished(b)]);
    expect(a.text()).toMatch(/stopped: \d+ job\(s\) done, 0 rejected/);
    // Both served, and between them every job once.
    expect(doneLines(a)).toBeGreaterThan(0);
    expect(doneLines(b)).toBeGreaterThan(0);
    expect(doneLines(a) + doneLines(b)).toBe(summaries(trainer).reduce((n, s) => n + s.jobs, 0));
  });

  it('a worker SIGKILLed mid-generation: its job is retried by the other, the results are the same and the counts add up', async () => {
    const out = join(dir, 'kill');
    const trainer = start([...RUN, '--redis', redis.url, '--queue', 'kill', '--out', out]);
    const a = worker('kill');
    // Right after a job, a worker already holds the next one (BullMQ fetches it as it completes one),
    // and 7 of generation 0's 8 jobs are still to do: killed now, a leaves one job locked.
    await a.waitFor(/ done eval-/);
    a.signal('SIGKILL');
    expect(await a.exited).toBeNull();
    const b = worker('kill');
    await finished(trainer);
    expect(outcome(out)).toEqual(local);
    const batches = summaries(trainer);
    for (const s of batches) expect(s.results).toBe(s.jobs);
    expect(batches.reduce((n, s) => n + s.stalled, 0)).toBeGreaterThanOrEqual(1);
    expect(trainer.text()).toMatch(/job eval-\S+ stalled/);
    // Every job was done once: by a before it was killed, or by b.
    expect(doneLines(a) + doneLines(b)).toBe(batches.reduce((n, s) => n + s.jobs, 0));
    b.signal('SIGTERM');
    await finished(b);
  });

  it('the trainer SIGKILLed mid-generation resumes with --resume, reusing the jobs it left in the queue', async () => {
    const out = join(dir, 'resume');
    const first = start([...RUN, '--redis', redis.url, '--queue', 'resume', '--out', out]);
    const w = worker('resume');
    await first.waitFor(/^gen 0:/);
    const before = doneLines(w);
    // Once the worker has done a job of generation 1: pause it (so that the generation cannot finish),
    // kill the trainer, let the worker go on; the jobs stay in the queue, done or to do.
    await new Promise<void>((resolve) => {
      const t = setInterval(() => { if (doneLines(w) > before) { clearInterval(t); resolve(); } }, 5);
    });
    w.signal('SIGSTOP');
    first.signal('SIGKILL');
    await first.exited;
    w.signal('SIGCONT');
    const second = start([...RUN.filter((a) => a !== '--seed' && a !== '5'), '--redis', redis.url, '--queue', 'resume', '--out', out, '--resume']);
    await finished(second);
    expect(second.text()).toMatch(/resuming walk from generation 1/);
    expect(second.text()).toMatch(/result\(s\) already in the queue, reused/);
    expect(outcome(out)).toEqual(local);
    w.signal('SIGTERM');
    await finished(w);
  });

  it('Redis restarted mid-generation (its jobs lost): the trainer sends them again and the results are the same', async () => {
    const out = join(dir, 'restart');
    const trainer = start([...RUN, '--redis', redis.url, '--queue', 'restart', '--out', out]);
    const w = worker('restart');
    await w.waitFor(/ done eval-/);
    w.signal('SIGSTOP'); // generation 0 stays unfinished while Redis restarts
    await redis.restart();
    w.signal('SIGCONT');
    await finished(trainer);
    expect(trainer.text()).toMatch(/job\(s\) missing from Redis \(restarted or flushed\?\): sent again/);
    expect(outcome(out)).toEqual(local);
    w.signal('SIGTERM');
    await finished(w);
  });
});

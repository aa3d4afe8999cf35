/**
 * `arachne bench --redis URL [--evals N] [--seconds T] [--rounds R] [--max-workers W] [--genome FILE] [--json]`:
 * evaluations per second through the BullMQ queue (src/dist/) against the local pool, on this
 * machine. For w = 1..W: the local pool with w threads, and the queue with w `arachne worker`
 * processes of one thread each (started here, on a queue of their own); the same N requests of
 * FILE's controller (default the shipped rhythm walker, which keeps walking: full T-second episodes,
 * no stall stop), new seeds every round (so no job is ever reused),
 * rounds interleaved local / queue so that load from other processes falls on both alike. Both keep
 * their threads across rounds and get an untimed warm-up round (after it, the genome is decoded in
 * every thread, so a round is physics and the queue's work only: the hardest case for the overhead). Overhead = 1 - queue / local at the
 * same w, from each side's best round; the median rounds are printed too.
 *
 * Wall-clock rates swing with whatever else the machine runs, so each round also counts the CPU time
 * it cost everything involved: this process (the trainer side and the local pool's threads), the
 * worker processes (/proc, Linux) and the Redis server (INFO cpu). CPU-seconds per evaluation, queue
 * against local, is the overhead in work, which other load changes much less.
 */
import { spawn, type ChildProcess } from 'node:child_process';
import { availableParallelism, loadavg } from 'node:os';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { fileRequest } from '../src/evolve/train/file-request.js';
import { readGenomeFile } from '../src/cli/genome-io.js';
import type { EvalRequest } from '../src/evolve/train/eval-context.js';
import type { Evaluator } from '../src/evolve/train/evaluator.js';
import { deriveSeed } from '../src/core/rng.js';
import { createNodePool } from '../src/workers/node-pool.js';
import { QueueEvaluator } from '../src/dist/queue-evaluator.js';
import { checkRedisUrl, redactRedisUrl } from '../src/dist/redis-url.js';
import { readFileSync } from 'node:fs';
import { Redis } from 'ioredis';

const MAIN = fileURLToPath(new URL('../src/cli/main.ts', import.meta.url));
const int = (name: string, s: string | undefined, lo: number, hi: number): number => {
  const n = Number(s);
  if (!Number.isInteger(n) || n < lo || n > hi) throw new Error(`--${name} must be an integer in [${lo}, ${hi}] (got ${s})`);
  return n;
};

interface Row { workers: number; local: number[]; queue: number[]; localCpu: number[]; queueCpu: number[] }

export async function run(argv: string[]): Promise<number> {
  const { values } = parseArgs({
    args: argv,
    options: {
      redis: { type: 'string' },
      evals: { type: 'string', default: '24' },
      seconds: { type: 'string', default: '10' },
      rounds: { type: 'string', default: '3' },
      'max-workers': { type: 'string', default: String(availableParallelism()) },
      genome: { type: 'string', default: fileURLToPath(new URL('../public/genomes/arachne-walker-rhythm.json', import.meta.url)) },
      json: { type: 'boolean', default: false },
    },
  });
  const url = checkRedisUrl(values.redis ?? '');
  const evals = int('evals', values.evals, 1, 10000);
  const seconds = int('seconds', values.seconds, 1, 600);
  const rounds = int('rounds', values.rounds, 1, 100);
  const maxWorkers = int('max-workers', values['max-workers'], 1, 64);
  const log = (s: string): void => void process.stderr.write(s + '\n');
  const queueName = `bench-${process.pid}-${Date.now()}`;
  const file = readGenomeFile(values.genome);
  let round = 0;
  /** N requests of the file's controller with seeds of their own (a new round never reuses a job). */
  const fresh = (): EvalRequest[] => {
    round++;
    return Array.from({ length: evals }, (_, i) => fileRequest(file, { index: i, seconds, stallSeconds: 0, seed: deriveSeed(0x42454e43, round, i) }));
  };
  const procs: ChildProcess[] = [];
  const redisInfo = new Redis(url, { maxRetriesPerRequest: 1 });
  redisInfo.on('error', () => {});
  /** CPU-seconds so far of [this process, the worker processes, the Redis server] (null: unreadable). */
  const cpuNow = async (): Promise<[number, number, number] | null> => {
    const own = process.cpuUsage();
    const workers = procs.map((p) => procCpuSeconds(p.pid));
    const server = await redisCpuSeconds(redisInfo);
    if (server === null || workers.some((w) => w === null)) return null;
    return [(own.user + own.system) / 1e6, workers.reduce((a: number, b) => a + b!, 0), server];
  };
  /** One round: evaluations per wall second, CPU-seconds per evaluation and its parts (this process, workers, Redis). */
  const timeRound = async (ev: Evaluator): Promise<{ rate: number; cpu: number | null; parts: string }> => {
    const reqs = fresh();
    const c0 = await cpuNow();
    const t0 = performance.now();
    await ev.evaluate(reqs);
    const rate = reqs.length / ((performance.now() - t0) / 1000);
    const c1 = await cpuNow();
    if (!c0 || !c1) return { rate, cpu: null, parts: '' };
    const parts = c1.map((c, k) => (c - c0[k]) / reqs.length);
    return { rate, cpu: parts[0] + parts[1] + parts[2], parts: parts.map((x) => x.toFixed(3)).join(' + ') };
  };

  const loadBefore = loadavg()[0];
  // The evaluator's per-batch summaries are left out; its other lines (jobs sent again, waiting) are news.
  const queue = await QueueEvaluator.open({ url, queue: queueName, log: (l) => { if (!/^queue: \d+ job\(s\), /.test(l)) log(l); } });
  const rows: Row[] = [];
  try {
    for (let w = 1; w <= maxWorkers; w++) {
      procs.push(await startWorker(url, queueName));
      const pool = createNodePool(w);
      try {
        await timeRound(pool); // warm-up: threads, wasm, decode caches
        await timeRound(queue);
        const row: Row = { workers: w, local: [], queue: [], localCpu: [], queueCpu: [] };
        for (let r = 0; r < rounds; r++) {
          const l = await timeRound(pool);
          const q = await timeRound(queue);
          checkAlive(procs);
          row.local.push(l.rate);
          row.queue.push(q.rate);
          if (l.cpu !== null && q.cpu !== null) { row.localCpu.push(l.cpu); row.queueCpu.push(q.cpu); }
          log(`${w} worker(s), round ${r + 1}/${rounds}: local pool ${l.rate.toFixed(2)}, queue ${q.rate.toFixed(2)} evals/s` +
            (l.cpu !== null && q.cpu !== null ? `; CPU-s per evaluation (this process + workers + Redis) local ${l.parts}, queue ${q.parts}` : ''));
        }
        rows.push(row);
      } finally {
        await pool.close();
      }
    }
  } finally {
    await queue.close();
    await Promise.all(procs.map(stopWorker));
    redisInfo.disconnect();
  }
  const loadAfter = loadavg()[0];

  const best = (xs: number[]): number => Math.max(...xs);
  const median = (xs: number[]): number => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  const overhead = (r: Row): number => 1 - best(r.queue) / best(r.local);
  const cpuOverhead = (r: Row): number | null => (r.localCpu.length ? median(r.queueCpu) / median(r.localCpu) - 1 : null);
  const pct = (x: number | null): string => (x === null ? '-' : `${(x * 100).toFixed(1)}%`);
  const last = rows[rows.length - 1];
  const lines = [
    `evaluations/s, ${evals} evaluations of ${seconds} s (${values.genome.split('/').pop()}) per round, ${rounds} rounds interleaved (best; median)`,
    'workers  local pool (threads)  queue (worker processes)  overhead  CPU-s/eval local; queue (median)  CPU overhead',
    ...rows.map((r) => `${String(r.workers).padStart(7)}  ${fmt(best(r.local), median(r.local)).padStart(20)}  ${fmt(best(r.queue), median(r.queue)).padStart(24)}  ${pct(overhead(r)).padStart(8)}` +
      `  ${(r.localCpu.length ? `${median(r.localCpu).toFixed(3)}; ${median(r.queueCpu).toFixed(3)}` : '-').padStart(32)}  ${pct(cpuOverhead(r)).padStart(12)}`),
    '',
    `queue overhead with ${last.workers} worker(s): ${pct(overhead(last))} of throughput, ${pct(cpuOverhead(last))} more CPU per evaluation (target <= 5% for 10 s episodes); ` +
      (rows.length > 1 ? `queue with ${last.workers} workers / 1 worker: ${(best(last.queue) / best(rows[0].queue)).toFixed(2)} x` : 'one worker only'),
    `Redis ${redactRedisUrl(url)}; ${availableParallelism()} cores; 1-min load ${loadBefore.toFixed(2)} -> ${loadAfter.toFixed(2)}`,
  ];
  process.stdout.write(lines.join('\n') + '\n');
  if (values.json) {
    process.stdout.write(JSON.stringify({
      evals, seconds, rounds,
      rows: rows.map((r) => ({
        workers: r.workers, local: r.local.map(round3), queue: r.queue.map(round3), overhead: round3(overhead(r)),
        cpu_per_eval_local: r.localCpu.map(round4), cpu_per_eval_queue: r.queueCpu.map(round4), cpu_overhead: cpuOverhead(r) === null ? null : round3(cpuOverhead(r)!),
      })),
      scaling: rows.length > 1 ? round3(best(last.queue) / best(rows[0].queue)) : null,
      load_avg_1min: [round3(loadBefore), round3(loadAfter)],
    }) + '\n');
  }
  return 0;
}

const round3 = (v: number): number => Math.round(v * 1000) / 1000;
const round4 = (v: number): number => Math.round(v * 1e4) / 1e4;

/** A child process's user + system CPU-seconds from /proc (Linux; null elsewhere). */
function procCpuSeconds(pid: number | undefined): number | null {
  try {
    const stat = readFileSync(`/proc/${pid}/stat`, 'utf8');
    const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
    // utime and stime are fields 14 and 15 of stat(5), in clock ticks (100 per second on Linux).
    return (Number(fields[11]) + Number(fields[12])) / 100;
  } catch {
    return null;
  }
}

/** The Redis server's own CPU-seconds (INFO cpu), or null. */
async function redisCpuSeconds(client: Redis): Promise<number | null> {
  try {
    const info = await client.info('cpu');
    const get = (k: string): number => Number(new RegExp(`${k}:([0-9.]+)`).exec(info)?.[1]);
    const total = get('used_cpu_user') + get('used_cpu_sys');
    return Number.isFinite(total) ? total : null;
  } catch {
    return null;
  }
}
const fmt = (b: number, m: number): string => `${b.toFixed(2)}; ${m.toFixed(2)}`;

/** Each worker process's last lines of output, for the error when one stops during the bench. */
const recent = new WeakMap<ChildProcess, string[]>();

/** One `arachne worker --concurrency 1` process, resolved once it serves the queue. */
function startWorker(url: string, queue: string): Promise<ChildProcess> {
  const child = spawn(process.execPath, ['--import', 'tsx', MAIN, 'worker', '--redis', url, '--queue', queue, '--concurrency', '1'], { stdio: ['ignore', 'pipe', 'inherit'] });
  const lines: string[] = [];
  recent.set(child, lines);
  return new Promise((resolve, reject) => {
    child.stdout!.on('data', (d: Buffer) => {
      lines.push(...d.toString().split('\n').filter(Boolean));
      lines.splice(0, Math.max(0, lines.length - 10));
      if (lines.some((l) => l.includes('serving queue'))) resolve(child);
    });
    child.once('exit', (code) => reject(new Error(`arachne worker exited with code ${code}:\n${lines.join('\n')}`)));
  });
}

/** A worker that stopped mid-bench (e.g. refusing jobs of other code: the tree changed since this bench started) voids the figures. */
function checkAlive(procs: readonly ChildProcess[]): void {
  const dead = procs.find((p) => p.exitCode !== null || p.signalCode !== null);
  if (dead) throw new Error(`an arachne worker stopped during the bench (exit code ${dead.exitCode}):\n${(recent.get(dead) ?? []).join('\n')}`);
}

function stopWorker(child: ChildProcess): Promise<void> {
  if (child.exitCode !== null || child.signalCode !== null) return Promise.resolve();
  return new Promise((resolve) => { child.once('exit', () => resolve()); child.kill('SIGTERM'); });
}

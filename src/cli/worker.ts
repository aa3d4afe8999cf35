/**
 * `arachne worker --redis URL [--concurrency N] [--queue NAME] [--stall-ms MS]`: serves evaluation
 * jobs from a BullMQ queue on Redis (src/dist/queue-worker.ts) to trainers started with
 * `arachne train --redis URL`, on any number of machines. SIGTERM or Ctrl-C: stop taking jobs,
 * finish the running ones, exit 0; a second signal exits at once (the queue retries its jobs).
 */
import { parseArgs } from 'node:util';
import { availableParallelism } from 'node:os';
import { intArg, printHelp } from './args.js';
import { DEFAULT_QUEUE } from '../dist/jobs.js';
import { checkQueueName, checkRedisUrl, redactRedisUrl } from '../dist/redis-url.js';
import { codeFingerprint } from '../dist/code-fingerprint.js';

const HELP = `usage: arachne worker --redis URL [--concurrency N] [--queue NAME] [--stall-ms MS]

Takes evaluation jobs from a BullMQ queue on Redis and runs them in this machine's evaluation
threads, for trainers started with \`arachne train --redis URL\`. Every job is validated (the worker
protocol's schemas and the genome checks); a bad job fails with its reason and the worker goes on.
A job made by another revision of Arachne's evaluation code fails too, and the worker then stops
(exit code 3): its results would differ from the trainer's. SIGTERM or Ctrl-C stops after the
running jobs (a second one stops at once; the queue retries those jobs elsewhere).

options:
  --redis URL        redis://[user:password@]host:port[/db], or rediss://... for TLS (required)
  --concurrency N    evaluations at once, one thread each, 1-256 (default: the cores, ${availableParallelism()} here)
  --queue NAME       queue name (default ${DEFAULT_QUEUE}; the trainer's --queue)
  --stall-ms MS      a job's lock; a killed worker's jobs are retried this long after, 1000-600000 (default 30000)
  -h, --help         this text

example:
  npx arachne worker --redis redis://:secret@10.0.0.5:6379 --concurrency 8
`;

export async function run(argv: string[]): Promise<number> {
  if (printHelp(argv, HELP)) return 0;
  const { values } = parseArgs({
    args: argv,
    options: {
      redis: { type: 'string' },
      concurrency: { type: 'string', default: String(availableParallelism()) },
      queue: { type: 'string', default: DEFAULT_QUEUE },
      'stall-ms': { type: 'string', default: '30000' },
    },
  });
  if (values.redis === undefined) throw new Error('--redis URL is required');
  const url = checkRedisUrl(values.redis);
  const concurrency = intArg('concurrency', values.concurrency, 1, 256);
  const stallMs = intArg('stall-ms', values['stall-ms'], 1000, 600_000);
  const queue = checkQueueName(values.queue);
  const { serveQueue } = await import('../dist/queue-worker.js');
  const service = await serveQueue({ url, queue, concurrency, stallMs, log });
  log(`serving queue ${queue} on ${redactRedisUrl(url)} with ${concurrency} evaluation thread(s), evaluation code ${codeFingerprint()}`);

  let signals = 0;
  const onSignal = (name: string): void => {
    if (++signals > 1) process.exit(130);
    log(`${name}: stopping after the running jobs (again to stop now)`);
    void service.stop();
  };
  process.on('SIGTERM', () => onSignal('SIGTERM'));
  process.on('SIGINT', () => onSignal('SIGINT'));
  const reason = await service.stopped;
  log(`stopped: ${service.served.completed} job(s) done, ${service.served.failed} rejected${reason ? `; ${reason}` : ''}`);
  return reason ? 3 : 0;
}

function log(line: string): void {
  process.stdout.write(`${new Date().toISOString()} ${line}\n`);
}

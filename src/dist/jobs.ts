/**
 * What goes through the queue: one evaluation per job, data only. Checked on both sides with the
 * evaluation workers' own schemas (src/workers/protocol.ts): the worker trusts no job, the trainer
 * no result.
 *
 *   job data     { v: 1, code, request }   code: the trainer's code fingerprint; request: an EvalRequest
 *   return value an EvalResult
 *
 * A job's id is a hash of (code, request). The request holds everything its result depends on,
 * the seed derived from (run seed, generation, genome index, draw) among it, so two jobs with one id
 * have one result: a generation left half-done in the queue by a killed trainer is reused, to the
 * bit, when `--resume` sends the same requests again, and a job seen twice is counted once.
 */
import { createHash } from 'node:crypto';
import * as v from 'valibot';
import type { EvalRequest, EvalResult } from '../evolve/train/eval-context.js';
import { PROTOCOL_VERSION, parseFromWorker, parseToWorker } from '../workers/protocol.js';

export const JOB_FORMAT = 1;
export const JOB_NAME = 'evaluate';
export const DEFAULT_QUEUE = 'arachne-eval';
/** Starts the failure reason of a job refused for being made by other code (the trainer re-queues those). */
export const CODE_MISMATCH = 'code mismatch';

export interface JobData {
  v: typeof JOB_FORMAT;
  code: string;
  request: EvalRequest;
}

const JobShape = v.object({
  v: v.literal(JOB_FORMAT),
  code: v.pipe(v.string(), v.regex(/^[0-9a-f]{16}$/)),
  request: v.unknown(),
});

/** Thrown by parseJob: the job can never succeed (a bad job, or one for other code). */
export class JobRejected extends Error {
  override name = 'JobRejected';
  constructor(message: string, readonly codeMismatch = false) {
    super(message);
  }
}

/** Keys sorted at every level, so equal requests hash alike whatever order their keys were set in. */
function canonical(x: unknown): string {
  if (Array.isArray(x)) return `[${x.map(canonical).join(',')}]`;
  if (x !== null && typeof x === 'object') {
    const entries = Object.entries(x as Record<string, unknown>).filter(([, val]) => val !== undefined).sort(([a], [b]) => (a < b ? -1 : a > b ? 1 : 0));
    return `{${entries.map(([k, val]) => `${JSON.stringify(k)}:${canonical(val)}`).join(',')}}`;
  }
  return JSON.stringify(x);
}

/** `eval-<index>-<32 hex digits of SHA-256 over code and request>` (BullMQ ids must not look like integers). */
export function jobId(code: string, request: EvalRequest): string {
  const digest = createHash('sha256').update(code).update('\0').update(canonical(request)).digest('hex');
  return `eval-${request.index}-${digest.slice(0, 32)}`;
}

/** The worker's check of a job: the job envelope, then the protocol's request schema and genome checks. */
export function parseJob(data: unknown, code: string): EvalRequest {
  const shape = v.safeParse(JobShape, data);
  if (!shape.success) {
    const issue = shape.issues[0];
    throw new JobRejected(`bad job: ${v.getDotPath(issue) ?? '(root)'}: ${issue.message}`);
  }
  if (shape.output.code !== code) {
    throw new JobRejected(`${CODE_MISMATCH}: the job was made by evaluation code ${shape.output.code}, this worker runs ${code}; ` +
      'every worker must run the trainer\'s revision of Arachne', true);
  }
  const request = shape.output.request as { index?: unknown } | null;
  const index = typeof request?.index === 'number' ? request.index : -1;
  try {
    const msg = parseToWorker({ v: PROTOCOL_VERSION, type: 'evaluate', job: index, request });
    if (msg.type !== 'evaluate') throw new Error('not an evaluation');
    return msg.request;
  } catch (err) {
    throw new JobRejected(`bad job: ${(err as Error).message}`);
  }
}

/** The trainer's check of a job's return value: the protocol's result schema. */
export function parseJobResult(value: unknown, index: number): EvalResult {
  const msg = parseFromWorker({ v: PROTOCOL_VERSION, type: 'result', job: index, result: value });
  if (msg.type !== 'result') throw new Error('not a result');
  return { ...msg.result, index };
}

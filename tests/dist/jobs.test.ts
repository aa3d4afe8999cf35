/**
 * The queue's job ids and checks (no Redis needed): an id depends on the request's content, not on
 * the order its keys were set in, and differs for another seed, genome or code; the result check is
 * the worker protocol's; queue names and URLs are checked and passwords redacted.
 */
import { describe, expect, it } from 'vitest';
import { Trainer, defaultTrainConfig } from '../../src/evolve/train/trainer.js';
import { jobId, parseJob, parseJobResult, JobRejected } from '../../src/dist/jobs.js';
import { checkQueueName, checkRedisUrl, redactRedisUrl } from '../../src/dist/redis-url.js';
import { codeFingerprint } from '../../src/dist/code-fingerprint.js';

const [a, b] = Trainer.create(defaultTrainConfig('walk', { seed: 4, seconds: 1, populationSize: 4 })).requests();
const code = codeFingerprint();

describe('queue jobs', () => {
  it('ids hash the content: key order does not matter; seed, genome, code do', () => {
    const reordered = Object.fromEntries(Object.entries(a).reverse()) as typeof a;
    expect(jobId(code, reordered)).toBe(jobId(code, a));
    expect(jobId(code, a)).toMatch(/^eval-0-[0-9a-f]{32}$/);
    expect(jobId(code, { ...a, seed: a.seed + 1 })).not.toBe(jobId(code, a));
    expect(jobId(code, { ...b, index: 0 })).not.toBe(jobId(code, a));
    expect(jobId('0123456789abcdef', a)).not.toBe(jobId(code, a));
    expect(code).toMatch(/^[0-9a-f]{16}$/);
  });

  it('parseJob returns the request of a good job and names what is wrong with a bad one', () => {
    expect(parseJob({ v: 1, code, request: a }, code)).toEqual(a);
    expect(() => parseJob(null, code)).toThrow(JobRejected);
    expect(() => parseJob({ v: 2, code, request: a }, code)).toThrow(/bad job: v: /);
    expect(() => parseJob({ v: 1, code, request: { ...a, oscillator: 'laser' } }, code)).toThrow(/request\.oscillator/);
    try {
      parseJob({ v: 1, code: 'ffffffffffffffff', request: a }, code);
      expect.unreachable();
    } catch (err) {
      expect((err as JobRejected).codeMismatch).toBe(true);
      expect((err as Error).message).toMatch(/^code mismatch: /);
    }
  });

  it('parseJobResult takes the protocol\'s results only, numbered by position', () => {
    const result = { index: 9, fitness: 0.5, terms: { distance: 1 }, fell: false, fellAt: null, distance: 1, nan: false, hash: 'ab' };
    expect(parseJobResult(result, 3)).toEqual({ ...result, index: 3 });
    expect(() => parseJobResult({ ...result, fitness: -1 }, 0)).toThrow(/fitness/);
    expect(() => parseJobResult('rm -rf /', 0)).toThrow(/bad message from worker/);
  });

  it('URLs and queue names are checked; passwords never printed', () => {
    expect(checkRedisUrl('rediss://user:pw@example.org:6380/2')).toBe('rediss://user:pw@example.org:6380/2');
    expect(() => checkRedisUrl('http://example.org')).toThrow(/redis:\/\/ or rediss:\/\//);
    expect(() => checkRedisUrl('not a url :secret@')).toThrow(/not a URL/);
    expect(() => checkRedisUrl('not a url :secret@')).not.toThrow(/secret/);
    expect(redactRedisUrl('redis://:s3cret@10.0.0.5:6379')).toBe('redis://:***@10.0.0.5:6379');
    expect(checkQueueName('run-1.a_b')).toBe('run-1.a_b');
    expect(() => checkQueueName('a:b')).toThrow(/--queue/);
  });
});

/**
 * `train --redis URL [--queue NAME]`: the queue evaluator, loaded only when asked for, so that a
 * local run never loads BullMQ.
 */
import type { Evaluator } from '../evolve/train/evaluator.js';
import { checkQueueName, checkRedisUrl, redactRedisUrl } from '../dist/redis-url.js';

export async function openQueueEvaluator(url: string, queue: string, log: (line: string) => void): Promise<Evaluator> {
  checkRedisUrl(url);
  checkQueueName(queue);
  const { QueueEvaluator } = await import('../dist/queue-evaluator.js');
  log(`evaluating through queue ${queue} on ${redactRedisUrl(url)} (workers: npx arachne worker --redis URL --queue ${queue})`);
  return QueueEvaluator.open({ url, queue, log });
}

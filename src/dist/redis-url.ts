/**
 * `--redis URL`: redis://[user:password@]host[:port][/db] or rediss://... (TLS). The URL goes to
 * ioredis as given (it reads the password, the database and TLS from it); here it is only checked,
 * and redacted before it is printed.
 */
import type { ConnectionOptions } from 'bullmq';

export function checkRedisUrl(text: string): string {
  let url: URL;
  try {
    url = new URL(text);
  } catch {
    // Not echoed: it may hold a password.
    throw new Error('--redis: not a URL (expected redis://[user:password@]host:port or rediss://...)');
  }
  if (url.protocol !== 'redis:' && url.protocol !== 'rediss:') throw new Error(`--redis: expected a redis:// or rediss:// URL, got ${url.protocol}//...`);
  if (!url.hostname) throw new Error('--redis: the URL names no host');
  return text;
}

/** The URL with its password replaced by ***, for logs. */
export function redactRedisUrl(text: string): string {
  try {
    const url = new URL(text);
    if (url.password) url.password = '***';
    return url.toString();
  } catch {
    return text.replace(/\/\/[^@/]*@/, '//***@');
  }
}

/**
 * BullMQ connection options: commands wait while Redis is away (maxRetriesPerRequest null) instead of
 * failing, so a Redis restart pauses trainer and workers rather than ending them.
 */
export function connectionFor(url: string): ConnectionOptions {
  return { url: checkRedisUrl(url), maxRetriesPerRequest: null, enableOfflineQueue: true };
}

/** `--queue NAME`: queue names become parts of Redis keys, so they stay plain. */
export function checkQueueName(s: string): string {
  if (!/^[A-Za-z0-9_.-]{1,100}$/.test(s)) throw new Error(`--queue must be 1-100 letters, digits, '_', '.' or '-' (got ${JSON.stringify(s)})`);
  return s;
}

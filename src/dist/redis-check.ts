/**
 * One PING before anything else: a wrong password, host or TLS setting is a clear error at start,
 * not an endless "retrying" (BullMQ's connections wait for Redis forever, which is what a running
 * trainer or worker needs when Redis restarts, but not what a typo needs).
 */
import { Redis } from 'ioredis';
import { redactRedisUrl } from './redis-url.js';

export async function pingRedis(url: string, timeoutMs = 10_000): Promise<void> {
  const client = new Redis(url, { lazyConnect: true, maxRetriesPerRequest: 0, retryStrategy: () => null, connectTimeout: timeoutMs, enableOfflineQueue: false });
  // The first error event says why (WRONGPASS, ECONNREFUSED, a certificate); connect() then only says the connection closed.
  let first: Error | null = null;
  client.on('error', (err: Error) => { first ??= err; });
  try {
    await client.connect();
    await client.ping();
  } catch (err) {
    throw new Error(`cannot use Redis at ${redactRedisUrl(url)}: ${(first ?? (err as Error)).message}`);
  } finally {
    client.disconnect();
  }
}

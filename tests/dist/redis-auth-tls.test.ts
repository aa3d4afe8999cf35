/**
 * Redis URLs with a password and TLS (rediss://) work for trainer and workers alike, the password
 * never shows in their output, and a wrong password is a clear error at start (exit 1), not an
 * endless retry. The server: redis-server with requirepass and TLS only, on a self-signed
 * certificate that the processes trust through NODE_EXTRA_CA_CERTS.
 */
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { startRedis, type RedisServer } from './redis-server.js';
import { arachne, type CliProcess } from './cli-process.js';

const PASSWORD = 'p@ss:w/rd%';
let redis: RedisServer;
let dir: string;
const started: CliProcess[] = [];

beforeAll(async () => {
  redis = await startRedis({ password: PASSWORD, tls: true });
  dir = mkdtempSync(join(tmpdir(), 'arachne-tls-'));
});

afterAll(async () => {
  for (const p of started) p.signal('SIGKILL');
  await Promise.all(started.map((p) => p.exited));
  await redis?.stop();
  if (dir) rmSync(dir, { recursive: true, force: true });
});

describe('rediss:// with a password', () => {
  it('serves a short run, the password redacted; a wrong password stops the worker at once with the reason', async () => {
    expect(redis.url).toMatch(/^rediss:\/\/:[^@]+@127\.0\.0\.1:\d+$/);
    const env = { NODE_EXTRA_CA_CERTS: redis.ca! };
    const start = (args: string[]): CliProcess => { const p = arachne(args, env); started.push(p); return p; };
    const w = start(['worker', '--redis', redis.url, '--queue', 'tls', '--concurrency', '1']);
    const trainer = start(['train', '--task', 'stand', '--population', '4', '--generations', '1', '--seconds', '1', '--seed', '3', '--quiet',
      '--redis', redis.url, '--queue', 'tls', '--out', join(dir, 'run')]);
    expect(await trainer.exited, trainer.text()).toBe(0);
    expect(trainer.text()).toMatch(/queue: 4 job\(s\), 4 result\(s\)/);
    expect(trainer.text()).toContain('rediss://:***@127.0.0.1');
    w.signal('SIGTERM');
    expect(await w.exited, w.text()).toBe(0);
    expect(w.text()).toMatch(/stopped: 4 job\(s\) done/);
    for (const p of [w, trainer]) for (const secret of [PASSWORD, encodeURIComponent(PASSWORD)]) expect(p.text()).not.toContain(secret);

    const wrong = start(['worker', '--redis', redis.url.replace(/:[^:@/]+@/, ':wrong@'), '--concurrency', '1']);
    expect(await wrong.exited).toBe(1);
    expect(wrong.text()).toMatch(/cannot use Redis at rediss:\/\/:\*\*\*@127\.0\.0\.1:\d+\/?: WRONGPASS/);
  });
});

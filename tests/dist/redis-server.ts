/**
 * A real redis-server for the tests: on a free loopback port, without persistence, in a temporary
 * directory; stopped (and the directory removed) by stop(). restart() stops it and starts a fresh
 * one on the same port (everything in it is lost, as with a restart without persistence).
 * Options: a password (requirepass), and TLS only (a self-signed certificate for 127.0.0.1 made
 * with openssl; `ca` is its path, for NODE_EXTRA_CA_CERTS).
 */
import { spawn, spawnSync, type ChildProcess } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export interface RedisOptions {
  password?: string;
  tls?: boolean;
}

export interface RedisServer {
  url: string;
  /** With tls: the certificate file clients must trust. */
  ca?: string;
  port: number;
  restart(): Promise<void>;
  stop(): Promise<void>;
}

/** Fails, saying what to install, when redis-server is missing (CI installs it: .ci/run). */
export function requireRedisServer(): void {
  const r = spawnSync('redis-server', ['--version'], { encoding: 'utf8' });
  if (r.error || r.status !== 0) {
    throw new Error('redis-server is not installed: the distributed-evaluation tests need a real Redis ' +
      '(Debian: apt-get install redis-server; .ci/run installs it when missing)');
  }
}

function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const srv = createServer();
    srv.once('error', reject);
    srv.listen(0, '127.0.0.1', () => {
      const addr = srv.address();
      const port = typeof addr === 'object' && addr ? addr.port : 0;
      srv.close(() => resolve(port));
    });
  });
}

/** A self-signed certificate and key for 127.0.0.1 in `dir`. */
function makeCertificate(dir: string): { cert: string; key: string } {
  const cert = join(dir, 'cert.pem');
  const key = join(dir, 'key.pem');
  const r = spawnSync('openssl', ['req', '-x509', '-newkey', 'rsa:2048', '-nodes', '-keyout', key, '-out', cert, '-days', '1',
    '-subj', '/CN=127.0.0.1', '-addext', 'subjectAltName=IP:127.0.0.1'], { encoding: 'utf8' });
  if (r.error || r.status !== 0) throw new Error(`openssl could not make a test certificate: ${r.error?.message ?? r.stderr}`);
  return { cert, key };
}

function launch(port: number, dir: string, extra: string[]): Promise<ChildProcess> {
  const child = spawn('redis-server', [...extra, '--bind', '127.0.0.1', '--save', '', '--appendonly', 'no', '--dir', dir], { stdio: ['ignore', 'pipe', 'pipe'] });
  return new Promise((resolve, reject) => {
    let out = '';
    const timer = setTimeout(() => { child.kill('SIGKILL'); reject(new Error(`redis-server did not start on port ${port}:\n${out}`)); }, 15_000);
    child.stdout!.on('data', (d: Buffer) => {
      out += d.toString();
      if (out.includes('Ready to accept connections')) { clearTimeout(timer); resolve(child); }
    });
    child.once('exit', (code) => { clearTimeout(timer); reject(new Error(`redis-server exited with code ${code}:\n${out}`)); });
  });
}

function halt(child: ChildProcess): Promise<void> {
  if (child.exitCode !== null || child.signalCode !== null) return Promise.resolve();
  return new Promise((resolve) => {
    child.once('exit', () => resolve());
    child.kill('SIGTERM');
  });
}

export async function startRedis(opts: RedisOptions = {}): Promise<RedisServer> {
  requireRedisServer();
  const dir = mkdtempSync(join(tmpdir(), 'arachne-redis-'));
  const port = await freePort();
  const tls = opts.tls ? makeCertificate(dir) : null;
  const extra = [
    ...(tls ? ['--port', '0', '--tls-port', String(port), '--tls-cert-file', tls.cert, '--tls-key-file', tls.key, '--tls-auth-clients', 'no'] : ['--port', String(port)]),
    ...(opts.password !== undefined ? ['--requirepass', opts.password] : []),
  ];
  let child = await launch(port, dir, extra);
  const auth = opts.password !== undefined ? `:${encodeURIComponent(opts.password)}@` : '';
  return {
    url: `${tls ? 'rediss' : 'redis'}://${auth}127.0.0.1:${port}`,
    ...(tls ? { ca: tls.cert } : {}),
    port,
    async restart() {
      await halt(child);
      child = await launch(port, dir, extra);
    },
    async stop() {
      await halt(child);
      rmSync(dir, { recursive: true, force: true });
    },
  };
}

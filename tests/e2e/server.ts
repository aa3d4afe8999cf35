/**
 * Builds the page (vite build into a temp dir) and serves it from a tiny static
 * server on 127.0.0.1 with no special headers: the same conditions as a plain
 * static host such as GitHub Pages.
 *
 * The build runs once per test run, in the e2e project's global setup
 * (tests/e2e/global-setup.ts), which hands its directory to every e2e file
 * through vitest's provide/inject. ARACHNE_E2E_DIST=DIR keeps the build in DIR
 * and reuses it on later runs (delete DIR/index.html to force a rebuild).
 */
import { createServer, type Server } from 'node:http';
import { existsSync, mkdtempSync, readFileSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { extname, join, normalize } from 'node:path';
import { inject } from 'vitest';
import { build } from 'vite';

declare module 'vitest' {
  export interface ProvidedContext {
    /** The page built by the e2e global setup ('' when the e2e tests are skipped). */
    e2eDist: string;
  }
}

const TYPES: Record<string, string> = {
  '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.json': 'application/json',
  '.wasm': 'application/wasm', '.png': 'image/png', '.svg': 'image/svg+xml',
};

/** Builds the page into a fresh temp dir (or ARACHNE_E2E_DIST, reused when already built); `owned`: remove it afterwards. */
export async function buildDist(): Promise<{ dir: string; owned: boolean }> {
  const kept = process.env.ARACHNE_E2E_DIST;
  const dir = kept ?? mkdtempSync(join(tmpdir(), 'arachne-dist-'));
  if (!kept || !existsSync(join(dir, 'index.html'))) {
    try {
      await build({ logLevel: 'error', build: { outDir: dir, emptyOutDir: true } });
    } catch (e) {
      if (!kept) rmSync(dir, { recursive: true, force: true });
      throw e;
    }
  }
  return { dir, owned: !kept };
}

/** The directory the global setup built; a test file run under another config gets an error saying so. */
export function builtDist(): string {
  const dir = inject('e2eDist');
  if (!dir || !existsSync(join(dir, 'index.html'))) {
    throw new Error('e2e: no built page; the e2e project\'s globalSetup (tests/e2e/global-setup.ts, see vitest.config.ts) builds it');
  }
  return dir;
}

export async function serve(root: string): Promise<{ url: string; close(): Promise<void> }> {
  const server: Server = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url ?? '/', 'http://x').pathname);
    let file = normalize(join(root, path));
    if (!file.startsWith(root)) { res.writeHead(403).end(); return; }
    if (existsSync(file) && statSync(file).isDirectory()) file = join(file, 'index.html');
    if (!existsSync(file)) { res.writeHead(404).end('not found'); return; }
    res.writeHead(200, { 'content-type': TYPES[extname(file)] ?? 'application/octet-stream' });
    res.end(readFileSync(file));
  });
  await new Promise<void>((ok) => server.listen(0, '127.0.0.1', ok));
  const addr = server.address();
  const port = typeof addr === 'object' && addr ? addr.port : 0;
  return { url: `http://127.0.0.1:${port}/`, close: () => new Promise((ok) => server.close(() => ok())) };
}

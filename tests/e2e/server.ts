/**
 * Builds the page once per test run (vite build into a temp dir) and serves it
 * from a tiny static server on 127.0.0.1 with no special headers: the same
 * conditions as a plain static host such as GitHub Pages.
 */
import { createServer, type Server } from 'node:http';
import { existsSync, mkdtempSync, readFileSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { extname, join, normalize } from 'node:path';
import { build } from 'vite';

const TYPES: Record<string, string> = {
  '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.json': 'application/json',
  '.wasm': 'application/wasm', '.png': 'image/png', '.svg': 'image/svg+xml',
};

let built: Promise<string> | null = null;

/** One build per process, shared by the e2e files that run in it. */
export function buildOnce(): Promise<string> {
  built ??= (async () => {
    const outDir = process.env.ARACHNE_E2E_DIST ?? mkdtempSync(join(tmpdir(), 'arachne-dist-'));
    if (!process.env.ARACHNE_E2E_DIST || !existsSync(join(outDir, 'index.html'))) {
      await build({ logLevel: 'error', build: { outDir, emptyOutDir: true } });
    }
    return outDir;
  })();
  return built;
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

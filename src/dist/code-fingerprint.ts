/**
 * A fingerprint of the code an evaluation's result depends on: src/core, src/sim, src/evolve and the
 * Bullet build in wasm/dist. Trainer and workers compute it at start; a job carries the trainer's,
 * and a worker running other code refuses it, because "identical to a local run" only holds when
 * every machine evaluates with the same code. Line endings are normalised, so a checkout with CRLF
 * endings (git on Windows) has the same fingerprint as one with LF.
 */
import { createHash } from 'node:crypto';
import { readdirSync, readFileSync } from 'node:fs';
import { join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const PARTS = ['src/core', 'src/sim', 'src/evolve', 'wasm/dist'];

function filesUnder(dir: string): string[] {
  return readdirSync(dir, { withFileTypes: true }).flatMap((e) => {
    const path = join(dir, e.name);
    return e.isDirectory() ? filesUnder(path) : e.isFile() ? [path] : [];
  });
}

let cached: string | null = null;

/** 16 hex digits of SHA-256 over the sorted paths and contents. */
export function codeFingerprint(): string {
  if (cached) return cached;
  const hash = createHash('sha256');
  const files = PARTS.flatMap((p) => filesUnder(join(ROOT, p))).map((f) => relative(ROOT, f).split('\\').join('/')).sort();
  for (const rel of files) {
    let bytes: Buffer = readFileSync(join(ROOT, rel));
    if (!rel.endsWith('.wasm')) bytes = Buffer.from(bytes.toString('utf8').replace(/\r\n/g, '\n'), 'utf8');
    hash.update(rel).update('\0').update(String(bytes.length)).update('\0').update(bytes);
  }
  cached = hash.digest('hex').slice(0, 16);
  return cached;
}

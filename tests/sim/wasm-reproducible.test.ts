/**
 * The committed wasm artifacts reproduce: `bash wasm/build.sh --check` rebuilds
 * Bullet 3.24 and the bindings from scratch into a temporary directory and
 * compares SHA-256 sums with wasm/dist/SHA256SUMS.
 *
 * Opt-in: it needs Debian's emscripten (emcc) and takes a minute or more on
 * two cores, so it runs only when emcc is on PATH and ARACHNE_CHECK_WASM=1:
 *   ARACHNE_CHECK_WASM=1 npx vitest run tests/sim/wasm-reproducible.test.ts
 * Note: the check recompiles every object into wasm/build (unless
 * ARACHNE_WASM_REUSE_OBJ=1); wasm/dist is never touched.
 */
import { describe, expect, it } from 'vitest';
import { spawnSync, execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';

const ROOT = fileURLToPath(new URL('../../', import.meta.url));

function hasEmcc(): boolean {
  try {
    execFileSync('sh', ['-c', 'command -v emcc'], { stdio: 'ignore' });
    return true;
  } catch {
    return false;
  }
}

const enabled = process.env.ARACHNE_CHECK_WASM === '1';
const emcc = hasEmcc();
const reason = !emcc ? 'emcc not found on PATH' : !enabled ? 'set ARACHNE_CHECK_WASM=1 to run it (about a minute or more)' : '';

describe('wasm build', () => {
  it.skipIf(!enabled || !emcc)(`reproduces the committed artifacts${reason ? ` (skipped: ${reason})` : ''}`, () => {
    const r = spawnSync('bash', ['wasm/build.sh', '--check'], { cwd: ROOT, encoding: 'utf8', timeout: 45 * 60_000 });
    const out = `${r.stdout}\n${r.stderr}`;
    if (r.status !== 0) console.error(out.slice(-4000));
    expect(r.status).toBe(0);
    expect(out).toContain('wasm rebuild reproduces the committed artifacts');
  }, 50 * 60_000);
});

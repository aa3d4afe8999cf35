/**
 * `arachne bench` on a machine without Debian's libbullet-dev: the native row is skipped with what
 * to install, and the wasm and stock ammo.js rows still run. pkg-config is pointed at an empty
 * directory and the harness cache at a fresh one, so the test sees that machine wherever it runs.
 */
import { execFile } from 'node:child_process';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { describe, expect, it } from 'vitest';

const BIN = new URL('../../bin/arachne.mjs', import.meta.url).pathname;

describe('arachne bench without native Bullet', () => {
  it('says what to install and still measures the wasm build and stock ammo.js', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'arachne-bench-test-'));
    const env = { ...process.env, PKG_CONFIG_LIBDIR: join(dir, 'pkgconfig'), PKG_CONFIG_PATH: '', TMPDIR: dir };
    const args = ['bench', '--ticks', '30', '--rounds', '1', '--parallel-rounds', '1', '--max-workers', '1', '--json'];
    const { stdout, stderr } = await promisify(execFile)(process.execPath, [BIN, ...args], { env, timeout: 120_000 });
    expect(stderr).toMatch(/native Bullet row skipped: .*(bullet|g\+\+|pkg-config)/);
    expect(stderr).toContain('apt-get install g++ pkg-config libbullet-dev');
    const out = JSON.parse(stdout.trim().split('\n').pop()!);
    expect(out.native_ticks_per_s).toBeNull();
    expect(out.native_skipped).toMatch(/bullet|g\+\+|pkg-config/);
    expect(out.ticks_per_s).toBeGreaterThan(0);
    expect(out.stock_ammo_ticks_per_s).toBeGreaterThan(0);
    expect(out.fell).toEqual({ ours: false, native: null, stock_ammo: false });
    expect(stdout).toMatch(/ours \(wasm, 1 thread\)[\s\S]*stock ammo\.js/);
  });
});

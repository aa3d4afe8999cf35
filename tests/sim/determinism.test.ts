/**
 * Determinism of the physics: the same action sequence gives the same state
 * hash in one process, in a separate process (fresh wasm instance, fresh JIT),
 * in worker_threads running at the same time, and with another world stepped
 * in between (no state shared between worlds of one instance).
 */
import { describe, expect, it, beforeAll } from 'vitest';
import { execFile } from 'node:child_process';
import { createRequire } from 'node:module';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { promisify } from 'node:util';
import { startTsWorker } from '../../src/workers/node-pool.js';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';
import type { AmmoModule } from '../../src/sim/ammo-types.js';
import { SpiderWorld } from '../../src/sim/world.js';
import { Rng } from '../../src/core/rng.js';
import { runSequence } from './fixtures/hash-run.js';

const require = createRequire(import.meta.url);
const FIXTURE = fileURLToPath(new URL('./fixtures/hash-run.ts', import.meta.url));
const SEED = 11;
const TICKS = 300; // 5 s of control after the 1 s preparation

let ammo: AmmoModule;
let reference: string;
beforeAll(async () => {
  ammo = await loadAmmoNode();
  reference = runSequence(ammo, SEED, TICKS);
});

function inWorker(seed: number, ticks: number): Promise<string> {
  // worker_threads cannot start from .ts: the project's one bootstrap registers tsx inside the thread first.
  const w = startTsWorker(pathToFileURL(FIXTURE), { hashRun: true, seed, ticks });
  return new Promise<string>((resolve, reject) => {
    w.once('message', (m: { hash: string }) => resolve(m.hash));
    w.once('error', reject);
    w.once('exit', (code) => reject(new Error(`worker exited with code ${code} before answering`)));
  }).finally(() => void w.terminate());
}

describe('determinism', () => {
  it('repeats the hash in one process and separates different sequences', () => {
    expect(reference).toMatch(/^[0-9a-f]{16}$/);
    expect(runSequence(ammo, SEED, TICKS)).toBe(reference);
    // The hash must see the state: another seed or one tick fewer changes it.
    expect(runSequence(ammo, SEED + 1, TICKS)).not.toBe(reference);
    expect(runSequence(ammo, SEED, TICKS - 1)).not.toBe(reference);
  });

  it('gives the same hash in a child process', async () => {
    const tsxCli = require.resolve('tsx/cli');
    const { stdout } = await promisify(execFile)(process.execPath, [tsxCli, FIXTURE, String(SEED), String(TICKS)], { timeout: 30_000 });
    expect(JSON.parse(stdout.trim().split('\n').pop()!).hash).toBe(reference);
  });

  it('gives the same hash in two worker_threads running at once', async () => {
    const hashes = await Promise.all([inWorker(SEED, TICKS), inWorker(SEED, TICKS)]);
    expect(hashes).toEqual([reference, reference]);
  });

  it('is not disturbed by another world stepped in between in the same instance', () => {
    const hashAlone = runSequence(ammo, SEED, 120);
    const b = new SpiderWorld(ammo);
    const other = new SpiderWorld(ammo);
    try {
      other.reset(3);
      other.prepare();
      b.reset(SEED);
      b.prepare();
      // runSequence's actions, with `other` stepped after every tick of `b`.
      const rng = new Rng(SEED);
      const actions = new Float64Array(b.model.actuated.length);
      const junk = new Float64Array(actions.length).fill(0.7);
      for (let t = 0; t < 120; t++) {
        if (t % 10 === 0) for (let j = 0; j < actions.length; j++) actions[j] = rng.uniform(-1, 1);
        b.step(actions);
        other.step(junk);
      }
      expect(b.hash()).toBe(hashAlone);
    } finally {
      b.dispose();
      other.dispose();
    }
  });
});

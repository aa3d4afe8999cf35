/** Node-only: reads the committed wasm artifact and instantiates it (CLI, tests, worker_threads). */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { instantiateAmmo } from './ammo.js';
import type { AmmoModule } from './ammo-types.js';

export const WASM_PATH = fileURLToPath(new URL('../../wasm/dist/arachne-ammo.wasm', import.meta.url));

let cached: Promise<AmmoModule> | null = null;

/** One ammo instance per thread is enough: every SpiderWorld frees what it creates. */
export function loadAmmoNode(): Promise<AmmoModule> {
  cached ??= instantiateAmmo({ wasmBinary: readFileSync(WASM_PATH) });
  return cached;
}

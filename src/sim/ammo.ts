/**
 * Instantiates the project's Bullet build (wasm/dist/arachne-ammo.{js,wasm}).
 * The emscripten glue never fetches or reads files: the caller hands it the
 * wasm bytes or an already compiled WebAssembly.Module (Node: load-ammo-node.ts;
 * browser workers: a module compiled once and posted to every worker).
 */
import createArachneAmmo from '../../wasm/dist/arachne-ammo.js';
import type { AmmoModule } from './ammo-types.js';

export type AmmoSource = { wasmBinary: Uint8Array | ArrayBuffer } | { wasmModule: WebAssembly.Module };

/** The build's identity, recorded in genome provenance (first 16 hex digits of the wasm's SHA-256). */
export { WASM_BUILD_ID } from './wasm-build-id.js';

export async function instantiateAmmo(source: AmmoSource): Promise<AmmoModule> {
  const options: Record<string, unknown> = {
    print: () => {},
    printErr: (msg: string) => console.error(`[ammo] ${msg}`),
  };
  if ('wasmModule' in source) {
    const module = source.wasmModule;
    options.instantiateWasm = (imports: WebAssembly.Imports, done: (instance: WebAssembly.Instance) => void) => {
      WebAssembly.instantiate(module, imports).then(done, (err) => console.error('[ammo] instantiate failed', err));
      return {};
    };
  } else {
    options.wasmBinary = source.wasmBinary;
  }
  return (await (createArachneAmmo as (o: object) => Promise<AmmoModule>)(options)) as AmmoModule;
}

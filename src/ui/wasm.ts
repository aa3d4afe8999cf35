/**
 * The Bullet build, compiled once on the page and posted (as a WebAssembly.Module)
 * to every worker: each worker instantiates without fetching or compiling again.
 * Compiled from bytes rather than compileStreaming, so a static host that serves
 * .wasm with the wrong MIME type still works.
 */
import wasmUrl from '../../wasm/dist/arachne-ammo.wasm?url';

let compiled: Promise<WebAssembly.Module> | null = null;

export function ammoModule(): Promise<WebAssembly.Module> {
  compiled ??= (async () => {
    const res = await fetch(wasmUrl);
    if (!res.ok) throw new Error(`could not load the physics engine (${wasmUrl}): HTTP ${res.status}`);
    return WebAssembly.compile(await res.arrayBuffer());
  })();
  return compiled;
}

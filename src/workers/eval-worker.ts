/** Browser module-worker entry for evaluation (the page's pool). Bullet arrives compiled in the init message. */
import { instantiateAmmo } from '../sim/ammo.js';
import { createEvalHandler } from './eval-handler.js';

const scope = self as unknown as { postMessage(m: unknown): void; onmessage: ((e: MessageEvent) => void) | null };
const handle = createEvalHandler(
  (wasmModule) => {
    if (!wasmModule) return Promise.reject(new Error('worker not initialised: send init with the compiled wasm module first'));
    return instantiateAmmo({ wasmModule });
  },
  (m) => scope.postMessage(m),
);
scope.onmessage = (e) => void handle(e.data);

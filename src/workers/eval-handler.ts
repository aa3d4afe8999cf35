/**
 * What every evaluation worker does, whatever the platform: validate the
 * message, run the pure evaluation, answer. A bad message is answered with an
 * error naming the problem, never a crash.
 */
import type { AmmoModule } from '../sim/ammo-types.js';
import { EvalContext, type EvalContextOptions } from '../evolve/train/eval-context.js';
import { PROTOCOL_VERSION, parseToWorker, type FromWorkerMessage } from './protocol.js';

/** `options`: the EvalContext's (benchmarks turn the phenome cache off to compare). */
export function createEvalHandler(loadAmmo: (wasmModule?: WebAssembly.Module) => Promise<AmmoModule>, reply: (m: FromWorkerMessage) => void, options: EvalContextOptions = {}) {
  let ctx: Promise<EvalContext> | null = null;
  return async (raw: unknown): Promise<void> => {
    let job = -1;
    try {
      const msg = parseToWorker(raw);
      if (msg.type === 'init') {
        ctx ??= loadAmmo(msg.wasmModule).then((ammo) => new EvalContext(ammo, options));
        await ctx;
        reply({ v: PROTOCOL_VERSION, type: 'ready' });
        return;
      }
      job = msg.job;
      ctx ??= loadAmmo().then((ammo) => new EvalContext(ammo, options));
      const result = (await ctx).evaluate(msg.request);
      reply({ v: PROTOCOL_VERSION, type: 'result', job, result });
    } catch (err) {
      reply({ v: PROTOCOL_VERSION, type: 'error', job, message: err instanceof Error ? err.message : String(err) });
    }
  };
}

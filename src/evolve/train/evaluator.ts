/**
 * One Evaluator interface; the evolution loop never knows which it has
 * (SharpNEAT's serial / parallel split). Results come back in request order.
 */
import type { AmmoModule } from '../../sim/ammo-types.js';
import { EvalContext, type EvalRequest, type EvalResult } from './eval-context.js';

export interface Evaluator {
  readonly workers: number;
  evaluate(requests: readonly EvalRequest[], onResult?: (r: EvalResult, done: number) => void): Promise<EvalResult[]>;
  close(): Promise<void>;
}

export class SerialEvaluator implements Evaluator {
  readonly workers = 1;
  private readonly ctx: EvalContext;

  constructor(ammo: AmmoModule) {
    this.ctx = new EvalContext(ammo);
  }

  async evaluate(requests: readonly EvalRequest[], onResult?: (r: EvalResult, done: number) => void): Promise<EvalResult[]> {
    const out: EvalResult[] = [];
    for (const req of requests) {
      const r = this.ctx.evaluate(req);
      out.push(r);
      onResult?.(r, out.length);
      // Give the event loop a turn between evaluations: otherwise a whole serial run is one chain of
      // microtasks, and Ctrl-C handlers and progress redraws never get to run.
      await new Promise<void>((resolve) => setTimeout(resolve, 0));
    }
    return out;
  }

  async close(): Promise<void> {
    this.ctx.dispose();
  }
}

/**
 * `bench --profile`'s second view of where an evaluation's time goes: V8's sampling profiler over
 * the same draws, so the parts timed in profile-bench.ts are checked without clocks inside the code.
 */
import { Session } from 'node:inspector/promises';
import type { AmmoModule } from '../src/sim/ammo-types.js';
import { EvalContext, type EvalRequest } from '../src/evolve/train/eval-context.js';
import { useDenseKernel } from '../src/evolve/hyperneat/dense-kernel.js';

interface ProfileNode { id: number; callFrame: { functionName: string; url: string }; children?: number[] }

/**
 * The draws evaluated by EvalContext (phenome cache off, so every draw decodes) under V8's sampling
 * profiler, samples put in the category of the nearest frame on their stack that has one: Bullet's
 * wasm and world.ts (the JS side of a step: motor commands, state views) are physics; the substrate
 * network and the rhythm's tick are the network; cppn.ts, decoder.ts and decodeRhythm the decode; GC
 * is the collector's own samples; the rest (sensors, tracker, episode loop) is everything else.
 */
export async function sampledShares(ammo: AmmoModule, draws: EvalRequest[], rounds: number, kernel: boolean): Promise<Record<string, number>> {
  useDenseKernel(kernel);
  const ctx = new EvalContext(ammo, { phenomeCache: 0 });
  const session = new Session();
  session.connect();
  try {
    await session.post('Profiler.enable');
    await session.post('Profiler.setSamplingInterval', { interval: 200 });
    await session.post('Profiler.start');
    for (let r = 0; r < rounds; r++) for (const req of draws) ctx.evaluate(req);
    const { profile } = await session.post('Profiler.stop') as { profile: { nodes: ProfileNode[]; samples: number[]; timeDeltas: number[] } };
    const byId = new Map(profile.nodes.map((n) => [n.id, n]));
    const parent = new Map<number, number>();
    for (const n of profile.nodes) for (const c of n.children ?? []) parent.set(c, n.id);
    const own = (n: ProfileNode): string | null => {
      const { functionName: f, url } = n.callFrame;
      if (f.startsWith('wasm-function') || url.endsWith('/world.ts')) return 'physics'; // Bullet's functions are unnamed
      if (f === '(garbage collector)') return 'GC';
      if (f === '(idle)') return 'idle';
      if (url.endsWith('/substrate-network.ts') || (url.endsWith('/rhythm.ts') && f === 'tick') || f === 'dense') return 'network'; // dense: the wasm kernel
      if (url.endsWith('/cppn.ts') || url.endsWith('/decoder.ts') || f === 'decodeRhythm') return 'decode';
      return null;
    };
    const category = new Map<number, string>();
    const of = (id: number): string => {
      const known = category.get(id);
      if (known) return known;
      const n = byId.get(id)!;
      const p = parent.get(id);
      // The kernel is wasm too: known by its caller (and its name, where the engine shows it).
      const kernel = n.callFrame.functionName.startsWith('wasm') && p !== undefined && byId.get(p)!.callFrame.url.endsWith('/substrate-network.ts');
      const c = (kernel ? 'network' : own(n)) ?? (p === undefined ? 'rest' : of(p));
      category.set(id, c);
      return c;
    };
    const totals: Record<string, number> = { physics: 0, network: 0, decode: 0, rest: 0, GC: 0 };
    profile.samples.forEach((id, i) => { const c = of(id); if (c !== 'idle') totals[c] = (totals[c] ?? 0) + profile.timeDeltas[i]; });
    const sum = Object.values(totals).reduce((a, b) => a + b, 0);
    return Object.fromEntries(Object.entries(totals).map(([k, v]) => [k, v / sum]));
  } finally {
    await session.post('Profiler.disable').catch(() => undefined);
    session.disconnect();
    ctx.dispose();
  }
}

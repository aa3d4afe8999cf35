/**
 * EvalContext's phenome cache (evaluate.ts): a worker that gets a genome again (robust scoring's
 * draws) reuses its decoded phenome, and the results are the same to the bit as decoding every
 * request. Real genomes, short episodes in the walker recipe's stage-3 physics.
 */
import { readFileSync } from 'node:fs';
import { afterAll, describe, expect, it } from 'vitest';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { TRAINING_SIM_PARAMS } from '../../../src/sim/params.js';
import { parseGenomeFile, type GenomeFile } from '../../../src/evolve/files/genome-file.js';
import { EvalContext, PhenomeCache, type EvalRequest } from '../../../src/evolve/train/eval-context.js';
import { parseFromWorker, PROTOCOL_VERSION } from '../../../src/workers/protocol.js';

const read = (p: string): GenomeFile => parseGenomeFile(readFileSync(p, 'utf8'));
const walker = read('public/genomes/arachne-walker-rhythm.json');
const paperWalker = read('public/genomes/arachne-walker.json');
const stander = read('public/genomes/arachne-stander.json');

const ammo = await loadAmmoNode();
const cached = new EvalContext(ammo);
const fresh = new EvalContext(ammo, { phenomeCache: 0 });
afterAll(() => { cached.dispose(); fresh.dispose(); });

const request = (f: GenomeFile, seed: number, extra: Partial<EvalRequest> = {}): EvalRequest => ({
  index: 0, genome: f.cppn.genome, substrate: f.substrate, oscillator: f.controller.oscillator, task: 'walk',
  sim: { ...TRAINING_SIM_PARAMS, restNoise: 0.02 }, seconds: 3, seed, stallSeconds: 1, kicks: { count: 2, strength: 0.3 }, ...extra,
});

describe('phenome cache', () => {
  it('gives the same results as decoding every request, for draws of one genome, interleaved with others', () => {
    const reqs = [
      request(walker, 1), request(walker, 2), request(stander, 3), request(walker, 4),
      // The same CPPN under another IO scheme is another phenome (the rhythm wraps the network).
      request(walker, 5, { oscillator: 'sincos' }), request(walker, 6),
      request(paperWalker, 7), request(paperWalker, 8, { math: 'native' }), request(paperWalker, 9),
    ];
    const before = { hits: cached.phenomes.hits, misses: cached.phenomes.misses };
    const a = reqs.map((r) => cached.evaluate(r));
    const b = reqs.map((r) => fresh.evaluate(r));
    expect(a).toEqual(b);
    expect(new Set(a.map((r) => r.hash)).size).toBe(reqs.length); // the draws differ
    expect(cached.phenomes.hits - before.hits).toBe(4); // walker x3, paperWalker x1 (native math is its own key)
    expect(cached.phenomes.misses - before.misses).toBe(5);
  });

  it('keeps a lead and a candidate of the same genome apart (a handover starts a new heading frame)', () => {
    const lead = { genome: walker.cppn.genome, substrate: walker.substrate, oscillator: walker.controller.oscillator, seconds: 1 };
    const reqs = [request(walker, 11, { lead }), request(walker, 12, { lead }), request(walker, 13)];
    expect(reqs.map((r) => cached.evaluate(r))).toEqual(reqs.map((r) => fresh.evaluate(r)));
  });

  it('reports the control ticks simulated, preparation included, and the pool protocol carries them', () => {
    const r = cached.evaluate(request(walker, 21, { seconds: 2, stallSeconds: undefined, kicks: undefined }));
    expect(r.fell).toBe(false);
    expect(r.ticks).toBe(61 + 120);
    const msg = parseFromWorker({ v: PROTOCOL_VERSION, type: 'result', job: 0, result: r });
    expect(msg.type === 'result' && msg.result.ticks).toBe(181);
  });

  it('is bounded: the least recently used phenome goes first', () => {
    const c = new PhenomeCache(2);
    const spec = (f: GenomeFile) => ({ genome: f.cppn.genome, substrate: f.substrate, oscillator: f.controller.oscillator });
    const w = c.get(spec(walker));
    c.get(spec(stander));
    expect(c.get(spec(walker))).toBe(w); // hit: walker is now the most recent
    c.get(spec(paperWalker)); // evicts the stander
    expect(c.get(spec(walker))).toBe(w);
    c.get(spec(stander));
    expect({ hits: c.hits, misses: c.misses }).toEqual({ hits: 2, misses: 4 });
  });
});

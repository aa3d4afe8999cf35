/**
 * The training worker's boundary (src/workers/train-protocol.ts): commands into the worker, reports
 * out of it and the IndexedDB record, each checked whole with valibot. Good messages pass unchanged;
 * hostile or malformed ones are refused with an error that names the field. The worker itself
 * (train-worker.ts, with `self` stubbed) refuses a bad command without changing anything.
 */
import { afterAll, describe, expect, it } from 'vitest';
import { Trainer, defaultTrainConfig, type TrainerCheckpoint } from '../../src/evolve/train/trainer.js';
import type { EvalResult } from '../../src/evolve/train/eval-context.js';
import { championFile } from '../../src/evolve/train/champion-file.js';
import { parseFromTrainWorker, parseSavedRun, parseToTrainWorker } from '../../src/workers/train-protocol.js';

const wasmModule = new WebAssembly.Module(new Uint8Array([0x00, 0x61, 0x73, 0x6d, 1, 0, 0, 0]));
const config = defaultTrainConfig('walk', { populationSize: 8, seconds: 1, seed: 3, generations: 5 });

/** A trainer one generation in, scored without physics (fitness = index / 10). */
function oneGeneration(): Trainer {
  const t = Trainer.create(config);
  const requests = t.requests();
  const results: EvalResult[] = requests.map((r) => ({
    index: r.index, fitness: r.index / 10, terms: { distance: r.index }, fell: false, fellAt: null, distance: r.index, nan: false, hash: '0'.repeat(16),
  }));
  t.tell(requests, results);
  return t;
}
const trainer = oneGeneration();
const checkpoint = (): TrainerCheckpoint => JSON.parse(JSON.stringify(trainer.toCheckpoint()));
const start = (over: Record<string, unknown> = {}) => ({ v: 1, type: 'start', config: JSON.parse(JSON.stringify(config)), workers: 2, wasmModule, ...over });
const withConfig = (patch: Record<string, unknown>) => start({ config: { ...JSON.parse(JSON.stringify(config)), ...patch } });
const resume = (cp: unknown) => ({ v: 1, type: 'resume', checkpoint: cp, workers: 1, wasmModule });

describe('commands to the training worker', () => {
  it('pass unchanged when well formed: start, resume (which then resumes), pause, continue', () => {
    const s = parseToTrainWorker(start());
    expect(s.type === 'start' && s.config).toEqual(config);
    const r = parseToTrainWorker(resume(checkpoint()));
    expect(r.type === 'resume' && r.checkpoint).toEqual(trainer.toCheckpoint());
    if (r.type === 'resume') expect(Trainer.fromCheckpoint(r.checkpoint).generation).toBe(1);
    expect(parseToTrainWorker({ v: 1, type: 'pause' })).toEqual({ v: 1, type: 'pause' });
    expect(parseToTrainWorker({ v: 1, type: 'continue' })).toEqual({ v: 1, type: 'continue' });
  });

  it('refuses what is not a command', () => {
    for (const bad of [null, undefined, 'start', 42, [], {}, { type: 'pause' }]) expect(() => parseToTrainWorker(bad)).toThrow(/^bad message to the training worker: /);
    expect(() => parseToTrainWorker({ v: 2, type: 'pause' })).toThrow(/v: protocol version must be 1/);
    expect(() => parseToTrainWorker({ v: 1, type: 'explode' })).toThrow(/type: unknown message type/);
  });

  it('refuses bad worker counts and a missing or fake wasm module', () => {
    for (const workers of [0, -1, 1.5, 1e9, '2', NaN]) expect(() => parseToTrainWorker(start({ workers }))).toThrow(/workers: workers must be a (whole )?number/);
    expect(() => parseToTrainWorker(start({ wasmModule: undefined }))).toThrow(/wasmModule: expected a compiled WebAssembly.Module/);
    expect(() => parseToTrainWorker(start({ wasmModule: { fake: true } }))).toThrow(/wasmModule: expected a compiled WebAssembly.Module/);
  });

  it('refuses a bad config, naming the field', () => {
    const cases: [Record<string, unknown>, RegExp][] = [
      [{ task: 'fly' }, /config\.task: task must be one of walk, stand/],
      [{ seed: -1 }, /config\.seed: seed must be a whole number in \[0, 4294967295\]/],
      [{ seed: 2 ** 40 }, /config\.seed/],
      [{ seed: NaN }, /config\.seed/],
      [{ generations: 0 }, /config\.generations/],
      [{ seconds: Infinity }, /config\.seconds/],
      [{ neat: { ...config.neat, populationSize: -3 } }, /config\.neat: neat\.populationSize/],
      [{ neat: 'lots' }, /config\.neat: neat\.parameters must be an object/],
      [{ sim: { motorGain: 'x' } }, /config\.sim/],
      [{ sim: { gravity: 1e9 } }, /config\.sim: .*gravity/],
      [{ substrate: { ...config.substrate, passesPerTick: 1000 } }, /config\.substrate\.passesPerTick/],
      [{ stallSeconds: 20 }, /config: stall stop must be whole seconds in \[1, 1\)/],
      [{ robust: { draws: 1000, aggregate: 'mean', racing: true, keep: 0.5 } }, /config\.robust: robust\.draws must be a whole number/],
      [{ io: 'telepathy' }, /config\.io/],
      [{ kicks: { count: -1, strength: 0.5 } }, /config\.kicks\.count/],
      [{ lead: { file: { format: 'arachne-genome' }, seconds: [2, 5] } }, /config\.lead\.file: /],
      [{ initialGenome: { nodes: [], connections: [{ innovation: 1, from: 1, to: 2, weight: 1, enabled: true, recurrent: false }] } }, /config\.initialGenome: .*missing node/],
    ];
    for (const [patch, want] of cases) expect(() => parseToTrainWorker(withConfig(patch)), JSON.stringify(patch)).toThrow(want);
    const stand = defaultTrainConfig('stand', { populationSize: 8 });
    expect(() => parseToTrainWorker(start({ config: { ...stand, stallSeconds: 1 } }))).toThrow(/stall stop is for the walking tasks/);
  });

  it('refuses a bad checkpoint, naming the field', () => {
    const cp = checkpoint();
    const cases: [unknown, RegExp][] = [
      [{ ...cp, format: 'arachne-genome' }, /checkpoint\.format: not an Arachne training checkpoint/],
      [{ ...cp, version: 99 }, /checkpoint\.version: version is newer than this Arachne reads/],
      [{ ...cp, population: { ...cp.population, genomes: [] } }, /checkpoint\.population: population checkpoint is invalid/],
      [{ ...cp, population: 'all of them' }, /checkpoint\.population/],
      [{ ...cp, records: [] }, /checkpoint: records: expected one record per generation/],
      [{ ...cp, records: [{ ...cp.records[0], best: 'best' }] }, /checkpoint\.records\.0\.best/],
      [{ ...cp, champion: { ...cp.champion, fitness: -1 } }, /checkpoint\.champion\.fitness/],
      [{ ...cp, config: { ...cp.config, seed: 'one' } }, /checkpoint\.config\.seed/],
    ];
    for (const [bad, want] of cases) expect(() => parseToTrainWorker(resume(bad))).toThrow(want);
  });

  it('is not polluted by a __proto__ key', () => {
    const hostile = JSON.parse('{"v":1,"type":"pause","__proto__":{"polluted":true}}');
    const m = parseToTrainWorker(hostile);
    expect(m.type).toBe('pause');
    expect(({} as Record<string, unknown>).polluted).toBeUndefined();
  });
});

describe('reports from the training worker', () => {
  const champ = championFile(trainer.config, trainer.champion!, '2025-01-01T00:00:00.000Z');
  const progress = { generation: 1, generations: 5, evaluated: 0, populationSize: 8, generationEta: NaN, runEta: NaN, evalsPerSecond: NaN };
  const generation = { v: 1, type: 'generation', record: trainer.records[0], champion: champ, championFitness: 0.7, generations: 5, task: 'walk' };

  it('pass when well formed (NaN ETAs before anything is measured, a champion genome file or null)', () => {
    expect(parseFromTrainWorker({ v: 1, type: 'state', state: 'running' })).toEqual({ v: 1, type: 'state', state: 'running' });
    expect(parseFromTrainWorker({ v: 1, type: 'progress', progress })).toEqual({ v: 1, type: 'progress', progress });
    const g = parseFromTrainWorker(generation);
    expect(g.type === 'generation' && g.champion?.cppn.genome).toEqual(champ.cppn.genome);
    expect(parseFromTrainWorker({ ...generation, champion: null }).type).toBe('generation');
  });

  it('refuses malformed ones, naming the field', () => {
    expect(() => parseFromTrainWorker({ v: 1, type: 'state', state: 'exploded' })).toThrow(/^bad message from the training worker: state: /);
    expect(() => parseFromTrainWorker({ v: 1, type: 'state', state: 'failed', message: 'x'.repeat(5000) })).toThrow(/message/);
    expect(() => parseFromTrainWorker({ v: 1, type: 'progress', progress: { ...progress, evaluated: -1 } })).toThrow(/progress\.evaluated/);
    expect(() => parseFromTrainWorker({ v: 1, type: 'progress', progress: '50%' })).toThrow(/progress/);
    expect(() => parseFromTrainWorker({ ...generation, champion: { format: 'arachne-genome', version: 1 } })).toThrow(/champion: /);
    expect(() => parseFromTrainWorker({ ...generation, task: 'fly' })).toThrow(/task/);
    expect(() => parseFromTrainWorker({ ...generation, record: { ...generation.record, species: 1.5 } })).toThrow(/record\.species/);
  });
});

describe('the IndexedDB training record', () => {
  const run = () => ({ checkpoint: checkpoint(), workers: 2, savedAt: '2025-01-01T12:00:00.000Z' });

  it('reads back a saved run whole', () => {
    const saved = parseSavedRun(run());
    expect(saved.checkpoint).toEqual(trainer.toCheckpoint());
    expect(Trainer.fromCheckpoint(saved.checkpoint).generation).toBe(1);
  });

  it('refuses a record that only has the right format, or a bad worker count or timestamp', () => {
    expect(() => parseSavedRun({ checkpoint: { format: 'arachne-training-checkpoint' }, workers: 1, savedAt: '2025-01-01T12:00:00.000Z' }))
      .toThrow(/^the saved training run is not a valid record: checkpoint\.(version|config|population|records)/);
    expect(() => parseSavedRun({ ...run(), workers: 0 })).toThrow(/workers/);
    expect(() => parseSavedRun({ ...run(), savedAt: 'yesterday' })).toThrow(/savedAt must be an ISO timestamp/);
    expect(() => parseSavedRun(null)).toThrow(/not a valid record/);
    expect(() => parseSavedRun('{"checkpoint":{}}')).toThrow(/not a valid record/);
  });
});

describe('train-worker.ts at its boundary', () => {
  const posted: unknown[] = [];
  const scope = { postMessage: (m: unknown) => posted.push(m), onmessage: null as ((e: { data: unknown }) => void) | null };
  const g = globalThis as Record<string, unknown>;
  const before = g.self;
  afterAll(() => { g.self = before; });

  it('answers a bad command with a clear failure and starts nothing; pause before a run changes nothing', async () => {
    g.self = scope;
    await import('../../src/workers/train-worker.js');
    expect(scope.onmessage).toBeTypeOf('function');
    scope.onmessage!({ data: { v: 1, type: 'pause' } });
    expect(posted).toEqual([]);
    scope.onmessage!({ data: start({ workers: 0 }) });
    expect(posted).toEqual([{ v: 1, type: 'state', state: 'failed', message: expect.stringMatching(/^bad message to the training worker: workers: /) }]);
  });
});

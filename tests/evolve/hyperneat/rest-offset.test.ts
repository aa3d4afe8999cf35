/**
 * Commands measured from the rest pose (hyperneat/rest-offset.ts): a controller with restOffset S
 * has its joint outputs o read as rest + S x o, clamped to [-1, 1]. Checked on the real control
 * loop and world (alone and under a soft start), through a training run's requests, the workers,
 * the champion file and its replay, and at every boundary that takes it in.
 */
import { afterAll, describe, expect, it } from 'vitest';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../../../src/sim/world.js';
import { JOINT_SLOT } from '../../../src/sim/sensors.js';
import { ACTUATED_JOINTS } from '../../../src/sim/model.js';
import { restPoseActions } from '../../../src/sim/rest-pose.js';
import type { Phenome } from '../../../src/evolve/hyperneat/phenome.js';
import { MAX_REST_OFFSET, RestOffsetPhenome } from '../../../src/evolve/hyperneat/rest-offset.js';
import { SoftStartPhenome } from '../../../src/evolve/hyperneat/soft-start.js';
import { buildPhenome } from '../../../src/evolve/hyperneat/controller.js';
import { ControlLoop } from '../../../src/evolve/episode/control-loop.js';
import { restPhenome } from '../../../src/evolve/episode/rest-phenome.js';
import { parseGenomeFile, serializeGenomeFile } from '../../../src/evolve/files/genome-file.js';
import { SerialEvaluator } from '../../../src/evolve/train/evaluator.js';
import { Trainer, defaultTrainConfig } from '../../../src/evolve/train/trainer.js';
import { championFile } from '../../../src/evolve/train/champion-file.js';
import { fileRequest } from '../../../src/evolve/train/file-request.js';
import { parseToWorker } from '../../../src/workers/protocol.js';
import { createNodePool } from '../../../src/workers/node-pool.js';
import { parseTrainArgs } from '../../../src/cli/train-args.js';

const ammo = await loadAmmoNode();
const serial = new SerialEvaluator(ammo);
afterAll(() => serial.close());

/** Joint j commanded to f(j). */
const commands = (f: (j: number) => number): Phenome => ({ tick: (_i, o) => { for (let j = 0; j < ACTUATED_JOINTS; j++) o[JOINT_SLOT + j] = f(j); } });

describe('the rest offset in the control loop', () => {
  const world = new SpiderWorld(ammo, {});
  afterAll(() => world.dispose());
  const rest = restPoseActions(world.model);
  const start = () => { world.reset(3); world.prepare(); const loop = new ControlLoop(); loop.reset(); return loop; };

  it('reads zero outputs as the rest pose: the same trajectory as the built-in rest controller, to the bit', () => {
    const a = start();
    for (let k = 0; k < 120; k++) a.tick(world, new RestOffsetPhenome(commands(() => 0), 0.3), 'constant');
    const offset = world.hash();
    const b = start();
    const held = restPhenome(world.model);
    for (let k = 0; k < 120; k++) b.tick(world, held, 'constant');
    expect(world.hash()).toBe(offset);
    expect(Array.from(b.actions)).toEqual(Array.from(rest));
  });

  it('commands rest + S x output, clamped to [-1, 1], and a NaN output as the rest pose', () => {
    const loop = start();
    const out = (j: number) => (j === 3 ? NaN : j % 2 ? 1 : -0.5);
    loop.tick(world, new RestOffsetPhenome(commands(out), 0.4), 'constant');
    for (let j = 0; j < ACTUATED_JOINTS; j++) {
      const want = j === 3 ? rest[j] : Math.max(-1, Math.min(1, rest[j] + 0.4 * out(j)));
      expect(loop.actions[j]).toBe(want);
    }
    // At scale 1 some joints reach their limits: the clamp is real, not hypothetical.
    loop.tick(world, new RestOffsetPhenome(commands(() => 1), 1), 'constant');
    expect(Array.from(loop.actions).filter((a) => a === 1).length).toBeGreaterThan(0);
  });

  it('a soft start blends to the offset commands, and each marker shows through the other', () => {
    const loop = start();
    const p = new SoftStartPhenome(new RestOffsetPhenome(commands(() => 0.5), 0.2), 0.25);
    expect(p.restOffset).toBe(0.2);
    expect(new RestOffsetPhenome(p, 0.2).softStart).toBe(0.25);
    const n = Math.round(0.25 * world.params.controlHz);
    for (let k = 0; k < n; k++) loop.tick(world, p, 'constant');
    for (const j of [0, 17, 39]) expect(loop.actions[j]).toBeCloseTo(Math.min(1, rest[j] + 0.1), 12);
  });

  it('refuses a scale outside (0, MAX_REST_OFFSET]', () => {
    for (const s of [0, -0.1, NaN, MAX_REST_OFFSET + 0.5]) expect(() => new RestOffsetPhenome(commands(() => 0), s)).toThrow(/restOffset must be in/);
  });
});

describe('the rest offset through training, workers and files', () => {
  const config = (restOffset?: number) =>
    defaultTrainConfig('stand', { populationSize: 6, seconds: 0.5, seed: 5, generations: 1, io: 'rhythm', ...(restOffset ? { restOffset } : {}) });

  it('runs in every request, agrees between serial and a 2-worker pool, and the champion file records and replays it', async () => {
    const trainer = Trainer.create(config(0.3));
    const requests = trainer.requests();
    expect(requests.every((r) => r.restOffset === 0.3)).toBe(true);
    const built = buildPhenome({ genome: requests[0].genome, substrate: requests[0].substrate, oscillator: requests[0].oscillator, restOffset: 0.3 });
    expect(built.restOffset).toBe(0.3);
    const pool = createNodePool(2);
    try {
      const a = await serial.evaluate(requests);
      expect(await pool.evaluate(requests)).toEqual(a);
      const plain = await serial.evaluate(requests.map(({ restOffset: _, ...r }) => r));
      expect(plain.map((r) => r.hash)).not.toEqual(a.map((r) => r.hash));
    } finally {
      await pool.close();
    }
    await trainer.runGeneration(serial);
    const file = parseGenomeFile(serializeGenomeFile(championFile(config(0.3), trainer.champion!, '2026-12-24T00:00:00.000Z')));
    expect(file.controller.restOffset).toBe(0.3);
    expect(fileRequest(file).restOffset).toBe(0.3);
    const [again] = await serial.evaluate([fileRequest(file)]);
    expect(again.fitness).toBe(file.fitness.value);
    const { restOffset: _, ...controller } = file.controller;
    expect(fileRequest({ ...file, controller }).restOffset).toBeUndefined();
  });

  it('refuses a bad scale at every boundary: the config, the CLI, the worker message, the genome file', async () => {
    expect(() => config(MAX_REST_OFFSET + 1)).toThrow(/restOffset must be in/);
    expect(() => parseTrainArgs(['--task', 'stand', '--out', 'x', '--rest-offset', '2'])).toThrow(/rest-offset/);
    expect(parseTrainArgs(['--task', 'stand', '--out', 'x', '--rest-offset', '0.3']).start).toMatchObject({ restOffset: 0.3 });
    const trainer = Trainer.create(config(0.3));
    const [req] = trainer.requests();
    const msg = (restOffset: unknown) => ({ v: 1, type: 'evaluate', job: 1, request: { ...req, restOffset } });
    expect((parseToWorker(msg(0.3)) as { request: { restOffset?: number } }).request.restOffset).toBe(0.3);
    for (const bad of [0, -1, MAX_REST_OFFSET + 1, 'x']) expect(() => parseToWorker(msg(bad))).toThrow(/bad message to worker/);
    expect(Trainer.create(config()).requests()[0].restOffset).toBeUndefined();
    await trainer.runGeneration(serial);
    const raw = JSON.parse(serializeGenomeFile(championFile(config(0.3), trainer.champion!, '2026-12-24T00:00:00.000Z')));
    for (const bad of [0, -0.5, MAX_REST_OFFSET + 1, 'big']) {
      expect(() => parseGenomeFile(JSON.stringify({ ...raw, controller: { ...raw.controller, restOffset: bad } }))).toThrow(/restOffset/);
    }
  });
});

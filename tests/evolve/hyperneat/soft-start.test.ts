/**
 * The soft start (hyperneat/soft-start.ts): a controller's joint commands are blended in over its
 * softStart seconds when it takes over, from the rest pose after a reset or holdStill and from the
 * previous controller's last commands at a switch. Checked on the real control loop and world,
 * through a training run's requests, the workers, the champion file and its replay, and at every
 * boundary that takes it in.
 */
import { afterAll, describe, expect, it } from 'vitest';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../../../src/sim/world.js';
import { JOINT_SLOT } from '../../../src/sim/sensors.js';
import { ACTUATED_JOINTS } from '../../../src/sim/model.js';
import { restPoseActions } from '../../../src/sim/rest-pose.js';
import type { Phenome } from '../../../src/evolve/hyperneat/phenome.js';
import { MAX_SOFT_START, SoftStartPhenome } from '../../../src/evolve/hyperneat/soft-start.js';
import { ControlLoop } from '../../../src/evolve/episode/control-loop.js';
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

/** Every joint commanded to `x`. */
const constant = (x: number): Phenome => ({ tick: (_i, o) => { for (let j = 0; j < ACTUATED_JOINTS; j++) o[JOINT_SLOT + j] = x; } });

describe('the soft start in the control loop', () => {
  const world = new SpiderWorld(ammo, {});
  afterAll(() => world.dispose());
  const hz = world.params.controlHz;
  const rest = restPoseActions(world.model);
  const start = () => { world.reset(3); world.prepare(); const loop = new ControlLoop(); loop.reset(); return loop; };

  it('blends from the rest pose after a reset, linearly over its seconds, then commands its own', () => {
    const loop = start();
    const soft = new SoftStartPhenome(constant(0.3), 0.25);
    const n = Math.round(0.25 * hz);
    for (let k = 1; k <= n + 3; k++) {
      loop.tick(world, soft, 'constant');
      const a = Math.min(1, k / n);
      for (const j of [0, 7, 39]) expect(loop.actions[j]).toBeCloseTo(rest[j] + (0.3 - rest[j]) * a, 12);
    }
    expect(Array.from(loop.actions)).toEqual(new Array(ACTUATED_JOINTS).fill(0.3));
  });

  it('commands at once without one, and blends from the previous controller at a switch and from rest after holdStill', () => {
    const loop = start();
    loop.tick(world, constant(0.1), 'constant');
    expect(Array.from(loop.actions)).toEqual(new Array(ACTUATED_JOINTS).fill(0.1));
    const soft = new SoftStartPhenome(constant(-0.2), 0.5);
    const n = Math.round(0.5 * hz);
    loop.tick(world, soft, 'constant');
    expect(loop.actions[5]).toBeCloseTo(0.1 + (-0.2 - 0.1) / n, 12);
    loop.holdStill(world);
    loop.tick(world, soft, 'constant');
    expect(loop.actions[5]).toBeCloseTo(rest[5] + (-0.2 - rest[5]) / n, 12);
  });

  it('refuses a soft start outside (0, MAX_SOFT_START]', () => {
    for (const s of [0, -1, NaN, MAX_SOFT_START + 1]) expect(() => new SoftStartPhenome(constant(0), s)).toThrow(/softStart must be in/);
  });
});

describe('the soft start through training, workers and files', () => {
  const config = (softStart?: number) =>
    defaultTrainConfig('walk', { populationSize: 6, seconds: 0.5, seed: 5, generations: 1, io: 'rhythm', ...(softStart ? { softStart } : {}) });

  it('runs in every request, agrees between serial and a 2-worker pool, and the champion file records and replays it', async () => {
    const trainer = Trainer.create(config(0.4));
    const requests = trainer.requests();
    expect(requests.every((r) => r.softStart === 0.4)).toBe(true);
    const pool = createNodePool(2);
    try {
      const a = await serial.evaluate(requests);
      expect(await pool.evaluate(requests)).toEqual(a);
      const plain = await serial.evaluate(requests.map(({ softStart: _, ...r }) => r));
      expect(plain.map((r) => r.hash)).not.toEqual(a.map((r) => r.hash));
    } finally {
      await pool.close();
    }
    await trainer.runGeneration(serial);
    const file = parseGenomeFile(serializeGenomeFile(championFile(config(0.4), trainer.champion!, '2026-12-21T00:00:00.000Z')));
    expect(file.controller.softStart).toBe(0.4);
    expect(fileRequest(file).softStart).toBe(0.4);
    const [again] = await serial.evaluate([fileRequest(file)]);
    expect(again.fitness).toBe(file.fitness.value);
    // A file without the field runs as before: no soft start.
    const { softStart: _, ...controller } = file.controller;
    expect(fileRequest({ ...file, controller }).softStart).toBeUndefined();
  });

  it('refuses a bad soft start at every boundary: the config, the CLI, the worker message, the genome file', () => {
    expect(() => config(MAX_SOFT_START + 1)).toThrow(/soft start must be in/);
    expect(() => parseTrainArgs(['--task', 'walk', '--out', 'x', '--soft-start', '9'])).toThrow(/soft-start/);
    expect(parseTrainArgs(['--task', 'walk', '--out', 'x', '--soft-start', '0.5']).start).toMatchObject({ softStart: 0.5 });
    const [req] = Trainer.create(config(0.4)).requests();
    const msg = (softStart: unknown) => ({ v: 1, type: 'evaluate', job: 1, request: { ...req, softStart } });
    expect(() => parseToWorker(msg(0.4))).not.toThrow();
    for (const bad of [-1, MAX_SOFT_START + 1, 'x']) expect(() => parseToWorker(msg(bad))).toThrow(/bad message to worker/);
    const [r] = Trainer.create(config()).requests();
    expect(r.softStart).toBeUndefined();
  });

  it('refuses a file whose soft start is out of range', async () => {
    const trainer = Trainer.create(config(0.4));
    await trainer.runGeneration(serial);
    const text = serializeGenomeFile(championFile(config(0.4), trainer.champion!, '2026-12-21T00:00:00.000Z'));
    const raw = JSON.parse(text);
    for (const bad of [-0.5, MAX_SOFT_START + 1, 'slow']) {
      expect(() => parseGenomeFile(JSON.stringify({ ...raw, controller: { ...raw.controller, softStart: bad } }))).toThrow(/softStart/);
    }
  });
});

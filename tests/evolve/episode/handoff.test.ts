/**
 * The handoff (episode/handoff.ts): after the candidate's part a follower drives without a reset,
 * and the candidate's fitness is scaled by how far the follower gets. Checked against a hand-run
 * control loop and the score computed here from its sternum, through the trainer's draws, the
 * workers, a checkpoint, the champion file and its replay, and at every boundary.
 */
import { readFileSync } from 'node:fs';
import * as v from 'valibot';
import { afterAll, describe, expect, it } from 'vitest';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../../../src/sim/world.js';
import { parseGenomeFile, serializeGenomeFile } from '../../../src/evolve/files/genome-file.js';
import { ControlLoop } from '../../../src/evolve/episode/control-loop.js';
import { buildPhenome } from '../../../src/evolve/hyperneat/controller.js';
import { SerialEvaluator } from '../../../src/evolve/train/evaluator.js';
import { Trainer, defaultTrainConfig } from '../../../src/evolve/train/trainer.js';
import { championFile } from '../../../src/evolve/train/champion-file.js';
import { fileRequest } from '../../../src/evolve/train/file-request.js';
import { MAX_HANDOFF_SECONDS, drawHandoffAt, drawHandoffSeconds, handoffScore } from '../../../src/evolve/episode/handoff.js';
import type { HandoffConfig } from '../../../src/evolve/train/handoff-config.js';
import { parseToWorker } from '../../../src/workers/protocol.js';
import { CheckpointSchema } from '../../../src/workers/train-schemas.js';
import { createNodePool } from '../../../src/workers/node-pool.js';
import { phenomeOf, stander, walker } from './lead-fixtures.js';

const ammo = await loadAmmoNode();
const serial = new SerialEvaluator(ammo);
afterAll(() => serial.close());

const handoff = (o: Partial<HandoffConfig> = {}): HandoffConfig => ({ pool: [{ file: walker, path: 'lead-walker.json' }, { file: stander }], seconds: [0.5, 1], weight: 0.5, speed: 1, ...o });
// The candidates: the original stander and mutated copies, from the rest pose with start noise.
const config = (h: HandoffConfig | undefined = handoff()) =>
  defaultTrainConfig('stand', { populationSize: 6, seconds: 0.5, seed: 4, generations: 1, initialGenome: stander.cppn.genome, sim: { restNoise: 0.01 }, ...(h ? { handoff: h } : {}) });

describe('the handoff after the candidate', () => {
  it('runs the candidate, then the follower, and scales the fitness by its score, as a hand-run loop computes', async () => {
    const requests = Trainer.create(config()).requests();
    const scores: number[] = [];
    const fell: boolean[] = [];
    for (const f of [walker, stander]) {
      const req = requests.find((r) => JSON.stringify(r.handoff!.genome) === JSON.stringify(f.cppn.genome))!;
      expect(req.handoff!.seconds).toBe(drawHandoffSeconds(req.seed, [0.5, 1]));
      const [r] = await serial.evaluate([req]);
      const [own] = await serial.evaluate([{ ...req, handoff: undefined }]);
      expect(r.error).toBeUndefined();
      expect(own.fell).toBe(false);
      const world = new SpiderWorld(ammo, config().sim);
      try {
        const hz = world.params.controlHz;
        const s = world.model.sternum * 7;
        world.reset(req.seed);
        world.prepare();
        const loop = new ControlLoop();
        loop.reset();
        const candidate = buildPhenome(req);
        const follower = phenomeOf(f); // its own object: a new heading frame, as for any controller taking over
        for (let t = 0; t < Math.round(req.seconds * hz); t++) loop.tick(world, candidate, req.oscillator);
        const x0 = world.poses[s], z0 = world.poses[s + 2];
        for (let t = 0; t < Math.round(req.handoff!.seconds * hz) && !world.fell; t++) loop.tick(world, follower, f.controller.oscillator);
        const d = Math.hypot(world.poses[s] - x0, world.poses[s + 2] - z0);
        expect(r.hash).toBe(world.hash());
        expect(r.terms.handoffDistance).toBeCloseTo(d, 12);
        expect(r.terms.handoffFell).toBe(world.fell ? 1 : 0);
        const score = handoffScore(d, req.handoff!.seconds, 1, world.fell);
        expect(r.terms.handoffScore).toBeCloseTo(score, 12);
        expect(r.fitness).toBeCloseTo(own.fitness * (0.5 + 0.5 * score), 12);
        // The result's fall, distance and ticks are the candidate's.
        expect([r.fell, r.distance, r.fellAt]).toEqual([own.fell, own.distance, own.fellAt]);
        scores.push(score);
        fell.push(world.fell);
      } finally {
        world.dispose();
      }
    }
    // A follower that falls scores 0 (half the fitness); one at least stays up and scores.
    expect(scores.every((x, i) => (fell[i] ? x === 0 : x > 0))).toBe(true);
    expect(fell).toContain(false);
  });

  it('draws the follower and its seconds from their own streams: the rest of each request is as without it', () => {
    const plain = Trainer.create(config(undefined)).requests();
    const handed = Trainer.create(config()).requests();
    expect(Trainer.create(config()).requests()).toEqual(handed);
    for (const [i, r] of handed.entries()) {
      expect({ ...r, handoff: undefined }).toEqual({ ...plain[i], handoff: undefined });
      expect(r.handoff!.seconds >= 0.5 && r.handoff!.seconds < 1).toBe(true);
    }
    expect(new Set(handed.map((r) => JSON.stringify(r.handoff!.genome))).size).toBe(2);
  });

  it('serial and a 2-worker pool agree; a checkpoint keeps it; the champion file replays to its recorded fitness', async () => {
    const trainer = Trainer.create(config());
    const requests = trainer.requests();
    const pool = createNodePool(2);
    try {
      expect(await pool.evaluate(requests)).toEqual(await serial.evaluate(requests));
    } finally {
      await pool.close();
    }
    await trainer.runGeneration(serial);
    const checked = v.parse(CheckpointSchema, JSON.parse(JSON.stringify(trainer.toCheckpoint())));
    expect(Trainer.fromCheckpoint(checked as never).requests()).toEqual(trainer.requests());
    const champ = trainer.champion!;
    const file = parseGenomeFile(serializeGenomeFile(championFile(config(), champ, '2026-12-21T00:00:00.000Z')));
    expect(file.handoff!.seconds).toBe(drawHandoffSeconds(champ.seed, [0.5, 1]));
    expect([file.handoff!.secondsRange, file.handoff!.weight, file.handoff!.speed]).toEqual([[0.5, 1], 0.5, 1]);
    const [again] = await serial.evaluate([fileRequest(file)]);
    expect(again.fitness).toBe(file.fitness.value);
    const [bare] = await serial.evaluate([fileRequest(file, { handoff: null })]);
    expect(bare.terms.handoffScore).toBeUndefined();
    expect(bare.hash).not.toBe(again.hash);
  });

  it('with `at`, the follower takes over at a drawn time and the candidate is scored per second of its part', async () => {
    const at: [number, number] = [0.5, 0.75];
    const cfg = defaultTrainConfig('stand', { populationSize: 6, seconds: 1, seed: 4, generations: 1, initialGenome: stander.cppn.genome, sim: { restNoise: 0.01 }, handoff: handoff({ at }) });
    const requests = Trainer.create(cfg).requests();
    const plain = Trainer.create({ ...cfg, handoff: handoff() }).requests();
    for (const [i, r] of requests.entries()) {
      expect(r.handoff!.at).toBe(drawHandoffAt(r.seed, at));
      expect({ ...r.handoff, at: undefined }).toEqual({ ...plain[i].handoff, at: undefined }); // its own stream
    }
    const req = requests[0];
    const [r] = await serial.evaluate([req]);
    // The same candidate part as an episode of `at` seconds with the follower after it, scaled to the episode's seconds.
    const [short] = await serial.evaluate([{ ...req, seconds: req.handoff!.at!, handoff: { ...req.handoff!, at: undefined } }]);
    expect(r.hash).toBe(short.hash);
    expect(r.terms.handoffAt).toBe(req.handoff!.at);
    expect(r.fitness).toBeCloseTo(short.fitness * (1 / req.handoff!.at!), 12);
    const trainer = Trainer.create(cfg);
    await trainer.runGeneration(serial);
    const file = parseGenomeFile(serializeGenomeFile(championFile(cfg, trainer.champion!, '2026-12-21T00:00:00.000Z')));
    expect(file.handoff!.atRange).toEqual(at);
    expect((await serial.evaluate([fileRequest(file)]))[0].fitness).toBe(file.fitness.value);
    expect(() => defaultTrainConfig('stand', { seconds: 1, handoff: handoff({ at: [0.5, 2] }) })).toThrow(/handoff at must be/);
    const [late] = await serial.evaluate([{ ...req, handoff: { ...req.handoff!, at: 2 } }]);
    expect(late.error).toMatch(/handoff at must be in/);
  });

  it('refuses a bad handoff at every boundary: the config, the worker message, the genome file', () => {
    expect(() => config(handoff({ seconds: [1, 0.5] }))).toThrow(/handoff seconds must satisfy/);
    expect(() => config(handoff({ seconds: [0, 1] }))).toThrow(/handoff seconds must satisfy/);
    expect(() => config(handoff({ weight: 1.5 }))).toThrow(/handoff weight/);
    expect(() => config(handoff({ speed: 0 }))).toThrow(/handoff speed/);
    expect(() => config(handoff({ pool: [] }))).toThrow(/handoff pool holds/);
    const [req] = Trainer.create(config()).requests();
    const msg = (h: unknown) => ({ v: 1, type: 'evaluate', job: 1, request: { ...req, handoff: h } });
    expect(() => parseToWorker(msg(req.handoff))).not.toThrow();
    expect(() => parseToWorker(msg({ ...req.handoff, weight: -0.1 }))).toThrow(/bad message to worker/);
    expect(() => parseToWorker(msg({ ...req.handoff, seconds: MAX_HANDOFF_SECONDS + 1 }))).toThrow(/bad message to worker/);
    const file = JSON.parse(readFileSync('tests/evolve/fixtures/lead-walker.json', 'utf8'));
    const h = { task: 'stand', genome: stander.cppn.genome, substrate: stander.substrate, controller: stander.controller, seconds: 1, secondsRange: [0.5, 1.5], weight: 0.5, speed: 1 };
    expect(parseGenomeFile(JSON.stringify({ ...file, handoff: h })).handoff!.seconds).toBe(1);
    expect(() => parseGenomeFile(JSON.stringify({ ...file, handoff: { ...h, speed: -1 } }))).toThrow(/handoff.speed/);
    expect(() => parseGenomeFile(JSON.stringify({ ...file, handoff: { ...h, secondsRange: [2, 1] } }))).toThrow(/handoff.secondsRange/);
  });
});

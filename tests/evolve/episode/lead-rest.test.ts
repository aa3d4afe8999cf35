/**
 * The rest pose after a lead (lead.ts LeadRequest.rest): the lead drives, every joint is held at
 * its rest angle for the drawn seconds, then the candidate takes over, as a controller set's bridge
 * via "rest" runs on the page. Checked against a hand-run control loop whose rest commands are
 * computed here from the model's angles, through the trainer's draws, the workers, the champion
 * file and its replay, and at every boundary.
 */
import { readFileSync } from 'node:fs';
import { afterAll, describe, expect, it } from 'vitest';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../../../src/sim/world.js';
import { JOINT_SLOT } from '../../../src/sim/sensors.js';
import { parseGenomeFile, serializeGenomeFile } from '../../../src/evolve/files/genome-file.js';
import type { Phenome } from '../../../src/evolve/episode/episode.js';
import { ControlLoop } from '../../../src/evolve/episode/control-loop.js';
import { buildPhenome } from '../../../src/evolve/hyperneat/controller.js';
import { SerialEvaluator } from '../../../src/evolve/train/evaluator.js';
import { Trainer, defaultTrainConfig } from '../../../src/evolve/train/trainer.js';
import { championFile } from '../../../src/evolve/train/champion-file.js';
import { fileRequest } from '../../../src/evolve/train/file-request.js';
import { MAX_REST_SECONDS, drawRestSeconds } from '../../../src/evolve/episode/lead.js';
import { parseToWorker } from '../../../src/workers/protocol.js';
import { createNodePool } from '../../../src/workers/node-pool.js';
import { phenomeOf, stander, walker } from './lead-fixtures.js';

const ammo = await loadAmmoNode();
const serial = new SerialEvaluator(ammo);
afterAll(() => serial.close());

const rest: [number, number] = [0.25, 0.75];
const config = (r: [number, number] | undefined = rest) =>
  defaultTrainConfig('stand', { populationSize: 6, seconds: 0.25, seed: 4, generations: 1, lead: { file: walker, seconds: [0.25, 0.5], ...(r ? { rest: r } : {}) } });

describe('the rest pose after a lead', () => {
  it('runs the lead, then the rest angles, then the candidate, exactly as a hand-run control loop does', async () => {
    const [req] = Trainer.create(config()).requests();
    expect(req.lead!.rest).toBe(drawRestSeconds(req.seed, rest));
    const [r] = await serial.evaluate([req]);
    expect(r.error).toBeUndefined();
    const world = new SpiderWorld(ammo, config().sim);
    try {
      const m = world.model;
      // The rest commands from the model's own angles: each actuated hinge's rest angle, normalised to its range.
      const targets = m.actuated.map((h, j) => (m.restRad[h] - m.jointMid[j]) / m.jointHalf[j]);
      const holdRest: Phenome = { tick: (_i, o) => { targets.forEach((x, j) => { o[JOINT_SLOT + j] = x; }); } };
      const hz = world.params.controlHz;
      world.reset(req.seed);
      world.prepare();
      const loop = new ControlLoop();
      loop.reset();
      const candidate = buildPhenome(req);
      for (let t = 0; t < Math.round(req.lead!.seconds * hz); t++) loop.tick(world, phenomeOf(walker), walker.controller.oscillator);
      for (let t = 0; t < Math.round(req.lead!.rest! * hz); t++) loop.tick(world, holdRest, 'constant');
      for (let t = 0; t < Math.round(req.seconds * hz); t++) loop.tick(world, candidate, req.oscillator);
      expect(r.hash).toBe(world.hash());
    } finally {
      world.dispose();
    }
  });

  it('draws the rest from its own stream: the lead and its seconds are as without it; a [0, 0] range adds none', () => {
    const plain = Trainer.create(config(undefined)).requests();
    const rested = Trainer.create(config()).requests();
    expect(Trainer.create(config()).requests()).toEqual(rested);
    for (const [i, r] of rested.entries()) {
      expect({ ...r.lead, rest: undefined }).toEqual({ ...plain[i].lead, rest: undefined });
      expect(r.lead!.rest! >= 0.25 && r.lead!.rest! < 0.75).toBe(true);
    }
    expect(new Set(rested.map((r) => r.lead!.rest)).size).toBe(rested.length);
    for (const r of Trainer.create(config([0, 0])).requests()) expect(r.lead!.rest).toBeUndefined();
  });

  it('serial and a 2-worker pool agree, and the champion file replays to its recorded fitness with its rest', async () => {
    const trainer = Trainer.create(config());
    const requests = trainer.requests();
    const pool = createNodePool(2);
    try {
      const a = await serial.evaluate(requests);
      expect(await pool.evaluate(requests)).toEqual(a);
    } finally {
      await pool.close();
    }
    await trainer.runGeneration(serial);
    const champ = trainer.champion!;
    const file = parseGenomeFile(serializeGenomeFile(championFile(config(), champ, '2026-12-21T00:00:00.000Z')));
    expect(file.lead!.rest).toBe(drawRestSeconds(champ.seed, rest));
    expect(file.lead!.restRange).toEqual(rest);
    const [again] = await serial.evaluate([fileRequest(file)]);
    expect(again.fitness).toBe(file.fitness.value);
    const [bare] = await serial.evaluate([{ ...fileRequest(file), lead: { ...fileRequest(file).lead!, rest: undefined } }]);
    expect(bare.hash).not.toBe(again.hash);
  });

  it('refuses a bad rest at every boundary: the config, the worker message, the genome file', () => {
    expect(() => config([0.5, 0.25])).toThrow(/rest seconds must satisfy/);
    expect(() => config([0, MAX_REST_SECONDS + 1])).toThrow(/rest seconds must satisfy/);
    expect(() => config([NaN, 1] as [number, number])).toThrow(/rest seconds must be a pair/);
    const [req] = Trainer.create(config()).requests();
    const msg = (lead: unknown) => ({ v: 1, type: 'evaluate', job: 1, request: { ...req, lead } });
    expect(() => parseToWorker(msg(req.lead))).not.toThrow();
    expect(() => parseToWorker(msg({ ...req.lead, rest: -1 }))).toThrow(/bad message to worker/);
    expect(() => parseToWorker(msg({ ...req.lead, rest: MAX_REST_SECONDS + 1 }))).toThrow(/bad message to worker/);
    const file = JSON.parse(readFileSync('tests/evolve/fixtures/lead-walker.json', 'utf8'));
    const lead = { task: 'stand', genome: stander.cppn.genome, substrate: stander.substrate, controller: stander.controller, fitness: 1, provenance: stander.provenance, seconds: 1, secondsRange: [1, 2] };
    expect(parseGenomeFile(JSON.stringify({ ...file, lead: { ...lead, rest: 0.5, restRange: [0.25, 0.75] } })).lead!.rest).toBe(0.5);
    expect(() => parseGenomeFile(JSON.stringify({ ...file, lead: { ...lead, rest: MAX_REST_SECONDS + 1 } }))).toThrow(/lead.rest/);
  });
});

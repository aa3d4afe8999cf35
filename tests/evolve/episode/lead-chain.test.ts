/**
 * A lead-in chain (lead.ts LeadRequest.before): earlier controllers drive before the lead, in
 * order, each handing over without a reset, as a person's earlier keys do on the page. Checked
 * against a hand-run control loop, through the trainer's requests, the workers, the champion file
 * and its replay.
 *
 * The controllers: lead-fixtures.ts.
 */
import { readFileSync } from 'node:fs';
import { afterAll, describe, expect, it } from 'vitest';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../../../src/sim/world.js';
import { parseGenomeFile, serializeGenomeFile } from '../../../src/evolve/files/genome-file.js';
import { EpisodeRunner, type Phenome } from '../../../src/evolve/episode/episode.js';
import { ControlLoop } from '../../../src/evolve/episode/control-loop.js';
import { SerialEvaluator } from '../../../src/evolve/train/evaluator.js';
import { Trainer, defaultTrainConfig } from '../../../src/evolve/train/trainer.js';
import { beforeChainFor, leadIndexFor } from '../../../src/evolve/train/lead-config.js';
import { championFile } from '../../../src/evolve/train/champion-file.js';
import { fileRequest } from '../../../src/evolve/train/file-request.js';
import { MAX_BEFORE, drawBefore, drawLeadSeconds } from '../../../src/evolve/episode/lead.js';
import { parseToWorker } from '../../../src/workers/protocol.js';
import { createNodePool } from '../../../src/workers/node-pool.js';
import { phenomeOf, stander, walker } from './lead-fixtures.js';


const ammo = await loadAmmoNode();
const world = new SpiderWorld(ammo, {});
afterAll(() => world.dispose());

describe('an episode with a lead-in chain', () => {
  it('runs the chain, then the lead, then the candidate, exactly as a hand-run control loop does', () => {
    const r = new EpisodeRunner().run(world, phenomeOf(stander), {
      task: 'stand', seconds: 0.5, seed: 5, io: { oscillator: 'constant' },
      lead: { phenome: phenomeOf(stander), oscillator: 'constant', seconds: 0.75, before: [{ phenome: phenomeOf(walker), oscillator: 'sincos', seconds: 0.5 }] },
    });
    // By hand: the walker 30 ticks, the stander 45, then the candidate stander 30 (one loop: nothing reset).
    world.reset(5);
    world.prepare();
    const loop = new ControlLoop();
    loop.reset();
    const w = phenomeOf(walker);
    const s = phenomeOf(stander);
    for (let t = 0; t < 30; t++) loop.tick(world, w, 'sincos');
    for (let t = 0; t < 45 + 30; t++) loop.tick(world, s, 'constant');
    expect(world.fell).toBe(false);
    expect(r.hash).toBe(world.hash());
    expect(r.fitness.terms.leadSeconds).toBe(1.25);
    expect(r.ticks).toBe(30);
  });

  it('a chain of the candidate itself is one unbroken episode, and the order of the chain matters', () => {
    const alone = new EpisodeRunner().run(world, phenomeOf(walker), { task: 'walk', seconds: 2, seed: 3, io: { oscillator: 'sincos' } });
    const seg = (seconds: number) => ({ phenome: phenomeOf(walker), oscillator: 'sincos' as const, seconds });
    const chained = new EpisodeRunner().run(world, phenomeOf(walker), {
      task: 'walk', seconds: 0.5, seed: 3, io: { oscillator: 'sincos' }, lead: { ...seg(0.5), before: [seg(0.5), seg(0.5)] },
    });
    expect(chained.hash).toBe(alone.hash);
    const standThenWalk = new EpisodeRunner().run(world, phenomeOf(walker), {
      task: 'walk', seconds: 0.25, seed: 3, io: { oscillator: 'sincos' },
      lead: { ...seg(0.5), before: [{ phenome: phenomeOf(stander), oscillator: 'constant', seconds: 0.5 }] },
    });
    const walkThenStand = new EpisodeRunner().run(world, phenomeOf(walker), {
      task: 'walk', seconds: 0.25, seed: 3, io: { oscillator: 'sincos' },
      lead: { phenome: phenomeOf(stander), oscillator: 'constant', seconds: 0.5, before: [seg(0.5)] },
    });
    expect(standThenWalk.hash).not.toBe(walkThenStand.hash);
  });

  it('a fall in the chain is the lead\'s: the rerun hands over 0.5 s before it, on the same trajectory', () => {
    const sim = new SpiderWorld(ammo, stander.params.sim as ConstructorParameters<typeof SpiderWorld>[1]);
    try {
      const crash: Phenome = { tick: (_i, o) => { o.fill(-1); } };
      const run = (crashSeconds: number) => new EpisodeRunner().run(sim, phenomeOf(stander), {
        task: 'stand', seconds: 0.25, seed: 2, io: { oscillator: 'constant' },
        lead: { phenome: phenomeOf(stander), oscillator: 'constant', seconds: 1, before: [{ phenome: crash, oscillator: 'sincos', seconds: crashSeconds }] },
      });
      const fallen = run(4);
      expect(fallen.fitness.terms.leadFell).toBe(1);
      const cut = fallen.fitness.terms.leadSeconds;
      expect(cut).toBeGreaterThan(0);
      expect(cut).toBeLessThan(4);
      // The same chain step cut to where the rerun stopped: the same evaluation, lead included (0 s of it).
      const direct = new EpisodeRunner().run(sim, phenomeOf(stander), {
        task: 'stand', seconds: 0.25, seed: 2, io: { oscillator: 'constant' },
        lead: { phenome: phenomeOf(stander), oscillator: 'constant', seconds: 0, before: [{ phenome: crash, oscillator: 'sincos', seconds: cut }] },
      });
      expect(direct.fitness.terms.leadFell).toBe(0);
      expect(direct.hash).toBe(fallen.hash);
    } finally {
      sim.dispose();
    }
  });
});

describe('training with a lead-in chain', () => {
  const before = { pool: [{ file: stander, path: 'stander.json' }, { file: walker, path: 'walker.json' }], count: [0, 2] as [number, number], seconds: [0.25, 0.5] as [number, number] };
  const config = defaultTrainConfig('walk', { populationSize: 6, seconds: 0.25, seed: 8, generations: 1, lead: { file: walker, seconds: [0.25, 0.5], before } });

  it('draws each chain from its own stream: the lead and its seconds are as without a chain', () => {
    const plain = Trainer.create(defaultTrainConfig('walk', { populationSize: 6, seconds: 0.25, seed: 8, generations: 1, lead: { file: walker, seconds: [0.25, 0.5] } })).requests();
    const chained = Trainer.create(config).requests();
    expect(Trainer.create(config).requests()).toEqual(chained);
    const lengths = new Set<number>();
    for (const [i, r] of chained.entries()) {
      expect(r.lead!.seconds).toBe(plain[i].lead!.seconds);
      expect(r.lead!.genome).toEqual(plain[i].lead!.genome);
      const chain = r.lead!.before ?? [];
      lengths.add(chain.length);
      const drawn = drawBefore(r.seed, 2, before);
      expect(chain.map((c) => c.seconds)).toEqual(drawn.map((d) => d.seconds));
      chain.forEach((c, k) => expect(c.genome).toEqual(before.pool[drawn[k].index].file.cppn.genome));
      for (const c of chain) expect(c.seconds >= 0.25 && c.seconds < 0.5).toBe(true);
    }
    let counts = [0, 0, 0];
    for (let seed = 0; seed < 3000; seed++) counts[drawBefore(seed * 7919 + 3, 2, before).length]++;
    for (const c of counts) expect(Math.abs(c - 1000)).toBeLessThan(4 * Math.sqrt(1000));
    counts = [0, 0];
    for (let seed = 0; seed < 3000; seed++) for (const d of drawBefore(seed, 2, { count: [1, 1], seconds: [1, 1] })) counts[d.index]++;
    for (const c of counts) expect(Math.abs(c - 1500)).toBeLessThan(4 * Math.sqrt(1500));
    expect(lengths.size).toBeGreaterThan(1);
  });

  it('serial and a 2-worker pool agree, and the champion file replays to its recorded fitness with its chain', async () => {
    const config = defaultTrainConfig('walk', { populationSize: 6, seconds: 0.25, seed: 8, generations: 1, lead: { file: walker, seconds: [0.25, 0.5], before: { ...before, count: [1, 2] } } });
    const trainer = Trainer.create(config);
    const requests = trainer.requests();
    const serial = new SerialEvaluator(ammo);
    const pool = createNodePool(2);
    try {
      const a = await serial.evaluate(requests);
      expect(await pool.evaluate(requests)).toEqual(a);
      for (const r of a) expect(r.error).toBeUndefined();
      await trainer.runGeneration(serial);
      const champ = trainer.champion!;
      const file = parseGenomeFile(serializeGenomeFile(championFile(config, champ, '2026-12-20T00:00:00.000Z')));
      const chain = beforeChainFor(config.lead!, champ.seed);
      expect(chain.length).toBeGreaterThan(0);
      expect(file.lead!.before!.length).toBe(chain.length);
      file.lead!.before?.forEach((b, k) => {
        expect(b.seconds).toBe(chain[k].seconds);
        expect(b.path).toBe(chain[k].file.path);
      });
      expect(file.lead!.seconds).toBe(drawLeadSeconds(champ.seed, [0.25, 0.5]));
      expect(leadIndexFor(config.lead!, champ.seed)).toBe(0);
      const [again] = await serial.evaluate([fileRequest(file)]);
      expect(again.fitness).toBe(file.fitness.value);
      // Without its chain the recorded evaluation is another one.
      const [bare] = await serial.evaluate([{ ...fileRequest(file), lead: { ...fileRequest(file).lead!, before: undefined } }]);
      expect(bare.hash).not.toBe(again.hash);
    } finally {
      await pool.close();
      await serial.close();
    }
  });

  it('refuses a bad chain at every boundary: the config, the worker message, the genome file', () => {
    const bad = (b: unknown) => () => defaultTrainConfig('walk', { lead: { file: walker, seconds: [1, 2], before: b as typeof before } });
    expect(bad({ ...before, count: [0, MAX_BEFORE + 1] })).toThrow(/before.count/);
    expect(bad({ ...before, count: [2, 1] })).toThrow(/before.count/);
    expect(bad({ ...before, seconds: [3, 1] })).toThrow(/before: lead-in seconds/);
    expect(bad({ ...before, pool: [] })).toThrow(/pool must hold/);
    expect(bad({ ...before, pool: [{ file: { ...walker, cppn: null } }] })).toThrow();

    const [req] = Trainer.create(defaultTrainConfig('walk', { populationSize: 4, seconds: 0.25, lead: { file: walker, seconds: [0.25, 0.5], before: { ...before, count: [1, 1] } } })).requests();
    const msg = (lead: unknown) => ({ v: 1, type: 'evaluate', job: 1, request: { ...req, lead } });
    expect(() => parseToWorker(msg(req.lead))).not.toThrow();
    const step = req.lead!.before![0];
    expect(() => parseToWorker(msg({ ...req.lead, before: Array.from({ length: MAX_BEFORE + 1 }, () => step) }))).toThrow(/bad message to worker/);
    expect(() => parseToWorker(msg({ ...req.lead, before: [{ ...step, seconds: -1 }] }))).toThrow(/bad message to worker/);
    const noNodes = { ...step, genome: { ...step.genome, nodes: [] } };
    expect(() => parseToWorker(msg({ ...req.lead, before: [noNodes] }))).toThrow(/bad lead genome/);

    const file = JSON.parse(readFileSync('tests/evolve/fixtures/lead-walker.json', 'utf8'));
    const withLead = { ...file, lead: { task: 'stand', genome: stander.cppn.genome, substrate: stander.substrate, controller: stander.controller, fitness: 1, provenance: stander.provenance, seconds: 1, secondsRange: [1, 2] } };
    const chainStep = { task: 'walk', genome: walker.cppn.genome, substrate: walker.substrate, controller: walker.controller, seconds: 1 };
    expect(parseGenomeFile(JSON.stringify({ ...withLead, lead: { ...withLead.lead, before: [chainStep] } })).lead!.before).toHaveLength(1);
    expect(() => parseGenomeFile(JSON.stringify({ ...withLead, lead: { ...withLead.lead, before: [{ ...chainStep, seconds: 601 }] } }))).toThrow(/lead.before/);
    expect(() => parseGenomeFile(JSON.stringify({ ...withLead, lead: { ...withLead.lead, before: [{ ...chainStep, controller: { ...walker.controller, feedbackSlots: [] } }] } }))).toThrow(/lead.before\[0\].controller/);
  });
});

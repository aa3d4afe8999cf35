/**
 * The lead-in: another controller drives first, the candidate takes over with
 * nothing reset, and only the candidate's part is scored.
 *
 * fixtures/lead-walker.json is the walk seed-1 champion as committed in
 * ac3937c (training/walk-s1, generation 19 of the paper-settings run): it walks
 * about 6 units before falling at 2.7 s, so a 2 s lead-in carries the spider
 * well away from where it started.
 */
import { afterAll, describe, expect, it } from 'vitest';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { SpiderWorld, POSE_FLOATS } from '../../../src/sim/world.js';
import type { GenomeFile } from '../../../src/evolve/files/genome-file.js';
import { EpisodeRunner, type Phenome } from '../../../src/evolve/episode/episode.js';
import { SerialEvaluator } from '../../../src/evolve/train/evaluator.js';
import { Trainer, defaultTrainConfig } from '../../../src/evolve/train/trainer.js';
import { leadIndexFor } from '../../../src/evolve/train/lead-config.js';
import { championFile } from '../../../src/evolve/train/champion-file.js';
import { drawLeadSeconds, pickLead } from '../../../src/evolve/episode/lead.js';
import { createNodePool } from '../../../src/workers/node-pool.js';
import { phenomeOf, stander, walker } from './lead-fixtures.js';


const ammo = await loadAmmoNode();
const world = new SpiderWorld(ammo, {});
afterAll(() => world.dispose());

function sternumXZ(): [number, number] {
  const s = world.model.sternum * POSE_FLOATS;
  return [world.poses[s], world.poses[s + 2]];
}

/** Wraps a phenome, calling `first` with the world as the phenome first sees it, and recording its last outputs. */
function spy(inner: Phenome, first?: (inputs: Float64Array) => void): Phenome & { last: Float64Array } {
  let seen = false;
  const last = new Float64Array(56);
  return {
    last,
    tick(inputs, outputs) {
      if (!seen) { seen = true; first?.(inputs); }
      inner.tick(inputs, outputs);
      last.set(outputs);
    },
  };
}

describe('lead-in episodes', () => {
  it('scores only the candidate: a lead that walks away is not the stander\'s drift', () => {
    let start: [number, number] = [0, 0];
    let handover: [number, number] = [0, 0];
    const track: [number, number][] = [];
    const lead = spy(phenomeOf(walker), () => { start = sternumXZ(); });
    const candidate = spy(phenomeOf(stander), () => { handover = sternumXZ(); });
    const r = new EpisodeRunner().run(world, candidate, {
      task: 'stand', seconds: 0.5, seed: 7, io: { oscillator: 'constant' },
      lead: { phenome: lead, oscillator: 'sincos', seconds: 2 },
      onTick: () => track.push(sternumXZ()),
    });
    const walked = Math.hypot(handover[0] - start[0], handover[1] - start[1]);
    expect(walked).toBeGreaterThan(1);
    expect(r.fitness.terms.leadSeconds).toBe(2);
    expect(r.fitness.terms.leadFell).toBe(0);
    // The tracker's drift is measured from the candidate's first tick, not from where the lead began.
    const [a, b] = [track[0], track[Math.round(r.fitness.terms.lifespan * 60) - 1]];
    expect(r.fitness.terms.drift).toBeCloseTo(Math.hypot(b[0] - a[0], b[1] - a[1]), 9);
    expect(r.fitness.terms.drift).toBeLessThan(walked / 2);
    expect(r.fitness.terms.lifespan).toBeLessThanOrEqual(0.5);
    expect(r.ticks).toBeLessThanOrEqual(30);
    if (r.fellAt !== null) expect(r.fellAt).toBeLessThanOrEqual(0.5);
  });

  it('resets nothing at the handover: a lead-in by the same controller is one unbroken episode', () => {
    const alone = new EpisodeRunner().run(world, phenomeOf(walker), { task: 'walk', seconds: 1.5, seed: 3, io: { oscillator: 'sincos' } });
    const lead = spy(phenomeOf(walker));
    let firstInputs = new Float64Array(56);
    const candidate = spy(phenomeOf(walker), (inputs) => { firstInputs = inputs.slice(); });
    const split = new EpisodeRunner().run(world, candidate, {
      task: 'walk', seconds: 0.5, seed: 3, io: { oscillator: 'sincos' }, lead: { phenome: lead, oscillator: 'sincos', seconds: 1 },
    });
    expect(split.hash).toBe(alone.hash);
    // The walker's feedback slots hold the lead's last outputs; the clock has run on through the lead-in.
    expect([...firstInputs.slice(4, 7)]).toEqual([...lead.last.slice(4, 7)]);
    expect(firstInputs[3]).toBe(Math.sin(2 * (60 + 2) / 60));
    expect(split.ticks).toBe(30);
  });

  it('a lead-in of 0 s is the plain episode', () => {
    const plain = new EpisodeRunner().run(world, phenomeOf(stander), { task: 'stand', seconds: 0.5, seed: 1, io: { oscillator: 'constant' } });
    const zero = new EpisodeRunner().run(world, phenomeOf(stander), {
      task: 'stand', seconds: 0.5, seed: 1, io: { oscillator: 'constant' }, lead: { phenome: phenomeOf(walker), oscillator: 'sincos', seconds: 0 },
    });
    expect(zero.hash).toBe(plain.hash);
    expect(zero.fitness.value).toBe(plain.fitness.value);
    expect(zero.fitness.terms).toEqual({ ...plain.fitness.terms, leadSeconds: 0, leadFell: 0 });
  });

  it('a lead that falls hands over 0.5 s before its fall, and the rerun is the same trajectory', () => {
    // The original's physics (as the shipped stander records it): there this all-flexed command takes over a second to bring the sternum down.
    const sim = new SpiderWorld(ammo, stander.params.sim as ConstructorParameters<typeof SpiderWorld>[1]);
    try {
      const crash: Phenome = { tick: (_i, o) => { o.fill(-1); } };
      const run = (seconds: number) => new EpisodeRunner().run(sim, phenomeOf(stander), {
        task: 'stand', seconds: 0.25, seed: 2, io: { oscillator: 'constant' }, lead: { phenome: crash, oscillator: 'sincos', seconds },
      });
      const fallen = run(4);
      expect(fallen.fitness.terms.leadFell).toBe(1);
      const cut = fallen.fitness.terms.leadSeconds;
      expect(cut).toBeGreaterThan(0);
      expect(cut).toBeLessThan(4);
      const direct = run(cut);
      expect(direct.fitness.terms.leadFell).toBe(0);
      expect(direct.hash).toBe(fallen.hash);
      expect(direct.fitness.value).toBe(fallen.fitness.value);
    } finally {
      sim.dispose();
    }
  });
});

describe('lead-in evaluation requests', () => {
  it('vary the lead-in per genome, are deterministic, and agree between serial and a 2-worker pool', async () => {
    const config = defaultTrainConfig('stand_after_walk', {
      populationSize: 4, seconds: 0.25, seed: 4, generations: 1, lead: { file: walker, seconds: [0.25, 1] },
    });
    const requests = Trainer.create(config).requests();
    const leads = requests.map((r) => r.lead!.seconds);
    expect(new Set(leads).size).toBe(4);
    for (const s of leads) expect(s >= 0.25 && s < 1).toBe(true);
    expect(Trainer.create(config).requests()).toEqual(requests);
    const serial = new SerialEvaluator(ammo);
    const a = await serial.evaluate(requests);
    const b = await serial.evaluate(requests);
    expect(b).toEqual(a);
    for (const [i, r] of a.entries()) {
      expect(r.error).toBeUndefined();
      // Rounded to control ticks, or cut short when the lead fell.
      if (r.terms.leadFell === 0) expect(Math.abs(r.terms.leadSeconds - leads[i])).toBeLessThanOrEqual(1 / 120 + 1e-12);
      else expect(r.terms.leadSeconds).toBeLessThan(leads[i]);
      expect(r.terms.response).toBeGreaterThanOrEqual(0);
    }
    const pool = createNodePool(2);
    try {
      expect(await pool.evaluate(requests)).toEqual(a);
    } finally {
      await pool.close();
      await serial.close();
    }
  });
});

describe('a handover pool (several leads)', () => {
  it('draws each evaluation\'s lead uniformly and deterministically, leaving single-lead runs and the lead-in seconds as they were', () => {
    const n = 3000;
    const counts = [0, 0, 0];
    for (let seed = 0; seed < n; seed++) counts[pickLead(seed * 7919 + 1, 3)]++;
    for (const c of counts) expect(Math.abs(c - n / 3)).toBeLessThan(4 * Math.sqrt(n / 3)); // about 4 sigma
    expect(pickLead(12345, 1)).toBe(0);
    expect(pickLead(12345, 3)).toBe(pickLead(12345, 3));

    const single = defaultTrainConfig('walk', { populationSize: 8, seconds: 0.25, seed: 9, generations: 1, lead: { file: stander, seconds: [0.25, 2] } });
    const pooled = defaultTrainConfig('walk', {
      populationSize: 8, seconds: 0.25, seed: 9, generations: 1,
      lead: { file: stander, seconds: [0.25, 2], others: [{ file: walker, path: 'lead-walker.json' }] },
    });
    const a = Trainer.create(single).requests();
    const b = Trainer.create(pooled).requests();
    const standerGenome = JSON.stringify(stander.cppn.genome);
    for (const [i, r] of b.entries()) {
      expect(r.lead!.seconds).toBe(a[i].lead!.seconds); // the pick has its own stream
      expect(r.lead!.seconds).toBe(drawLeadSeconds(r.seed, [0.25, 2]));
      const k = leadIndexFor(pooled.lead!, r.seed);
      expect(JSON.stringify(r.lead!.genome) === standerGenome).toBe(k === 0);
      expect(r.lead!.oscillator).toBe(k === 0 ? stander.controller.oscillator : walker.controller.oscillator);
      expect(JSON.stringify(a[i].lead!.genome)).toBe(standerGenome);
    }
    expect(new Set(b.map((r) => leadIndexFor(pooled.lead!, r.seed))).size).toBe(2);
  });

  it('records in the champion file the lead that drove its recorded evaluation, and a pool too large or malformed is refused', async () => {
    const config = defaultTrainConfig('walk', {
      populationSize: 6, seconds: 0.25, seed: 2, generations: 1,
      lead: { file: stander, seconds: [0.25, 0.5], others: [{ file: walker, path: 'w.json' }] },
    });
    const trainer = Trainer.create(config);
    const serial = new SerialEvaluator(ammo);
    try {
      await trainer.runGeneration(serial);
    } finally {
      await serial.close();
    }
    const champ = trainer.champion!;
    expect(champ.leadIndex).toBe(leadIndexFor(config.lead!, champ.seed));
    const file = championFile(config, champ, '2026-12-15T00:00:00.000Z');
    const used = champ.leadIndex === 0 ? stander : walker;
    expect(file.lead!.genome).toEqual(used.cppn.genome);
    expect(file.lead!.task).toBe(used.task);
    expect(() => defaultTrainConfig('walk', { lead: { file: stander, seconds: [1, 2], others: Array.from({ length: 8 }, () => ({ file: walker })) } })).toThrow(/at most 8 leads/);
    expect(() => defaultTrainConfig('walk', { lead: { file: stander, seconds: [1, 2], others: [{ file: { ...walker, cppn: null } as unknown as GenomeFile }] } })).toThrow();
  });
});

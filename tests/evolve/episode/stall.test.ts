/**
 * The stall stop (episode.ts): an episode ends once the sternum moved less
 * than STALL_DISTANCE over the last `stallSeconds`, and an episode that never
 * stalls is scored exactly as without it. Real genomes in the training physics.
 */
import { readFileSync } from 'node:fs';
import { afterAll, describe, expect, it } from 'vitest';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { POSE_FLOATS, SpiderWorld } from '../../../src/sim/world.js';
import { JSON_ORDER_TRAINING_SIM_PARAMS } from '../../../src/sim/params.js';
import { parseGenomeFile, type GenomeFile } from '../../../src/evolve/files/genome-file.js';
import { EvalContext, type EvalRequest } from '../../../src/evolve/train/eval-context.js';
import { EpisodeRunner, FLAT_OUTPUT_RANGE, STALL_DISTANCE } from '../../../src/evolve/episode/episode.js';
import type { TaskRules } from '../../../src/evolve/episode/tasks.js';
import { buildPhenome } from '../../../src/evolve/hyperneat/controller.js';
import { parseToWorker, PROTOCOL_VERSION } from '../../../src/workers/protocol.js';

const read = (p: string): GenomeFile => parseGenomeFile(readFileSync(p, 'utf8'));
const stander = read('public/genomes/arachne-stander.json');
const walker = read('public/genomes/arachne-walker.json');

const ammo = await loadAmmoNode();
const ctx = new EvalContext(ammo);
afterAll(() => ctx.dispose());

const request = (f: GenomeFile, seconds: number, stallSeconds?: number, rules: TaskRules = 2): EvalRequest => ({
  index: 0, genome: f.cppn.genome, substrate: f.substrate, oscillator: f.controller.oscillator, rules,
  task: 'walk', sim: { ...JSON_ORDER_TRAINING_SIM_PARAMS }, seconds, seed: 7, ...(stallSeconds !== undefined ? { stallSeconds } : {}),
});

describe('stall stop', () => {
  it('ends a walk episode of a spider that stands still, at the first second it had moved < 0.1 over the last 2', () => {
    // The sternum (x, z) at every whole second of the full episode, recorded independently.
    const world = new SpiderWorld(ammo, JSON_ORDER_TRAINING_SIM_PARAMS);
    const at: [number, number][] = [];
    try {
      const phenome = buildPhenome({ genome: stander.cppn.genome, substrate: stander.substrate, oscillator: stander.controller.oscillator });
      let ticks = 0;
      const s = world.model.sternum * POSE_FLOATS;
      at.push([NaN, NaN]);
      new EpisodeRunner().run(world, phenome, {
        task: 'walk', seconds: 10, seed: 7, io: stander.controller,
        onTick: (w) => { if (ticks === 0) at[0] = [w.poses[s], w.poses[s + 2]]; if (++ticks % 60 === 0) at.push([w.poses[s], w.poses[s + 2]]); },
      });
    } finally {
      world.dispose();
    }
    const expected = at.findIndex((p, k) => k >= 2 && Math.hypot(p[0] - at[k - 2][0], p[1] - at[k - 2][1]) < STALL_DISTANCE);
    expect(expected).toBeGreaterThanOrEqual(2);
    const full = ctx.evaluate(request(stander, 10));
    const stopped = ctx.evaluate(request(stander, 10, 2));
    expect(full.fell).toBe(false);
    expect(full.terms.lifespan).toBe(10);
    expect(stopped.terms.stalledAt).toBe(expected);
    expect(stopped.terms.lifespan).toBe(expected);
    expect(stopped.fitness).toBeLessThan(full.fitness); // no survival credit after the stall
  });

  it('under rules 3 also stops once every joint output has stayed flat for the stall seconds', () => {
    // Per whole second: did every joint output stay within FLAT_OUTPUT_RANGE? Recorded independently.
    const world = new SpiderWorld(ammo, JSON_ORDER_TRAINING_SIM_PARAMS);
    const flat: boolean[] = [false];
    const moved: [number, number][] = [];
    try {
      const phenome = buildPhenome({ genome: stander.cppn.genome, substrate: stander.substrate, oscillator: stander.controller.oscillator });
      let ticks = 0;
      let lo = new Array(40).fill(Infinity);
      let hi = new Array(40).fill(-Infinity);
      const s = world.model.sternum * POSE_FLOATS;
      new EpisodeRunner().run(world, phenome, {
        task: 'walk', seconds: 10, seed: 7, io: stander.controller,
        onTick: (w, out) => {
          if (ticks === 0) moved.push([w.poses[s], w.poses[s + 2]]);
          for (let j = 0; j < 40; j++) { lo[j] = Math.min(lo[j], out[16 + j]); hi[j] = Math.max(hi[j], out[16 + j]); }
          if (++ticks % 60 === 0) {
            flat.push(lo.every((l, j) => hi[j] - l < FLAT_OUTPUT_RANGE));
            moved.push([w.poses[s], w.poses[s + 2]]);
            lo = new Array(40).fill(Infinity); hi = new Array(40).fill(-Infinity);
          }
        },
      });
    } finally {
      world.dispose();
    }
    const byDistance = moved.findIndex((p, k) => k >= 2 && Math.hypot(p[0] - moved[k - 2][0], p[1] - moved[k - 2][1]) < STALL_DISTANCE);
    const byFlat = flat.findIndex((f, k) => k >= 2 && f && flat[k - 1]);
    expect(byFlat).toBeGreaterThanOrEqual(2); // the stander holds still: its outputs do go flat
    expect(byFlat).toBeLessThan(byDistance); // so the flat-output rule is what stops it first
    const expected = byFlat;
    const stopped = ctx.evaluate(request(stander, 10, 2, 3));
    expect(stopped.terms.stalledAt).toBe(expected);
    expect(ctx.evaluate(request(stander, 10, 2, 2)).terms.stalledAt).toBe(byDistance);
  });

  it('changes nothing for a spider that keeps moving', () => {
    const plain = ctx.evaluate(request(walker, 8));
    const watched = ctx.evaluate(request(walker, 8, 3));
    expect(watched.terms.stalledAt).toBe(-1);
    expect(watched.fitness).toBe(plain.fitness);
    expect(watched.hash).toBe(plain.hash);
  });

  it('is rejected unless whole seconds, in the episode and in a worker message', () => {
    const world = new SpiderWorld(ammo, JSON_ORDER_TRAINING_SIM_PARAMS);
    try {
      const phenome = buildPhenome({ genome: walker.cppn.genome, substrate: walker.substrate, oscillator: walker.controller.oscillator });
      expect(() => new EpisodeRunner().run(world, phenome, { task: 'walk', seconds: 2, seed: 1, io: walker.controller, stallSeconds: 1.5 }))
        .toThrow(/whole number of seconds/);
    } finally {
      world.dispose();
    }
    expect(() => parseToWorker({ v: PROTOCOL_VERSION, type: 'evaluate', job: 1, request: { ...request(walker, 2), stallSeconds: 1.5 } })).toThrow(/stallSeconds/);
  });
});

/**
 * walk_steer (src/evolve/episode/steer-task.ts): its command schedule, its credit on made-up
 * trajectories against sums written out here, and in real Bullet that its commands reach the
 * control loop (the same episode as plain walking until the first turn, then not).
 */
import { describe, expect, it } from 'vitest';
import { STEER_LEAD, STEER_RATE, STEER_TURN_WEIGHT, SteerTracker, steerSchedule } from '../../../src/evolve/episode/steer-task.js';
import { SURVIVAL_CREDIT, createTracker, type TickView } from '../../../src/evolve/episode/tasks.js';
import { EpisodeRunner } from '../../../src/evolve/episode/episode.js';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { SpiderWorld, POSE_FLOATS } from '../../../src/sim/world.js';
import { phenomeOf, readGenome } from './lead-fixtures.js';

const HZ = 60;
const view = (x: number, z: number, heading: number): TickView => ({ x, y: 0.9, z, vx: 0, vy: 0, vz: 0, heading, upright: 1 });

describe('walk_steer', () => {
  it('draws its commands from the seed: straight for 0-3 s, then whole-second segments of 2-5 s', () => {
    const a = steerSchedule(7, 600);
    expect(steerSchedule(7, 600)).toEqual(a);
    expect(steerSchedule(8, 600)).not.toEqual(a);
    // 0-3 s straight, then a turn in 4 of 5 seeds (the next segment may be straight too).
    const firsts = Array.from({ length: 200 }, (_, s) => steerSchedule(s, 60).findIndex((c) => c !== 0));
    expect(firsts.filter((f) => f <= 3).length / 200).toBeGreaterThan(0.7);
    expect(firsts).toContain(0);
    const runs: { c: number; len: number }[] = [];
    for (let k = 0; k < a.length; k++) {
      if (k > 0 && runs.length && a[k] === runs[runs.length - 1].c) runs[runs.length - 1].len++;
      else runs.push({ c: a[k], len: 1 });
    }
    // Two equal commands in a row merge, so a run is at least 2 s; both turns are common.
    expect(runs.slice(1, -1).every((r) => r.len >= 2)).toBe(true);
    const left = a.filter((c) => c === 1).length, right = a.filter((c) => c === -1).length;
    expect(left / a.length).toBeGreaterThan(0.25);
    expect(right / a.length).toBeGreaterThan(0.25);
    expect(new Set(a)).toEqual(new Set([-1, 0, 1]));
    // The turns alternate, so an episode asks for both.
    const turns = runs.filter((r) => r.c !== 0).map((r) => r.c);
    expect(turns.every((c, i) => i === 0 || c === -turns[i - 1])).toBe(true);
    expect(steerSchedule(7, 9.5)).toHaveLength(10);
  });

  it('credits walking straight when straight, and turning the commanded way when turning', () => {
    const seed = 3;
    const cmd = steerSchedule(seed, 20);
    const t = new SteerTracker(HZ, seed, 20, true, 2.5);
    // Walk 1 unit/s along the heading; turn 0.5 rad/s the commanded way, always.
    let x = 0, z = 0, h = 0.3;
    for (let k = 0; k < 20 * HZ; k++) {
      expect(t.steerAt(k)).toBe(STEER_RATE * cmd[Math.floor(k / HZ)]);
      t.tick(view(x, z, h));
      h += (0.5 * cmd[Math.floor(k / HZ)]) / HZ;
      x += Math.sin(h) / HZ; z += Math.cos(h) / HZ;
    }
    const f = t.finish(20, 20);
    // Per window: straight 1 unit (no turn); turning 2 x 0.5 rad + half of the forward progress.
    // The window's first tick only starts it, so its last step (1/60 s) falls into the next one.
    let want = 0;
    for (let k = 0; k < 20; k++) want += cmd[k] === 0 ? 1 : STEER_TURN_WEIGHT * 0.5 + 0.5;
    expect(f.value).toBeGreaterThan(want - 20 * 0.05 + SURVIVAL_CREDIT * 20);
    expect(f.value).toBeLessThan(want + SURVIVAL_CREDIT * 20);
    expect(f.terms.straightTurn).toBeLessThan(0.05);

    // The same path with every turn the wrong way: turning windows count against.
    const wrong = new SteerTracker(HZ, seed, 20, true, 2.5);
    x = 0; z = 0; h = 0.3;
    for (let k = 0; k < 20 * HZ; k++) {
      wrong.tick(view(x, z, h));
      h -= (0.5 * cmd[Math.floor(k / HZ)]) / HZ;
      x += Math.sin(h) / HZ; z += Math.cos(h) / HZ;
    }
    expect(wrong.finish(20, 20).terms.progress).toBeLessThan(f.terms.progress - 10);

    // Turning left only: the turns are credited at the worse (right) rate, 0.
    const oneWay = new SteerTracker(HZ, seed, 20, true, 2.5);
    x = 0; z = 0; h = 0.3;
    for (let k = 0; k < 20 * HZ; k++) {
      oneWay.tick(view(x, z, h));
      h += (0.5 * Math.max(0, cmd[Math.floor(k / HZ)])) / HZ;
      x += Math.sin(h) / HZ; z += Math.cos(h) / HZ;
    }
    const g = oneWay.finish(20, 20);
    expect(g.terms.turnLeft).toBeCloseTo(f.terms.turnLeft, 9);
    expect(g.terms.turnRight).toBeCloseTo(0, 9);
    const turningWindows = cmd.filter((c) => c !== 0).length;
    // It loses the turn credit (less what its straighter path gains in forward progress).
    expect(f.value - g.value).toBeGreaterThan(0.9 * STEER_TURN_WEIGHT * turningWindows * f.terms.turnLeft);
  });

  it('createTracker makes one with the episode seed; the other tasks do not steer', () => {
    expect(createTracker('walk_steer', HZ, 4, 5, 30).steerAt!(HZ * 29)).toBe(STEER_RATE * steerSchedule(5, 30)[29]);
    expect(createTracker('walk', HZ).steerAt).toBeUndefined();
    expect(createTracker('walk_steer', HZ, 4, 5, 30).leadAt!(HZ * 29)).toBe(0);
  });

  it('rules 5 commands a held lead instead of a turning frame', () => {
    const cmd = steerSchedule(5, 30);
    const t = createTracker('walk_steer', HZ, 5, 5, 30);
    for (let s = 0; s < 30; s++) {
      expect(t.leadAt!(HZ * s + 7)).toBe(STEER_LEAD * cmd[s]);
      expect(t.steerAt!(HZ * s + 7)).toBe(0);
    }
    expect(cmd.some((c) => c !== 0)).toBe(true);
  });

  it('steers the episode: the same as walking until the first turn, then not', async () => {
    const file = readGenome('public/genomes/arachne-walker-handover.json');
    const world = new SpiderWorld(await loadAmmoNode(), file.params.sim);
    try {
      // A seed whose first turn comes after some straight walking.
      const seed = [11, 12, 13, 14, 15, 16].find((s) => steerSchedule(s, 10).findIndex((c) => c !== 0) >= 2)!;
      const first = steerSchedule(seed, 10).findIndex((c) => c !== 0);
      const heads = (task: 'walk' | 'walk_steer'): number[] => {
        const out: number[] = [];
        const s = world.model.sternum * POSE_FLOATS;
        new EpisodeRunner().run(world, phenomeOf(file), {
          task, seconds: 10, seed, io: { oscillator: file.controller.oscillator }, continueAfterFall: true,
          onTick: (w) => out.push(w.poses[s + 5]),
        });
        return out;
      };
      const walk = heads('walk');
      const steer = heads('walk_steer');
      expect(steer.slice(0, first * HZ)).toEqual(walk.slice(0, first * HZ));
      expect(steer.slice(first * HZ + 1)).not.toEqual(walk.slice(first * HZ + 1));
    } finally {
      world.dispose();
    }
  });
});

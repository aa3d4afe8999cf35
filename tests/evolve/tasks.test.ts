import { describe, expect, it } from 'vitest';
import { createTracker, WALK_WINDOW_CAP, SURVIVAL_CREDIT, type TickView } from '../../src/evolve/tasks.js';
import { switchResponses, meanResponseTimes } from '../../src/evolve/response.js';

const view = (z: number, x = 0): TickView => ({ x, y: 0.8, z, vx: 0, vy: 0, vz: 0, heading: 0, upright: 1 });

describe('walk fitness', () => {
  it('credits sustained progress, not a lunge', () => {
    const hz = 60;
    const lunge = createTracker('walk', hz);
    for (let t = 0; t < 30; t++) lunge.tick(view((5 * t) / 30)); // 5 units in 0.5 s, then it falls
    const lunged = lunge.finish(0.5, 10);
    const walker = createTracker('walk', hz);
    for (let t = 0; t < 600; t++) walker.tick(view((1.5 * t) / hz)); // 1.5 units/s for 10 s
    const walked = walker.finish(10, 10);
    expect(lunged.value).toBeCloseTo(WALK_WINDOW_CAP + SURVIVAL_CREDIT * 0.5, 6);
    expect(lunged.terms.distance).toBeCloseTo(5 * 29 / 30, 6);
    expect(walked.value).toBeGreaterThan(14);
    expect(walked.value).toBeGreaterThan(3 * lunged.value);
  });

  it('subtracts the largest lateral drift and never goes below 0', () => {
    const t = createTracker('walk', 60);
    for (let k = 0; k < 120; k++) t.tick(view(-k / 60, k / 30));
    const f = t.finish(2, 10);
    expect(f.value).toBeCloseTo(SURVIVAL_CREDIT * 2, 9);
  });
});

describe('stand fitness', () => {
  it('prefers still, upright and long-lived', () => {
    const still = createTracker('stand', 60);
    const drifting = createTracker('stand', 60);
    for (let k = 0; k < 600; k++) {
      still.tick(view(0));
      drifting.tick(view(k / 300));
    }
    expect(still.finish(10, 10).value).toBeCloseTo(10, 6);
    expect(drifting.finish(10, 10).value).toBeLessThan(5);
  });
});

describe('response times', () => {
  it('measures the time to cross each threshold after a switch', () => {
    const trace = [];
    for (let k = 0; k < 600; k++) {
      const t = (k + 1) / 60;
      const mode = t <= 5 ? 'walk' : 'stand';
      const speed = mode === 'walk' ? 2 : Math.max(0, 2 - (t - 5) * 2); // slows at 2 units/s^2
      trace.push({ t, speed, mode });
    }
    const r = switchResponses(trace);
    expect(r).toHaveLength(1);
    // Analytically 0.5 s and 0.95 s after the switch; sampling at 60 Hz puts each within one tick.
    expect(Math.abs(r[0].times['below 1']! - 0.5)).toBeLessThanOrEqual(1 / 60 + 1e-9);
    expect(Math.abs(r[0].times['below 0.1']! - 0.95)).toBeLessThanOrEqual(1 / 60 + 1e-9);
    const m = meanResponseTimes(r);
    expect(m['walk->stand below 1'].reached).toBe(1);
  });
});

import { describe, expect, it } from 'vitest';
import { createTracker, WALK_WINDOW_CAP, SURVIVAL_CREDIT, LEAP_FACTOR, LEAP_HEIGHT, STOP_CREDIT, STOP_HORIZON, type TaskRules, type TickView } from '../../../src/evolve/episode/tasks.js';
import { switchResponses, meanResponseTimes } from '../../../src/evolve/episode/response-times.js';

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

  it('gives a window with a leap no credit (walking and turning)', () => {
    const hz = 60;
    const run = (task: 'walk' | 'turn_left' | 'walk_after_stand', leapAt: number | null, rules?: TaskRules) => {
      const t = createTracker(task, hz, rules);
      for (let k = 0; k < 3 * hz; k++) {
        const y = k === leapAt ? 0.8 * LEAP_FACTOR * 1.01 : 0.8;
        t.tick({ ...view((1.5 * k) / hz), y, heading: (0.5 * k) / hz });
      }
      return t.finish(3, 3);
    };
    for (const task of ['walk', 'turn_left'] as const) {
      const clean = run(task, null, 2);
      const leapt = run(task, hz + 10, 2); // one tick of the second window, above LEAP_FACTOR x the start height
      expect(clean.terms.leaps).toBe(0);
      expect(leapt.terms.leaps).toBe(1);
      // The second window's 1.5 units (0.5 rad) are lost; the others count as before.
      expect(clean.terms.progress - leapt.terms.progress).toBeCloseTo(task === 'walk' ? 1.5 : 0.5, 6);
    }
  });

  it('rules 3: standing tall (up to LEAP_HEIGHT) is no leap; above it, and above LEAP_FACTOR x the start, it is', () => {
    const hz = 60;
    const run = (peak: number, rules: TaskRules) => {
      const t = createTracker('walk', hz, rules);
      for (let k = 0; k < 3 * hz; k++) t.tick({ ...view((1.5 * k) / hz), y: k === hz + 10 ? peak : 0.8 });
      return t.finish(3, 3);
    };
    expect(run(2.4, 2).terms.leaps).toBe(1); // 3 x the start: a leap by version 2
    expect(run(2.4, 3).terms.leaps).toBe(0); // below LEAP_HEIGHT
    expect(run(2.4, 3).terms.progress).toBeCloseTo(1.5 * 179 / 60, 6); // z at the last tick
    expect(run(LEAP_HEIGHT + 0.01, 3).terms.leaps).toBe(1);
    expect(run(LEAP_HEIGHT + 0.01, 3).terms.progress).toBeCloseTo(1.5 * 179 / 60 - 1.5, 6); // the second window's 1.5 lost
  });

  it('scores by the rules version asked for: version 1 (session 1) counts the leap but still credits it', () => {
    const hz = 60;
    const run = (task: 'walk' | 'turn_left' | 'walk_after_stand', rules?: TaskRules) => {
      const t = createTracker(task, hz, rules);
      for (let k = 0; k < 3 * hz; k++) t.tick({ ...view((1.5 * k) / hz), y: k === hz + 10 ? 0.8 * LEAP_FACTOR * 1.01 : 0.8, heading: (0.5 * k) / hz });
      return t.finish(3, 3);
    };
    for (const task of ['walk', 'turn_left', 'walk_after_stand'] as const) {
      const v3 = run(task, 3);
      const v2 = run(task, 2);
      const v1 = run(task, 1);
      expect(run(task).value).toBe(run(task, 4).value); // the current rules
      expect(run(task, 4).value).toBe(v3.value); // the first tick faces +z: version 4's frame is version 3's
      expect(v3.terms.leaps).toBe(0); // 1.6 is below LEAP_HEIGHT
      expect(v3.value).toBe(v1.value);
      expect(v1.terms.leaps).toBe(1);
      expect(v1.value - v2.value).toBeCloseTo(task === 'turn_left' ? 0.5 : 1.5, 6);
    }
    expect(() => createTracker('walk', hz, 6 as TaskRules)).toThrow(/unknown task rules version 6/);
  });

  it('rules 4: a walk is measured from the heading it starts with, so a spider a turner left facing sideways walks forward', () => {
    const hz = 60;
    const h0 = 1.2; // facing 1.2 rad left of +z: forward is (sin h0, cos h0) in (x, z)
    const run = (rules: TaskRules, heading: number) => {
      const t = createTracker('walk', hz, rules);
      for (let k = 0; k < 3 * hz; k++) {
        const d = (1.5 * k) / hz; // 1.5 units/s along the facing direction
        t.tick({ ...view(0), x: 10 + d * Math.sin(heading), z: -4 + d * Math.cos(heading), heading: heading + 0.01 * k });
      }
      return t.finish(3, 3);
    };
    const own = run(4, h0);
    const straight = run(4, 0);
    expect(own.terms.distance).toBeCloseTo(1.5 * 179 / 60, 9);
    expect(own.terms.lateral).toBeLessThan(1e-9);
    expect(own.value).toBeCloseTo(straight.value, 9); // the same walk, whichever way it faces
    // Version 3 measures +z: the same walk earns the cos(h0) part and pays the sideways part as lateral drift.
    const old = run(3, h0);
    expect(old.terms.distance).toBeCloseTo(Math.cos(h0) * 1.5 * 179 / 60, 9);
    expect(old.terms.lateral).toBeCloseTo(Math.sin(h0) * 1.5 * 179 / 60, 9);
    expect(old.value).toBeLessThan(own.value - 3);
  });

  it('rules 4: walk_after_stand times its start along the heading it took over with', () => {
    const hz = 60;
    const h0 = Math.PI / 2; // facing +x: a walk that way has no +z speed at all
    const run = (rules: TaskRules) => {
      const t = createTracker('walk_after_stand', hz, rules);
      for (let k = 0; k < 3 * hz; k++) {
        const d = (2 * k) / hz; // 2 units/s, above both start thresholds from the first window
        t.tick({ ...view(0), x: d * Math.sin(h0), z: d * Math.cos(h0), heading: h0 });
      }
      return t.finish(3, 3);
    };
    const own = run(4);
    const old = run(3);
    expect(own.terms.toAbove0_5).toBeGreaterThanOrEqual(0);
    expect(own.terms.toAbove1_5).toBeGreaterThanOrEqual(0);
    expect(own.terms.toAbove1_5).toBeLessThan(0.5);
    expect(own.terms.response).toBeGreaterThan(1);
    expect(old.terms.toAbove0_5).toBe(-1); // +z never moves: never reached
    expect(old.terms.response).toBe(0);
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

describe('response tasks (after a switch)', () => {
  /** A sternum moving along z at speed(t) units/s, sampled at 60 Hz. */
  function drive(task: 'stand_after_walk' | 'walk_after_stand' | 'stop_after_walk', speed: (t: number) => number, seconds = 3) {
    const tracker = createTracker(task, 60);
    let z = 0;
    for (let k = 0; k < seconds * 60; k++) {
      z += speed(k / 60) / 60;
      tracker.tick(view(z));
    }
    return tracker.finish(seconds, seconds);
  }

  it('stand_after_walk: the stand fitness plus credit for slowing below 1 and 0.1 quickly', () => {
    const fast = drive('stand_after_walk', (t) => Math.max(0, 2 - 4 * t)); // stops in 0.5 s
    const slow = drive('stand_after_walk', (t) => Math.max(0, 2 - t)); // stops in 2 s
    const never = drive('stand_after_walk', () => 2);
    expect(fast.terms.toBelow1).toBeGreaterThan(0.2);
    expect(fast.terms.toBelow1).toBeLessThan(0.4);
    expect(fast.terms.toBelow0_1).toBeGreaterThan(fast.terms.toBelow1);
    expect(slow.terms.toBelow0_1).toBeGreaterThan(fast.terms.toBelow0_1);
    expect(fast.terms.response).toBeGreaterThan(slow.terms.response);
    expect(fast.value).toBeCloseTo(fast.terms.base + fast.terms.response, 12);
    expect(never.terms.toBelow1).toBe(-1);
    expect(never.terms.response).toBe(0);
    expect(never.value).toBe(never.terms.base);
    for (const f of [fast, slow, never]) expect(Number.isFinite(f.value) && f.value >= 0).toBe(true);
  });

  it('walk_after_stand: the walk fitness plus credit for reaching 0.5 and 1.5 quickly; no credit before a whole speed window', () => {
    const quick = drive('walk_after_stand', () => 2);
    const late = drive('walk_after_stand', (t) => (t < 1 ? 0 : 2));
    const backward = drive('walk_after_stand', () => -2);
    expect(backward.terms.toAbove0_5).toBe(-1);
    expect(backward.terms.response).toBe(0);
    // Speed counts once 10 ticks of the candidate's own positions are in: 10 / 60 s at the earliest.
    expect(quick.terms.toAbove0_5).toBeCloseTo(10 / 60, 12);
    expect(late.terms.toAbove0_5).toBeGreaterThan(1);
    expect(quick.terms.response).toBeGreaterThan(late.terms.response);
    expect(quick.value).toBeCloseTo(quick.terms.base + quick.terms.response, 12);
  });

  it('scales the response credit by the fraction survived', () => {
    const t = createTracker('stand_after_walk', 60);
    for (let k = 0; k < 60; k++) t.tick(view(0));
    const full = t.finish(1, 1);
    const t2 = createTracker('stand_after_walk', 60);
    for (let k = 0; k < 60; k++) t2.tick(view(0));
    const half = t2.finish(1, 2);
    expect(half.terms.response).toBeCloseTo(full.terms.response / 2, 12);
  });

  it('stop_after_walk: the stand fitness plus STOP_CREDIT x (1 - t / STOP_HORIZON) for a stop below 0.1 at t, scaled by the fraction survived', () => {
    // A sternum that moves 1.5 / 60 units in each of its first `ticks` ticks and then stands.
    const run = (ticks: number, alive = 3, seconds = 3) => {
      const t = createTracker('stop_after_walk', 60);
      let z = 0;
      for (let k = 0; k < seconds * 60; k++) {
        if (k < ticks) z += 1.5 / 60;
        t.tick(view(z));
      }
      return t.finish(alive, seconds);
    };
    // The meter's window at tick k (from 0) spans positions k-10..k, i.e. the steps of ticks k-9..k,
    // and its speed is 1.5 x (moving steps in it) / 10: 0.15 with one, so below 0.1 only with none,
    // first at k = ticks + 9; a tick k is k / 60 s after the handover.
    for (const ticks of [30, 54, 90]) {
      const f = run(ticks);
      const stopAt = (ticks + 9) / 60;
      expect(f.terms.toBelow0_1).toBeCloseTo(stopAt, 12);
      expect(f.terms.stop).toBeCloseTo(STOP_CREDIT * (1 - stopAt / STOP_HORIZON), 12);
      expect(f.value).toBeCloseTo(f.terms.base + f.terms.stop, 12);
    }
    expect(run(30).value).toBeGreaterThan(run(54).value);
    // Never stopping (or stopping after STOP_HORIZON) earns no stop credit.
    const never = run(180);
    expect(never.terms.toBelow0_1).toBe(-1);
    expect(never.terms.stop).toBe(0);
    expect(run(120).terms.stop).toBe(0);
    // Half the episode survived: half the credit.
    expect(run(30, 1.5, 3).terms.stop).toBeCloseTo(run(30).terms.stop / 2, 12);
    // The stand part is stand_after_walk's base on the same motion.
    let z = 0;
    const sw = createTracker('stand_after_walk', 60);
    for (let k = 0; k < 180; k++) { if (k < 30) z += 1.5 / 60; sw.tick(view(z)); }
    expect(run(30).terms.base).toBe(sw.finish(3, 3).terms.base);
  });
});

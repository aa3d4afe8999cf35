/**
 * The drive metrics on constructed traces, against figures worked out by hand (hz = 10, so a
 * tick is 0.1 s, the stall window 10 ticks starting 20 ticks in, the fall clearance 10 ticks).
 */
import { describe, expect, it } from 'vitest';
import { percentile, sessionMetrics, summarize, type DriveTrace } from '../../../src/evolve/drive/drive-metrics.js';
import { parseKeySchedule, randomSchedule } from '../../../src/evolve/drive/drive-schedule.js';
import { Rng } from '../../../src/core/rng.js';

/** Segments of [controller, ticks, speed per tick]; heading 0 and never down unless set after. */
function trace(initial: string, segments: [string, number, (i: number) => number][]): DriveTrace {
  const t: DriveTrace = { hz: 10, initial, heading0: 0, active: [], speed: [], heading: [], down: [] };
  for (const [name, n, speed] of segments) {
    for (let i = 0; i < n; i++) { t.active.push(name); t.speed.push(speed(i)); t.heading.push(0); t.down.push(false); }
  }
  return t;
}

describe('drive metrics', () => {
  it('times, stalls, turns and falls of a constructed session', () => {
    const walk1 = [0.5, 1.0, 1.4, 1.6]; // then 2.0, with 0.2 over ticks 25..34
    const stand1 = [1.0, 0.5, 0.3, 0.05];
    const t = trace('rest', [
      ['walk', 40, (i) => walk1[i] ?? (i >= 25 && i < 35 ? 0.2 : 2.0)], // ticks 0-39
      ['stand', 20, (i) => stand1[i] ?? 0.05], //                         ticks 40-59
      ['walk', 10, () => 0.1], //                                          60-69: never above 1.5
      ['stand', 5, () => 0.5], //                                          70-74: never below 0.1
      ['turn_left', 10, () => 0.3], //                                     75-84
      ['turn_right', 20, () => 0.3], //                                    85-104
    ]);
    // Left: +0.1 a tick from 3.0, across +-pi; right: -0.05 a tick.
    t.heading[74] = 3.0;
    const wrapPi = (a: number) => (a > Math.PI ? a - 2 * Math.PI : a);
    for (let k = 75; k < 85; k++) t.heading[k] = wrapPi(3.0 + 0.1 * (k - 74));
    for (let k = 85; k < 105; k++) t.heading[k] = t.heading[84] - 0.05 * (k - 84);
    // Down at 50-52 and 55 (under 1 s apart: one fall), again at 90 (34 ticks later: a second).
    for (const k of [50, 51, 52, 55, 90]) t.down[k] = true;

    const m = sessionMetrics(t);
    expect(m.seconds).toBeCloseTo(10.5, 12);
    // Switch to walk at tick 0, first above 1.5 at tick 3: (3 + 1 - 0) / 10. The second: unreached, 1 s.
    expect(m.starts).toEqual([{ at: 0, seconds: 0.4, reached: true }, { at: 6, seconds: 1, reached: false }]);
    // Switch to stand at tick 40, first below 0.1 at tick 43: 0.4 s. The second: unreached, 0.5 s.
    expect(m.stops.map((e) => [e.at, +e.seconds.toFixed(12), e.reached])).toEqual([[4, 0.4, true], [7, 0.5, false]]);
    // The 4 s walk: the window of ticks 25-34 (mean 0.2) starts 2.5 s in: a stall. The 1 s walk is too short to judge.
    expect([m.stalls, m.walkPeriods]).toEqual([1, 1]);
    expect(m.turnLeft.radians).toBeCloseTo(1.0, 9);
    expect(m.turnLeft.seconds).toBeCloseTo(1.0, 12);
    expect(m.turnRight.radians).toBeCloseTo(-1.0, 9);
    expect(m.falls).toBe(2);

    const s = summarize([m]);
    expect(s).toMatchObject({
      sessions: 1, falls: 2, stalls: 1, walk_periods: 1,
      stop_events: 2, stop_unreached: 1, stop_time_p50: 0.4, stop_time_p95: 0.5,
      start_events: 2, start_unreached: 1, start_time_p50: 0.4, start_time_p95: 1,
      turn_rate_left: 1, turn_rate_right: 0.5, // rad/s the way the key asks: 1.0 rad in 1 s, 1.0 rad in 2 s
    });
    // The p95s fall on unreached events: only lower bounds. The p50s are exact.
    expect(s.lower_bounds).toEqual(['stop_time_p95', 'start_time_p95']);
    const walkSum = 0.5 + 1.0 + 1.4 + 1.6 + 26 * 2.0 + 10 * 0.2 + 10 * 0.1;
    expect(s.walk_speed_mean).toBeCloseTo(walkSum / 50, 4);

    // The events in context: the first slow window starts at tick 24 of the first walk (from rest:
    // 2.0 + 9 x 0.2 over 10 ticks is 0.38 < 0.5);
    // the first fall at tick 50 under stand, 1 s after its switch at tick 40 (from walk); the
    // second at tick 90 under turn_right, 0.5 s after its switch at tick 85 (from turn_left).
    expect(m.events).toEqual([
      { kind: 'stall', at: 2.4, controller: 'walk', sinceSwitch: 2.4, from: 'rest', fromRan: 'rest' },
      { kind: 'fall', at: 5, controller: 'stand', sinceSwitch: 1, from: 'walk', fromRan: 'walk', fromSeconds: 4 },
      { kind: 'fall', at: 9, controller: 'turn_right', sinceSwitch: 0.5, from: 'turn_left', fromRan: 'turn_left', fromSeconds: 1 },
    ]);
    expect(s.falls_by_controller).toEqual({ stand: 1, turn_right: 1 });
    expect(s.falls_after_switch).toBe(2); // both within SWITCH_FALL_SECONDS of their switch
    expect(s.stalls_after).toEqual({ rest: 1 });
  });

  it('stop distance: the speed summed from the switch to the stop, over hz; to the end when it never stops', () => {
    const t = trace('walk', [
      ['stand', 20, (i) => [1.5, 1.0, 0.5, 0.2, 0.05][i] ?? 0.01], // stops on tick 4: (1.5 + 1 + 0.5 + 0.2 + 0.05) / 10
      ['walk', 10, () => 2.0],
      ['stand', 5, () => 0.4], //                                     never stops: 5 x 0.4 / 10
    ]);
    const m = sessionMetrics(t);
    expect(m.stops.map((e) => e.seconds)).toEqual([0.5, 0.5]);
    expect(m.stopDistances[0]).toBeCloseTo(0.325, 12);
    expect(m.stopDistances[1]).toBeCloseTo(0.2, 12);
    expect(summarize([m])).toMatchObject({ stop_distance_p50: 0.2, stop_distance_p95: 0.325 });
  });

  it('settled speed: the largest speed 3 s or more into a stand of 5 s or more', () => {
    const t = trace('walk', [
      ['stand', 60, (i) => (i < 30 ? 1.0 : i === 45 ? 0.3 : 0.05)], // 6 s; from tick 30 on, at most 0.3
      ['walk', 10, () => 2.0],
      ['stand', 49, () => 0.5], //                                     4.9 s: too short to judge
      ['walk', 10, () => 2.0],
      ['stand', 50, (i) => (i === 29 ? 0.9 : i === 49 ? 0.2 : 0.01)], // 5 s; tick 29 is before 3 s, so 0.2
    ]);
    const m = sessionMetrics(t);
    expect(m.settled).toEqual([0.3, 0.2]);
    expect(summarize([m])).toMatchObject({ settled_events: 2, settled_speed_p50: 0.2, settled_speed_p95: 0.3 });
    // A stand already running at the start of the trace began with no switch: not judged.
    expect(sessionMetrics(trace('stand', [['stand', 60, () => 0.4]])).settled).toEqual([]);
  });

  it('an event names what really ran before the switch and how long that key was in force', () => {
    // Stand 1 s, then A for 2.5 s (a steered walker under turn_left, after 0.5 s of the rest pose),
    // then W: slow from 2 s on, a stall.
    const t = trace('stand', [['stand', 10, () => 0], ['turn_left', 25, () => 1], ['walk', 40, (i) => (i < 20 ? 1 : 0.1)]]);
    t.running = [...t.active.slice(0, 10), ...new Array(5).fill('rest'), ...new Array(20).fill('turn_left:steered'), ...t.active.slice(35)];
    const [stall] = sessionMetrics(t).events;
    expect(stall).toEqual({ kind: 'stall', at: 5.5, controller: 'walk', sinceSwitch: 2, from: 'turn_left', fromRan: 'turn_left:steered', fromSeconds: 2.5 });
  });

  it('a fall under the controller that ran from the start of the trace has no switch to blame', () => {
    const t = trace('walk', [['walk', 50, () => 2]]);
    t.down[30] = true;
    const m = sessionMetrics(t);
    expect(m.events).toEqual([{ kind: 'fall', at: 3, controller: 'walk', sinceSwitch: 3, from: '' }]);
    expect(summarize([m]).falls_after_switch).toBe(0);
  });

  it('the stall window: a mean of exactly 0.5 is no stall, 0.49 is; a walk under 3 s is never judged', () => {
    const at = (v: number) => (i: number) => (i >= 20 && i < 30 ? v : 2);
    expect(sessionMetrics(trace('stand', [['walk', 30, at(0.5)]])).stalls).toBe(0);
    expect(sessionMetrics(trace('stand', [['walk', 30, at(0.49)]])).stalls).toBe(1);
    // Slow in the first 2 s only: no stall.
    expect(sessionMetrics(trace('stand', [['walk', 40, (i) => (i < 20 ? 0 : 2)]])).stalls).toBe(0);
    const short = sessionMetrics(trace('stand', [['walk', 29, () => 0]]));
    expect([short.stalls, short.walkPeriods]).toEqual([0, 0]);
  });

  it('times only switches: no event for the controller already running, no start from a turn', () => {
    const m = sessionMetrics(trace('walk', [['walk', 30, () => 2], ['turn_left', 5, () => 1], ['walk', 5, () => 2]]));
    expect(m.starts).toEqual([]);
    const fromRest = sessionMetrics(trace('rest', [['stand', 5, () => 0.05]]));
    expect(fromRest.stops).toEqual([{ at: 0, seconds: 0.1, reached: true }]);
  });

  it('nearest-rank percentiles; a lower bound only when an unreached time lies at or below', () => {
    const ev = (xs: number[], unreached: number[] = []) => xs.map((seconds) => ({ at: 0, seconds, reached: !unreached.includes(seconds) }));
    expect(percentile(ev([5, 1, 4, 2, 3]), 0.5)).toEqual({ seconds: 3, lowerBound: false });
    expect(percentile(ev([5, 1, 4, 2, 3]), 0.95)).toEqual({ seconds: 5, lowerBound: false });
    expect(percentile(ev([5, 1, 4, 2, 3], [5]), 0.5)).toEqual({ seconds: 3, lowerBound: false });
    expect(percentile(ev([5, 1, 4, 2, 3], [2]), 0.5)).toEqual({ seconds: 3, lowerBound: true });
    expect(percentile([], 0.5)).toBeNull();
    expect(summarize([]).stop_time_p95).toBeNull();
  });

  it('schedules: parsed with clear errors; random holds from the seeded Rng, the session length exact', () => {
    expect(parseKeySchedule('W:6, s:5,none:2,A:0.5')).toEqual([
      { key: 'W', seconds: 6 }, { key: 'S', seconds: 5 }, { key: 'none', seconds: 2 }, { key: 'A', seconds: 0.5 },
    ]);
    expect(() => parseKeySchedule('W:6,X:2')).toThrow(/--keys: expected KEY:SECONDS.*"X:2"/);
    expect(() => parseKeySchedule('W:0')).toThrow(/seconds must be > 0/);
    expect(() => parseKeySchedule('W:4000')).toThrow(/at most 3600/);
    const a = randomSchedule(new Rng(7), 180);
    expect(randomSchedule(new Rng(7), 180)).toEqual(a);
    expect(a.reduce((s, h) => s + h.seconds, 0)).toBeCloseTo(180, 9);
    expect(a.slice(0, -1).every((h) => h.seconds >= 0.5 && h.seconds < 20)).toBe(true);
    expect(new Set(a.map((h) => h.key)).size).toBeGreaterThan(2);
  });
});

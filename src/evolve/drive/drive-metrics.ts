/**
 * What a person driving the spider would notice, measured on a per-tick trace (pure: no world).
 *
 * A *period* is a maximal run of ticks under one controller; it begins with a switch (a key that
 * changed the controller) unless it continues the controller that ran before the trace.
 * - stop time: after a switch to stand (from anything), seconds until the speed first drops
 *   below 0.1; start time: after a switch to walk from stand or rest, until it first exceeds 1.5
 *   (the paper's outer thresholds, section 3.3; the same switches the page's response table times). The press is at the period's first tick (time i / hz), a speed sample follows
 *   its tick (time (k + 1) / hz), so a threshold crossed on the first tick takes 1 / hz.
 *   Not reached before the next switch (or the end): the period's length, flagged unreached.
 * - stall: a walk period of 3 s or more in which some 1 s window (60 ticks at 60 Hz) starting
 *   2 s or more after the switch has a mean speed below 0.5; at most one per period.
 * - fall: the world counts the spider down (trace.down) after at least 1 s in which it did not
 *   (the first one is SpiderWorld's own fall; a spider lying on the ground is one fall).
 * - settled speed: in a stand period of 5 s or more that began with a switch, the largest speed from
 *   3 s after the switch to its end: how still the spider stays once stopped (a stander that takes
 *   over from a bridge and then shifts its feet shows here, not in the stop time).
 * - stop distance (session 22): per stop, the sternum's path from the switch to the stop, the
 *   speed summed over those ticks x 1 / hz (to the period's end when it never stops): how far the
 *   spider slides after S. A brake can stop sooner yet slide further (the rest pose against the
 *   evolved stander), so the time alone does not say what a person sees.
 * - turn rate: heading change (unwrapped, per tick) over the ticks a turning controller ran,
 *   divided by their time; positive when turning the way the key asks.
 * A bridged switch (transitions.ts) is measured from the key: its period begins at the press, and
 * only a fall names the controller that was really running (trace.running).
 */
import { STARTS_FROM, START_ABOVE, STOP_BELOW } from '../episode/response-times.js';

export interface DriveTrace {
  hz: number;
  /** Controller running before the first tick. */
  initial: string;
  /** Heading (rad) before the first tick. */
  heading0: number;
  /**
   * Per control tick: the controller the keys asked for (the periods follow it, so a bridged
   * switch is timed from the key press and a held turn counts its bridge), then the speed,
   * heading and fall state after it.
   */
  active: string[];
  /** Per control tick, the controller that really ran it (during a bridge its `via`, transitions.ts); absent: `active`. */
  running?: string[];
  speed: number[];
  heading: number[];
  down: boolean[];
}

export { STOP_BELOW, START_ABOVE };
export const STALL = Object.freeze({ minHoldSeconds: 3, skipSeconds: 2, windowSeconds: 1, below: 0.5 });
export const FALL_CLEAR_SECONDS = 1;
export const SETTLED = Object.freeze({ minHoldSeconds: 5, afterSeconds: 3 });

export interface ResponseEvent {
  /** Seconds into the trace of the switch. */
  at: number;
  /** Seconds to the threshold, or the period's length when not reached. */
  seconds: number;
  reached: boolean;
}

export interface TurnTotal {
  radians: number;
  seconds: number;
}

export interface SessionMetrics {
  seconds: number;
  falls: number;
  stalls: number;
  /** Walk periods long enough to be judged for a stall. */
  walkPeriods: number;
  stops: ResponseEvent[];
  /** Per stop, in the order of `stops`: units travelled from the switch to the stop (see the header). */
  stopDistances: number[];
  starts: ResponseEvent[];
  /** Per stand period of SETTLED.minHoldSeconds or more after a switch: its largest speed from SETTLED.afterSeconds on. */
  settled: number[];
  turnLeft: TurnTotal;
  turnRight: TurnTotal;
  /** Ticks under the walk controller and the sum of their speeds (for the mean). */
  walkTicks: number;
  walkSpeedSum: number;
  /** Every fall and stall, with the controller that ran and how long since the switch to it. */
  events: DriveEvent[];
}

/** A fall or a stall in its context: which controller was running, since when, after which. */
export interface DriveEvent {
  kind: 'fall' | 'stall';
  /** Seconds into the trace (a fall: its first down tick; a stall: the start of the slow window). */
  at: number;
  controller: string;
  /** Seconds since that controller took over (a stall: since the walk began). */
  sinceSwitch: number;
  /** The controller before it ('' when it ran from the start of the trace). */
  from: string;
  /**
   * What really ran last before the switch (trace.running: a steered walker under its slot's
   * name, e.g. 'turn_left:steered', or a bridge's 'rest') and how long the key before had been in
   * force (s); absent when the period did not begin with a switch (fromSeconds: or began the trace). A handover can depend on both:
   * session 12 found the walker stalling after the left turner only after turns of 8-30 s.
   */
  fromRan?: string;
  fromSeconds?: number;
}

/** A fall this soon after a switch counts as the switch's (summarize's falls_after_switch). */
export const SWITCH_FALL_SECONDS = 2;

interface Period { name: string; from: string; start: number; end: number; switched: boolean }

function periods(t: DriveTrace): Period[] {
  const out: Period[] = [];
  for (let i = 0; i < t.active.length; i++) {
    const prev = i === 0 ? t.initial : t.active[i - 1];
    if (i === 0 || t.active[i] !== prev) out.push({ name: t.active[i], from: prev, start: i, end: i + 1, switched: t.active[i] !== prev });
    else out[out.length - 1].end = i + 1;
  }
  return out;
}

function response(t: DriveTrace, p: Period, crossed: (speed: number) => boolean): ResponseEvent {
  for (let k = p.start; k < p.end; k++) {
    if (crossed(t.speed[k])) return { at: p.start / t.hz, seconds: (k + 1 - p.start) / t.hz, reached: true };
  }
  return { at: p.start / t.hz, seconds: (p.end - p.start) / t.hz, reached: false };
}

/** The first tick of a walk period's stall (see the header), or -1; `sums` are prefix sums of the speed. */
function stallTick(t: DriveTrace, p: Period, sums: Float64Array): number {
  const win = Math.round(STALL.windowSeconds * t.hz);
  for (let s = p.start + Math.round(STALL.skipSeconds * t.hz); s + win <= p.end; s++) {
    if ((sums[s + win] - sums[s]) / win < STALL.below) return s;
  }
  return -1;
}

function wrap(d: number): number {
  return d > Math.PI ? d - 2 * Math.PI : d < -Math.PI ? d + 2 * Math.PI : d;
}

export function sessionMetrics(t: DriveTrace): SessionMetrics {
  const n = t.active.length;
  const sums = new Float64Array(n + 1);
  for (let i = 0; i < n; i++) sums[i + 1] = sums[i] + t.speed[i];
  const m: SessionMetrics = {
    seconds: n / t.hz, falls: 0, stalls: 0, walkPeriods: 0, stops: [], stopDistances: [], starts: [], settled: [],
    turnLeft: { radians: 0, seconds: 0 }, turnRight: { radians: 0, seconds: 0 }, walkTicks: 0, walkSpeedSum: 0, events: [],
  };
  const all = periods(t);
  const context = (i: number) => {
    const p = all[i];
    if (!p.switched) return { controller: p.name, from: '' };
    const prev = all[i - 1];
    return { controller: p.name, from: p.from, fromRan: t.running?.[p.start - 1] ?? p.from, ...(prev ? { fromSeconds: (prev.end - prev.start) / t.hz } : {}) };
  };
  for (const [pIndex, p] of all.entries()) {
    if (p.name === 'stand' && p.switched) {
      const stop = response(t, p, (s) => s < STOP_BELOW);
      m.stops.push(stop);
      m.stopDistances.push((sums[p.start + Math.round(stop.seconds * t.hz)] - sums[p.start]) / t.hz);
      if (p.end - p.start >= Math.round(SETTLED.minHoldSeconds * t.hz)) {
        let max = 0;
        for (let k = p.start + Math.round(SETTLED.afterSeconds * t.hz); k < p.end; k++) max = Math.max(max, t.speed[k]);
        m.settled.push(max);
      }
    }
    if (p.name === 'walk') {
      if (p.switched && STARTS_FROM.includes(p.from)) m.starts.push(response(t, p, (s) => s > START_ABOVE));
      if (p.end - p.start >= Math.round(STALL.minHoldSeconds * t.hz)) {
        m.walkPeriods++;
        const s = stallTick(t, p, sums);
        if (s >= 0) {
          m.stalls++;
          m.events.push({ kind: 'stall', at: s / t.hz, sinceSwitch: (s - p.start) / t.hz, ...context(pIndex) });
        }
      }
      m.walkTicks += p.end - p.start;
      m.walkSpeedSum += sums[p.end] - sums[p.start];
    }
    const turn = p.name === 'turn_left' ? m.turnLeft : p.name === 'turn_right' ? m.turnRight : null;
    if (turn) {
      for (let k = p.start; k < p.end; k++) turn.radians += wrap(t.heading[k] - (k === 0 ? t.heading0 : t.heading[k - 1]));
      turn.seconds += (p.end - p.start) / t.hz;
    }
  }
  const clear = Math.round(FALL_CLEAR_SECONDS * t.hz);
  let upTicks = clear;
  let pi = 0;
  for (let i = 0; i < n; i++) {
    if (t.down[i]) {
      if (upTicks >= clear) {
        m.falls++;
        while (all[pi].end <= i) pi++;
        const ctx = context(pi);
        m.events.push({ kind: 'fall', at: i / t.hz, sinceSwitch: (i - all[pi].start) / t.hz, ...ctx, controller: t.running?.[i] ?? ctx.controller });
      }
      upTicks = 0;
    } else upTicks++;
  }
  m.events.sort((a, b) => a.at - b.at);
  return m;
}

export interface Percentile {
  seconds: number;
  /** An unreached event (its true time unknown, at least its period) lies at or below the value: the true percentile may be higher. */
  lowerBound: boolean;
}

/** Nearest-rank percentile (the ceil(p x n)-th smallest) of the events' times; null with no events. */
export function percentile(events: readonly ResponseEvent[], p: number): Percentile | null {
  if (events.length === 0) return null;
  const value = nearestRank(events.map((e) => e.seconds), p);
  return { seconds: value, lowerBound: events.some((e) => !e.reached && e.seconds <= value) };
}

/** The nearest-rank percentile of `xs` (non-empty): its ceil(p x n)-th smallest, 0 < p <= 1. */
export function nearestRank(xs: readonly number[], p: number): number {
  const sorted = [...xs].sort((a, b) => a - b);
  return sorted[Math.max(0, Math.ceil(p * sorted.length) - 1)];
}

const round = (x: number): number => Math.round(x * 1e4) / 1e4;

/** Counts per name, in sorted key order (so the JSON line is the same for the same events). */
function countBy(names: readonly string[]): Record<string, number> {
  const out: Record<string, number> = {};
  for (const n of [...names].sort()) out[n] = (out[n] ?? 0) + 1;
  return out;
}

/** The run's figures over all sessions (events pooled), as `arachne drive --json` prints them. */
export function summarize(sessions: readonly SessionMetrics[]) {
  const all = <K extends 'stops' | 'starts'>(k: K) => sessions.flatMap((s) => s[k]);
  const sum = (f: (s: SessionMetrics) => number) => sessions.reduce((a, s) => a + f(s), 0);
  const lowerBounds: string[] = [];
  const pct = (name: string, events: ResponseEvent[], p: number): number | null => {
    const r = percentile(events, p);
    if (r?.lowerBound) lowerBounds.push(name);
    return r ? round(r.seconds) : null;
  };
  const rate = (radians: number, seconds: number, sign: number) => (seconds > 0 ? round((sign * radians) / seconds) : null);
  const falls = sessions.flatMap((s) => s.events).filter((e) => e.kind === 'fall');
  const stops = all('stops');
  const starts = all('starts');
  const settled = sessions.flatMap((s) => s.settled);
  const slides = sessions.flatMap((s) => s.stopDistances);
  const walkTicks = sum((s) => s.walkTicks);
  return {
    sessions: sessions.length,
    seconds: round(sum((s) => s.seconds)),
    falls: sum((s) => s.falls),
    stalls: sum((s) => s.stalls),
    walk_periods: sum((s) => s.walkPeriods),
    stop_events: stops.length,
    stop_unreached: stops.filter((e) => !e.reached).length,
    stop_time_p50: pct('stop_time_p50', stops, 0.5),
    stop_time_p95: pct('stop_time_p95', stops, 0.95),
    stop_distance_p50: slides.length > 0 ? round(nearestRank(slides, 0.5)) : null,
    stop_distance_p95: slides.length > 0 ? round(nearestRank(slides, 0.95)) : null,
    start_events: starts.length,
    start_unreached: starts.filter((e) => !e.reached).length,
    start_time_p50: pct('start_time_p50', starts, 0.5),
    start_time_p95: pct('start_time_p95', starts, 0.95),
    settled_events: settled.length,
    settled_speed_p50: settled.length > 0 ? round(nearestRank(settled, 0.5)) : null,
    settled_speed_p95: settled.length > 0 ? round(nearestRank(settled, 0.95)) : null,
    turn_rate_left: rate(sum((s) => s.turnLeft.radians), sum((s) => s.turnLeft.seconds), 1),
    turn_rate_right: rate(sum((s) => s.turnRight.radians), sum((s) => s.turnRight.seconds), -1),
    turn_seconds_left: round(sum((s) => s.turnLeft.seconds)),
    turn_seconds_right: round(sum((s) => s.turnRight.seconds)),
    walk_speed_mean: walkTicks > 0 ? round(sum((s) => s.walkSpeedSum) / walkTicks) : null,
    lower_bounds: lowerBounds,
    // Where the falls happen: under which controller, and how many within SWITCH_FALL_SECONDS of a switch.
    falls_by_controller: countBy(falls.map((e) => e.controller)),
    falls_after_switch: falls.filter((e) => e.from !== '' && e.sinceSwitch < SWITCH_FALL_SECONDS).length,
    stalls_after: countBy(sessions.flatMap((s) => s.events).filter((e) => e.kind === 'stall').map((e) => e.from || 'start')),
  };
}

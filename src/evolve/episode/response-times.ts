/**
 * Response times after controller switches, at the paper's thresholds
 * (section 3.3): walk -> stand, the time until the speed first falls below 1
 * and below 0.1; stand -> walk, until it first rises above 0.5 and above 1.5.
 * A threshold never reached before the next switch counts as not reached.
 *
 * Speed is the horizontal sternum speed over a short window of positions
 * (SpeedMeter), the same in the switching experiment and in the tasks that
 * reward a fast response (tasks.ts: stand_after_walk, walk_after_stand).
 *
 * switchResponses() times a whole recorded trace (arachne switch); ResponseMeter
 * times switches as they happen, tick by tick (the page's Drive table), with
 * the same thresholds.
 */
import { hypot2 } from '../../core/det-math.js';

export interface SpeedSample {
  /** Seconds since the experiment began. */
  t: number;
  speed: number;
  mode: string;
}

export interface SwitchResponse {
  from: string;
  to: string;
  at: number;
  /** threshold label -> seconds, or null when not reached before the next switch. */
  times: Record<string, number | null>;
}

/** The paper's outer thresholds (units/s): a stop is the speed below STOP_BELOW, a start above START_ABOVE (the drive test's, stop_after_walk's). */
export const STOP_BELOW = 0.1;
export const START_ABOVE = 1.5;

export const RESPONSE_THRESHOLDS: Record<string, { below?: number; above?: number }[]> = {
  'walk->stand': [{ below: 1 }, { below: STOP_BELOW }],
  'stand->walk': [{ above: 0.5 }, { above: START_ABOVE }],
};

/** The paper's mean response times (s), section 3.3, keyed like meanResponseTimes. */
export const PAPER_RESPONSE_TIMES: Readonly<Record<string, number>> = {
  'walk->stand below 1': 0.41,
  'walk->stand below 0.1': 1.54,
  'stand->walk above 0.5': 0.09,
  'stand->walk above 1.5': 0.65,
};

/** Ticks over which speed is measured from sternum positions (1/6 s at 60 Hz). */
export const SPEED_WINDOW_TICKS = 10;

/** Horizontal (x, z) sternum speed over the last SPEED_WINDOW_TICKS ticks, from a ring of positions. */
export class SpeedMeter {
  private readonly ring = new Float64Array(2 * (SPEED_WINDOW_TICKS + 1));
  private count = 0;
  private head = 0;

  reset(): void {
    this.count = 0;
    this.head = 0;
  }

  push(x: number, z: number): void {
    const len = this.ring.length / 2;
    this.ring[2 * this.head] = x;
    this.ring[2 * this.head + 1] = z;
    this.head = (this.head + 1) % len;
    this.count++;
  }

  /** True once a whole window of positions has been seen. */
  get full(): boolean { return this.count > SPEED_WINDOW_TICKS; }

  /** Units/s at `hz` ticks per second; over fewer ticks while the window fills, 0 before two positions. */
  speed(hz: number): number {
    return this.measure(hz, false);
  }

  /** Like speed(), along +z (the spider's forward) only, and 0 when going backward. */
  forwardSpeed(hz: number): number {
    return this.measure(hz, true);
  }

  private measure(hz: number, forward: boolean): number {
    if (this.count < 2) return 0;
    const n = Math.min(this.count, SPEED_WINDOW_TICKS + 1);
    const len = this.ring.length / 2;
    const newest = (this.head - 1 + len) % len;
    const oldest = (this.head - n + len) % len;
    const dx = this.ring[2 * newest] - this.ring[2 * oldest];
    const dz = this.ring[2 * newest + 1] - this.ring[2 * oldest + 1];
    return ((forward ? Math.max(0, dz) : hypot2(dx, dz)) * hz) / (n - 1);
  }
}

/** Whether `speed` has crossed threshold `th`. */
export function crossed(th: { below?: number; above?: number }, speed: number): boolean {
  return (th.below !== undefined && speed < th.below) || (th.above !== undefined && speed > th.above);
}

export function thresholdLabel(t: { below?: number; above?: number }): string {
  return t.below !== undefined ? `below ${t.below}` : `above ${t.above}`;
}

export function switchResponses(trace: readonly SpeedSample[]): SwitchResponse[] {
  const out: SwitchResponse[] = [];
  for (let i = 1; i < trace.length; i++) {
    if (trace[i].mode === trace[i - 1].mode) continue;
    const key = `${trace[i - 1].mode}->${trace[i].mode}`;
    const thresholds = RESPONSE_THRESHOLDS[key];
    if (!thresholds) continue;
    const at = trace[i].t;
    const times: Record<string, number | null> = {};
    for (const th of thresholds) {
      let hit: number | null = null;
      for (let k = i; k < trace.length && trace[k].mode === trace[i].mode; k++) {
        if (crossed(th, trace[k].speed)) {
          hit = trace[k].t - at;
          break;
        }
      }
      times[thresholdLabel(th)] = hit;
    }
    out.push({ from: trace[i - 1].mode, to: trace[i].mode, at, times });
  }
  return out;
}

/** Mean of each threshold's reached times over all switches of that kind, and how many were reached. */
export function meanResponseTimes(responses: readonly SwitchResponse[]): Record<string, { mean: number | null; reached: number; switches: number }> {
  const acc: Record<string, { sum: number; reached: number; switches: number }> = {};
  for (const r of responses) {
    for (const [label, t] of Object.entries(r.times)) {
      const key = `${r.from}->${r.to} ${label}`;
      acc[key] ??= { sum: 0, reached: 0, switches: 0 };
      acc[key].switches++;
      if (t !== null) { acc[key].sum += t; acc[key].reached++; }
    }
  }
  return Object.fromEntries(Object.entries(acc).map(([k, a]) => [k, { mean: a.reached ? a.sum / a.reached : null, reached: a.reached, switches: a.switches }]));
}

/** Controllers a start is timed from: a switch from one of them to a moving controller gets the start thresholds. */
export const STARTS_FROM: readonly string[] = ['stand', 'rest'];

export type ResponseThreshold = { below?: number; above?: number };

/**
 * The thresholds a switch from `from` to `to` is timed against, for any controllers (the page's
 * turners too): to stand, the stop thresholds (walk->stand); from stand or the rest pose to
 * anything else, the start thresholds (stand->walk); otherwise none.
 */
export function thresholdsFor(from: string, to: string): readonly ResponseThreshold[] {
  if (to === 'stand') return RESPONSE_THRESHOLDS['walk->stand'];
  if (STARTS_FROM.includes(from)) return RESPONSE_THRESHOLDS['stand->walk'];
  return [];
}

export interface SwitchRecord {
  /** Sim time (s) the switch took effect. */
  at: number;
  from: string;
  to: string;
  /** Per threshold: seconds from the switch to the first tick past it; null while not reached. */
  thresholds: { threshold: ResponseThreshold; label: string; after: number | null }[];
}

/** Response times measured online: switches and per-tick speeds as they happen, on sim time. */
export class ResponseMeter {
  readonly records: SwitchRecord[] = [];
  private current = 'rest';

  /** A switch took effect at sim time `at` (a switch to the running controller is none). */
  switched(at: number, to: string): void {
    if (to === this.current) return;
    const thresholds = thresholdsFor(this.current, to).map((threshold) => ({ threshold, label: thresholdLabel(threshold), after: null }));
    this.records.push({ at, from: this.current, to, thresholds });
    this.current = to;
  }

  /** One tick's speed at sim time t; samples from before the last switch are ignored. */
  sample(t: number, speed: number): void {
    const r = this.records[this.records.length - 1];
    if (!r || t < r.at) return;
    for (const th of r.thresholds) if (th.after === null && crossed(th.threshold, speed)) th.after = t - r.at;
  }

  reset(active = 'rest'): void {
    this.records.length = 0;
    this.current = active;
  }
}

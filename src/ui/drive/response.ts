/**
 * Response times after a controller switch, at the paper's thresholds (section
 * 3.3): switching to stand, the time until the speed falls below 1 and below
 * 0.1; switching from stand to a moving controller, the time until it rises
 * above 0.5 and above 1.5. Measured on simulation time, tick by tick.
 * A threshold not reached before the next switch stays "not reached".
 */
export interface Threshold {
  kind: 'below' | 'above';
  value: number;
  /** Seconds from the switch to the first tick past the threshold; null while not reached. */
  after: number | null;
}

export interface SwitchRecord {
  at: number;
  from: string;
  to: string;
  thresholds: Threshold[];
}

export const STOP_THRESHOLDS = [1, 0.1];
export const START_THRESHOLDS = [0.5, 1.5];

export function thresholdsFor(from: string, to: string): Threshold[] {
  if (to === 'stand') return STOP_THRESHOLDS.map((value) => ({ kind: 'below', value, after: null }));
  if (from === 'stand' || from === 'rest') return START_THRESHOLDS.map((value) => ({ kind: 'above', value, after: null }));
  return [];
}

export class ResponseMeter {
  readonly records: SwitchRecord[] = [];
  private current = 'rest';

  /** A switch took effect at sim time `at`. */
  switched(at: number, to: string): void {
    if (to === this.current) return;
    this.records.push({ at, from: this.current, to, thresholds: thresholdsFor(this.current, to) });
    this.current = to;
  }

  /** One tick's speed at sim time t (after the switch took effect). */
  sample(t: number, speed: number): void {
    const r = this.records[this.records.length - 1];
    if (!r || t < r.at) return;
    for (const th of r.thresholds) {
      if (th.after !== null) continue;
      if (th.kind === 'below' ? speed < th.value : speed > th.value) th.after = t - r.at;
    }
  }

  reset(active = 'rest'): void {
    this.records.length = 0;
    this.current = active;
  }
}

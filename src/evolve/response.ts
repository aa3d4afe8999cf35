/**
 * Response times after controller switches, at the paper's thresholds
 * (section 3.3): walk -> stand, the time until the speed first falls below 1
 * and below 0.1; stand -> walk, until it first rises above 0.5 and above 1.5.
 * A threshold never reached before the next switch counts as not reached.
 */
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

export const RESPONSE_THRESHOLDS: Record<string, { below?: number; above?: number }[]> = {
  'walk->stand': [{ below: 1 }, { below: 0.1 }],
  'stand->walk': [{ above: 0.5 }, { above: 1.5 }],
};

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
        const s = trace[k].speed;
        if ((th.below !== undefined && s < th.below) || (th.above !== undefined && s > th.above)) {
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

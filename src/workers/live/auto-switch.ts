/**
 * The paper's automatic experiment on the Drive tab: the named controllers in a loop, one every
 * `period` s of simulation time (not wall time, so the experiment is the same at any speed).
 */
export class AutoSwitch {
  private plan: { names: string[]; period: number; next: number; index: number } | null = null;

  get running(): boolean { return this.plan !== null; }

  /** Starts the loop at sim time `now` (the first switch is due at once); an empty list stops it. */
  start(names: string[], period: number, now: number): void {
    this.plan = names.length ? { names, period, next: now, index: 0 } : null;
  }

  stop(): void { this.plan = null; }

  /** The controller to switch to before the tick at sim time `time`, if one is due (at most one per tick). */
  due(time: number): string | null {
    const p = this.plan;
    if (!p || time < p.next) return null;
    const name = p.names[p.index % p.names.length];
    p.index++;
    p.next += p.period;
    return name;
  }
}

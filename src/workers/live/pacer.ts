/**
 * Real-time pacing of the live world. The worker wakes every WAKE_MS, runs the ticks that wall
 * time x speed asks for (bounded by a time slice, so Comlink commands are never starved), and
 * measures the stepping rate over each second of wall time for the HUD.
 */

/** Longest run of ticks in one wake (ms). */
const SLICE_MS = 12;
/** Time between wakes (ms). */
export const WAKE_MS = 4;
/** At most this many ticks are caught up after a stall, so a hidden tab does not fast-forward. */
const MAX_BACKLOG_TICKS = 30;

export class Pacer {
  /** x real time; Infinity: as fast as the worker can. */
  private speed = 1;
  private paused = false;
  /** Ticks owed to wall time, fractional. */
  private carry = 0;
  private last: number;
  private window: { start: number; ticks: number; rate: number };

  constructor(private readonly now: () => number = () => performance.now()) {
    this.last = now();
    this.window = { start: now(), ticks: 0, rate: 0 };
  }

  /** Measured control ticks per second of wall time, over the last whole second. */
  get rate(): number { return this.window.rate; }

  setSpeed(x: number): void {
    this.speed = x;
    this.carry = 0;
  }

  setPaused(p: boolean): void {
    this.paused = p;
    this.carry = 0;
  }

  /** Wall time owed starts now: a new world does not catch up on the time it took to build. */
  restartClock(): void { this.last = this.now(); }

  /** Counts one tick done (by a wake or by single-stepping) towards the measured rate. */
  counted(): void { this.window.ticks++; }

  /** One wake: the ticks due for a world at `controlHz` (none while paused or with no world: null). */
  wake(controlHz: number | null, tick: () => void): void {
    const now = this.now();
    if (controlHz !== null && !this.paused) {
      const end = now + SLICE_MS;
      if (Number.isFinite(this.speed)) {
        this.carry = Math.min(this.carry + ((now - this.last) / 1000) * controlHz * this.speed, MAX_BACKLOG_TICKS * Math.max(1, this.speed));
        while (this.carry >= 1 && this.now() < end) { tick(); this.carry -= 1; }
      } else {
        while (this.now() < end) tick();
      }
    }
    this.last = now;
    const w = this.window;
    if (now - w.start >= 1000) this.window = { start: now, ticks: 0, rate: (w.ticks * 1000) / (now - w.start) };
  }
}

/** Calls `wake` now and then every WAKE_MS, for the worker's life. */
export function wakeForever(wake: () => void): void {
  const loop = (): void => {
    wake();
    setTimeout(loop, WAKE_MS);
  };
  loop();
}

/**
 * Frames to the page, with back-pressure: every tick's samples (time, speed, forward velocity) and
 * every switch are kept until the next frame, and a frame leaves only when the page has taken the
 * previous one, so a slow page never builds a queue of stale frames yet misses no tick (the drive
 * plot and response times need each tick, not only the rendered ones). Pose and sample buffers
 * are transferred, not copied.
 */
import * as Comlink from 'comlink';
import type { LiveFrame } from './types.js';

/** What a frame shows of the world. */
export interface FrameSource {
  frame(): Float32Array;
  readonly time: number;
  readonly fell: boolean;
  readonly down: boolean;
  readonly falls: number;
  readonly touching: boolean;
  readonly active: string;
  readonly requested: string;
  readonly controlHz: number;
}

export class FrameOutbox {
  private listener: ((f: LiveFrame) => Promise<void>) | null = null;
  private inFlight = false;
  private readonly times: number[] = [];
  private readonly speeds: number[] = [];
  private readonly forward: number[] = [];
  private readonly switches: { time: number; to: string }[] = [];
  /** The run counter frames carry: it marks samples of a world before a restart as another run's. */
  epoch = 0;

  subscribe(listener: (f: LiveFrame) => Promise<void>): void { this.listener = listener; }

  /** One control tick's samples. */
  sample(time: number, speed: number, forward: number): void {
    this.times.push(time);
    this.speeds.push(speed);
    this.forward.push(forward);
  }

  switched(time: number, to: string): void { this.switches.push({ time, to }); }

  /** A new run: drop the old run's samples and mark the start with the controller now driving. */
  restart(time: number, active: string): void {
    this.times.length = this.speeds.length = this.forward.length = 0;
    this.switches.length = 0;
    this.switches.push({ time, to: active });
    this.epoch++;
  }

  /** Sends a frame of `s` with the samples so far, unless the page has not taken the last one yet. */
  post(s: FrameSource, ticksPerSecond: number): void {
    const listener = this.listener;
    if (!listener || this.inFlight) return;
    const frame: LiveFrame = {
      poses: s.frame(),
      times: Float32Array.from(this.times),
      speeds: Float32Array.from(this.speeds),
      forward: Float32Array.from(this.forward),
      switches: this.switches.splice(0),
      time: s.time,
      epoch: this.epoch,
      fell: s.fell,
      down: s.down,
      falls: s.falls,
      touching: s.touching,
      active: s.active,
      requested: s.requested,
      ticksPerSecond,
      controlHz: s.controlHz,
    };
    this.times.length = 0;
    this.speeds.length = 0;
    this.forward.length = 0;
    this.inFlight = true;
    const buffers = [frame.poses.buffer, frame.times.buffer, frame.speeds.buffer, frame.forward.buffer] as ArrayBuffer[];
    listener(Comlink.transfer(frame, buffers)).finally(() => { this.inFlight = false; });
  }
}

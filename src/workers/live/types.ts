/**
 * What the live simulation worker (../live-worker.ts) and the page exchange: frames out, status
 * back from every command, controllers in. Plain data (structured-cloned or transferred).
 */
import type { GenomeFile } from '../../evolve/files/genome-file.js';

export interface LiveFrame {
  poses: Float32Array;
  /** Per control tick since the previous frame: sim time (s), sternum speed and forward velocity (m/s). */
  times: Float32Array;
  speeds: Float32Array;
  forward: Float32Array;
  /** Controller switches that took effect since the previous frame. */
  switches: { time: number; to: string }[];
  time: number;
  /** Increments whenever the world restarts (reset, new controllers): earlier samples belong to another run. */
  epoch: number;
  /** The world has fallen at some time in this run (SpiderWorld.fell: it latches). */
  fell: boolean;
  /** Down now: the fall condition holds at this tick (false once the spider is up again). */
  down: boolean;
  /** Falls in this run, counted as `arachne drive` counts them (again after 1 s clear). */
  falls: number;
  /**
   * A vital part touches the ground in a world whose fall rule is 'never' (the paper's walker is
   * scored that way): the HUD says "touching", not "fallen".
   */
  touching: boolean;
  /** The controller running now (during a bridged switch: the bridge's via). */
  active: string;
  /** The controller the last key asked for: `active`, or where a bridged switch is going. */
  requested: string;
  /** Measured stepping rate over the last second of wall time (control ticks per second). */
  ticksPerSecond: number;
  /** The world's control rate (ticks per simulated second): ticksPerSecond / controlHz is the speed-up over real time. */
  controlHz: number;
}

export interface LiveStatus {
  controllers: string[];
  active: string;
  /** The controller the last key asked for (differs from `active` while a bridged switch runs its via). */
  requested: string;
  task: string | null;
  auto: boolean;
  /** The world's run counter; frames of an older epoch belong to the world before a reset or reload. */
  epoch: number;
}

/** A named controller for the live world: a genome file, validated again here (worker boundary). */
export interface LiveController {
  name: string;
  file: GenomeFile;
}

/**
 * One episode: preparation, then `seconds` of control at 60 Hz. Each tick the
 * 56 inputs are built from the world (sensors.observe), the phenome maps them
 * to 56 outputs, outputs 16..55 drive the 40 joints, physics steps, and the
 * task tracker watches the sternum. A fall ends the episode (unless the
 * caller asks to keep going, as the switching experiment does).
 */
import { GRID_SIZE, JOINT_SLOT, eulerAngles, observe, type Oscillator } from '../sim/sensors.js';
import { POSE_FLOATS, type SpiderWorld } from '../sim/world.js';
import { createTracker, type TaskName, type TickView } from './tasks.js';
import type { Fitness } from './fitness.js';

/** A controller as a black box (SharpNEAT's phenome): 56 inputs in, 56 outputs out. */
export interface Phenome {
  /** One control tick: reads inputs[0..55], writes outputs[0..55]. */
  tick(inputs: Float64Array, outputs: Float64Array): void;
}

export interface ControllerIO {
  oscillator: Oscillator;
}

export interface EpisodeOptions {
  task: TaskName;
  seconds: number;
  seed: number;
  io: ControllerIO;
  /** Keep stepping after a fall (the tracker stops counting at the fall either way). */
  continueAfterFall?: boolean;
  /** Called after every control tick (for recording traces). */
  onTick?: (world: SpiderWorld, outputs: Float64Array) => void;
}

export interface EpisodeResult {
  fitness: Fitness;
  fell: boolean;
  /** Seconds into the control phase at which it fell, or null. */
  fellAt: number | null;
  /** Sternum displacement along the forward axis (z) over the control phase. */
  distance: number;
  /** Physics produced a non-finite state: the episode is void (fitness 0). */
  nan: boolean;
  ticks: number;
  hash: string;
}

/** Re-usable per-episode buffers and the sternum view, so the tick loop allocates nothing. */
export class EpisodeRunner {
  private readonly inputs = new Float64Array(GRID_SIZE);
  private readonly outputs = new Float64Array(GRID_SIZE);
  private readonly actions = new Float64Array(40);
  private readonly euler = new Float64Array(3);

  run(world: SpiderWorld, phenome: Phenome, opts: EpisodeOptions): EpisodeResult {
    world.reset(opts.seed);
    world.prepare();
    const hz = world.params.controlHz;
    const tracker = createTracker(opts.task, hz);
    const total = Math.round(opts.seconds * hz);
    const s = world.model.sternum * POSE_FLOATS;
    const view: TickView = { x: 0, y: 0, z: 0, vx: 0, vy: 0, vz: 0, heading: 0, upright: 1 };
    const z0 = world.poses[s + 2];
    this.outputs.fill(0);
    let aliveTicks = 0;
    let zAtStop = z0;
    for (let t = 0; t < total; t++) {
      observe(world, this.inputs, { oscillator: opts.io.oscillator, previousOutputs: this.outputs });
      phenome.tick(this.inputs, this.outputs);
      for (let j = 0; j < 40; j++) {
        const o = this.outputs[JOINT_SLOT + j];
        // A phenome that emits NaN gets a neutral command instead of poisoning Bullet.
        this.actions[j] = Number.isFinite(o) ? o : 0;
      }
      world.step(this.actions);
      if (world.nan) break;
      opts.onTick?.(world, this.outputs);
      if (world.fell && aliveTicks === t) {
        // The tracker saw up to the fall; the episode stops unless asked to go on.
        if (!opts.continueAfterFall) break;
        continue;
      }
      if (world.fell) continue;
      aliveTicks = t + 1;
      this.fillView(world, view, s);
      zAtStop = view.z;
      tracker.tick(view);
    }
    const alive = aliveTicks / hz;
    const fitness = world.nan ? tracker.finish(0, opts.seconds) : tracker.finish(alive, opts.seconds);
    return {
      fitness: world.nan ? { value: 0, terms: { ...fitness.terms, nan: 1 } } : fitness,
      fell: world.fell,
      fellAt: world.fell ? world.fellAtTick / hz : null,
      distance: zAtStop - z0,
      nan: world.nan,
      ticks: world.controlTicks,
      hash: world.nan ? 'nan' : world.hash(),
    };
  }

  private fillView(world: SpiderWorld, v: TickView, s: number): void {
    const p = world.poses;
    const vel = world.velocities;
    const b = world.model.sternum * 6;
    v.x = p[s]; v.y = p[s + 1]; v.z = p[s + 2];
    v.vx = vel[b]; v.vy = vel[b + 1]; v.vz = vel[b + 2];
    const qx = p[s + 3], qy = p[s + 4], qz = p[s + 5], qw = p[s + 6];
    eulerAngles(qx, qy, qz, qw, this.euler);
    v.heading = this.euler[2];
    // World y of the sternum's local z axis (the model's "up"): R[1][2] = 2(yz - wx).
    v.upright = 2 * (qy * qz - qw * qx);
  }
}

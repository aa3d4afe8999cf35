/**
 * SpiderDriver: one spider, several controllers, switched live, as in the
 * paper's control-strategy experiment (Controller.cpp): on a switch nothing is
 * reset; the previous outputs (and so the walker's feedback slots) and the
 * oscillator clock carry on, and a fall never stops the run.
 */
import { GRID_SIZE, JOINT_SLOT, observe, type Oscillator } from '../sim/sensors.js';
import { POSE_FLOATS, type SpiderWorld } from '../sim/world.js';
import type { Phenome } from './episode.js';

export interface DriverController {
  phenome: Phenome;
  oscillator: Oscillator;
}

/** Ticks over which speed is measured from sternum positions (1/6 s at 60 Hz). */
export const SPEED_WINDOW_TICKS = 10;

export class SpiderDriver {
  private active: string | null = null;
  private readonly inputs = new Float64Array(GRID_SIZE);
  private readonly outputs = new Float64Array(GRID_SIZE);
  private readonly actions = new Float64Array(40);
  /** Ring of recent sternum (x, z) positions, for a windowed horizontal speed. */
  private readonly ring = new Float64Array(2 * (SPEED_WINDOW_TICKS + 1));
  private ringCount = 0;
  private ringHead = 0;

  constructor(readonly world: SpiderWorld, private readonly controllers: ReadonlyMap<string, DriverController>) {
    if (controllers.size === 0) throw new Error('SpiderDriver needs at least one controller');
  }

  get names(): string[] { return [...this.controllers.keys()]; }
  get current(): string | null { return this.active; }

  /** Fresh episode; the preparation runs through tick() so a viewer sees it. */
  reset(seed = 0): void {
    this.world.reset(seed);
    this.outputs.fill(0);
    this.ringCount = 0;
    this.ringHead = 0;
  }

  use(name: string): void {
    if (!this.controllers.has(name)) throw new Error(`no controller named ${name} (have ${this.names.join(', ')})`);
    this.active = name;
  }

  /** One control tick (a preparation tick while the world is still preparing). */
  tick(): void {
    const w = this.world;
    if (!w.inControl || this.active === null) {
      if (!w.inControl) w.step(null);
      else this.holdStill();
    } else {
      const c = this.controllers.get(this.active)!;
      observe(w, this.inputs, { oscillator: c.oscillator, previousOutputs: this.outputs });
      c.phenome.tick(this.inputs, this.outputs);
      for (let j = 0; j < 40; j++) {
        const o = this.outputs[JOINT_SLOT + j];
        this.actions[j] = Number.isFinite(o) ? o : 0;
      }
      w.step(this.actions);
    }
    this.record();
  }

  /** Horizontal sternum speed (units/s) over the last SPEED_WINDOW_TICKS ticks. */
  speed(): number {
    if (this.ringCount < 2) return 0;
    const n = Math.min(this.ringCount, SPEED_WINDOW_TICKS + 1);
    const len = this.ring.length / 2;
    const newest = (this.ringHead - 1 + len) % len;
    const oldest = (this.ringHead - n + len) % len;
    const dx = this.ring[2 * newest] - this.ring[2 * oldest];
    const dz = this.ring[2 * newest + 1] - this.ring[2 * oldest + 1];
    return (Math.hypot(dx, dz) * this.world.params.controlHz) / (n - 1);
  }

  /** Sternum position (x, y, z). */
  sternum(): [number, number, number] {
    const p = this.world.poses;
    const s = this.world.model.sternum * POSE_FLOATS;
    return [p[s], p[s + 1], p[s + 2]];
  }

  private holdStill(): void {
    const m = this.world.model;
    for (let j = 0; j < 40; j++) this.actions[j] = (m.restRad[m.actuated[j]] - m.jointMid[j]) / m.jointHalf[j];
    this.world.step(this.actions);
  }

  private record(): void {
    const [x, , z] = this.sternum();
    const len = this.ring.length / 2;
    this.ring[2 * this.ringHead] = x;
    this.ring[2 * this.ringHead + 1] = z;
    this.ringHead = (this.ringHead + 1) % len;
    this.ringCount++;
  }
}

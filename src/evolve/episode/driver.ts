/**
 * SpiderDriver: one spider, several controllers, switched live, as in the
 * paper's control-strategy experiment (Controller.cpp): on a switch nothing is
 * reset; the previous outputs (and so the walker's feedback slots) and the
 * oscillator clock carry on (ControlLoop), and a fall never stops the run.
 */
import type { Oscillator } from '../../sim/sensors.js';
import { POSE_FLOATS, type SpiderWorld } from '../../sim/world.js';
import { ControlLoop, type Phenome } from './control-loop.js';
import { SpeedMeter } from './response-times.js';

export { SPEED_WINDOW_TICKS } from './response-times.js';

export interface DriverController {
  phenome: Phenome;
  oscillator: Oscillator;
  /** Steering (rad/s, + left): the heading frame turns this fast while it runs (ControlLoop). */
  steer?: number;
  /** A held lead (rad, + left): the heading input held at -lead while it runs (ControlLoop). */
  lead?: number;
}

export class SpiderDriver {
  private active: string | null = null;
  private readonly loop = new ControlLoop();
  private readonly meter = new SpeedMeter();

  constructor(readonly world: SpiderWorld, private readonly controllers: ReadonlyMap<string, DriverController>) {
    if (controllers.size === 0) throw new Error('SpiderDriver needs at least one controller');
  }

  get names(): string[] { return [...this.controllers.keys()]; }
  get current(): string | null { return this.active; }

  /** Fresh episode; the preparation runs through tick() so a viewer sees it. */
  reset(seed = 0): void {
    this.world.reset(seed);
    this.loop.reset();
    this.meter.reset();
  }

  use(name: string): void {
    if (!this.controllers.has(name)) throw new Error(`no controller named ${name} (have ${this.names.join(', ')})`);
    this.active = name;
  }

  /** Sets the loop's clock to `phase` cycles of the running controller's clock at the next tick (ControlLoop.alignClock). */
  alignClock(phase: number): void {
    if (this.active === null) return;
    this.loop.alignClock(this.world, this.controllers.get(this.active)!.oscillator, phase);
  }

  /** One control tick (a preparation tick while the world is still preparing). */
  tick(): void {
    const w = this.world;
    if (!w.inControl) w.step(null);
    else if (this.active === null) this.loop.holdStill(w);
    else {
      const c = this.controllers.get(this.active)!;
      this.loop.tick(w, c.phenome, c.oscillator, null, c.steer ?? 0, c.lead ?? 0);
    }
    const [x, , z] = this.sternum();
    this.meter.push(x, z);
  }

  /** Horizontal sternum speed (units/s) over the last SPEED_WINDOW_TICKS ticks. */
  speed(): number {
    return this.meter.speed(this.world.params.controlHz);
  }

  /** Sternum position (x, y, z). */
  sternum(): [number, number, number] {
    const p = this.world.poses;
    const s = this.world.model.sternum * POSE_FLOATS;
    return [p[s], p[s + 1], p[s + 2]];
  }
}

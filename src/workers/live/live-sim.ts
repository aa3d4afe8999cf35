/**
 * The live world and its named controllers, driven as `arachne drive` drives them (DriveSession):
 * switching keeps the previous tick's 56 outputs and the oscillator clock (as the paper's
 * switching experiment did); a fall does not stop the world.
 */
import type { AmmoModule } from '../../sim/ammo-types.js';
import { SpiderWorld, VELOCITY_FLOATS } from '../../sim/world.js';
import type { DriverController } from '../../evolve/episode/driver.js';
import { DriveSession, REST, driveControllers, drivePhysics, withRestSlots } from '../../evolve/drive/drive-session.js';
import { validateGenomeFile } from '../../evolve/files/genome-file.js';
import { FALL_CLEAR_SECONDS } from '../../evolve/drive/drive-metrics.js';
import type { Transition } from '../../evolve/drive/transitions.js';
import { steeredName, sharesTurner, type Steering } from '../../evolve/drive/steering.js';
import type { LiveController } from './types.js';

export class LiveSim {
  private world: SpiderWorld;
  private session!: DriveSession;
  private tasks = new Map<string, string>();
  private transitions: readonly Transition[] = [];
  private steering: readonly Steering[] = [];
  // Falls as `arachne drive` counts them: the world's own, then each return of its condition after
  // FALL_CLEAR_SECONDS clear (a spider that gets up and falls again has fallen twice).
  private fallCount = 0;
  private clearTicks = 0;
  private downNow = false;
  /** FALL_CLEAR_SECONDS in ticks of the current world (set with it, not per tick). */
  private clearNeeded = 0;

  constructor(private readonly ammo: AmmoModule, public seed: number) {
    this.world = new SpiderWorld(ammo, {});
    this.install(new Map());
  }

  get controlHz(): number { return this.world.params.controlHz; }
  get time(): number { return this.world.time; }
  get fell(): boolean { return this.world.fell; }
  /** Down at this tick (after a fall: the fall condition holds now); false while it is up again. */
  get down(): boolean { return this.downNow; }
  /** Falls since the world started, counted as drive-metrics.ts counts them. */
  get falls(): number { return this.fallCount; }
  get touching(): boolean { return this.world.params.fallRule === 'never' && this.world.vitalContact; }
  /** The physics produced a non-finite state; the run is void and must restart. */
  get nan(): boolean { return this.world.nan; }
  get active(): string { return this.session.active; }
  /** The controller the last key asked for (differs from `active` while a bridged switch runs its via). */
  get requested(): string { return this.session.requested; }
  get task(): string | null { return this.tasks.get(this.session.running) ?? null; }
  get controllerNames(): string[] { return this.session.names; }
  /** Horizontal sternum speed, windowed (the driver's measure, as `arachne switch` reports it). */
  get speed(): number { return this.session.speed(); }
  /** Sternum velocity along the world forward axis (+z, m/s). */
  get forwardVelocity(): number { return this.world.velocities[this.world.model.sternum * VELOCITY_FLOATS + 2]; }

  reset(seed: number): void {
    this.seed = seed;
    this.session.reset(seed);
    this.resetFalls();
  }

  /** Builds every controller before replacing any: a bad file leaves the running ones as they were. */
  load(list: LiveController[], first?: string, defaultPhysics = false, transitions: readonly Transition[] = [], steering: readonly Steering[] = [],
    rest: readonly string[] = []): void {
    const checked = list.map((c) => ({ name: c.name, file: validateGenomeFile(c.file) }));
    const files = driveControllers(checked);
    const wanted = drivePhysics(checked, defaultPhysics ? 'training' : 'file');
    if (JSON.stringify(wanted) !== JSON.stringify(this.world.params)) {
      this.world.dispose();
      this.world = new SpiderWorld(this.ammo, wanted);
    }
    const next = withRestSlots(files, rest, this.world.model);
    this.tasks = new Map([...checked.map((c): [string, string] => [c.name, c.file.task]), ...rest.map((slot): [string, string] => [slot, 'rest pose'])]);
    // A steered turn runs its controller's genome: the task shown is that one's.
    for (const s of steering) if (this.tasks.has(s.controller)) this.tasks.set(sharesTurner(s) ? steeredName(s.slot) : s.slot, this.tasks.get(s.controller)!);
    this.transitions = transitions;
    this.steering = steering;
    this.install(next, first && (this.tasks.has(first) || first === REST) ? first : next.keys().next().value ?? REST);
  }

  use(name: string): boolean { return this.session.use(name); }
  tick(): void {
    const wasFell = this.world.fell;
    this.session.tick();
    this.downNow = (this.world.fell && !wasFell) || (this.world.fell && this.session.downNow());
    if (this.downNow) {
      if (this.clearTicks >= this.clearNeeded) this.fallCount++;
      this.clearTicks = 0;
    } else this.clearTicks++;
  }
  frame(): Float32Array { return this.world.frame(); }
  dispose(): void { this.world.dispose(); }

  private install(controllers: Map<string, DriverController>, first = REST): void {
    this.session = new DriveSession(this.world, controllers, this.transitions, this.steering);
    this.session.reset(this.seed, first);
    this.resetFalls();
  }

  private resetFalls(): void {
    this.clearNeeded = Math.round(FALL_CLEAR_SECONDS * this.controlHz);
    this.fallCount = 0;
    this.clearTicks = Number.MAX_SAFE_INTEGER;
    this.downNow = false;
  }
}

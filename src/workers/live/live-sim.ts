/**
 * The live world and its named controllers, driven as `arachne drive` drives them (DriveSession):
 * switching keeps the previous tick's 56 outputs and the oscillator clock (as the paper's
 * switching experiment did); a fall does not stop the world.
 */
import type { AmmoModule } from '../../sim/ammo-types.js';
import { SpiderWorld, VELOCITY_FLOATS } from '../../sim/world.js';
import type { DriverController } from '../../evolve/driver.js';
import { DriveSession, REST, driveControllers, drivePhysics } from '../../evolve/drive-session.js';
import { validateGenomeFile } from '../../evolve/genome-file.js';
import type { LiveController } from './types.js';

export class LiveSim {
  private world: SpiderWorld;
  private session!: DriveSession;
  private tasks = new Map<string, string>();

  constructor(private readonly ammo: AmmoModule, public seed: number) {
    this.world = new SpiderWorld(ammo, {});
    this.install(new Map());
  }

  get controlHz(): number { return this.world.params.controlHz; }
  get time(): number { return this.world.time; }
  get fell(): boolean { return this.world.fell; }
  get touching(): boolean { return this.world.params.fallRule === 'never' && this.world.vitalContact; }
  /** The physics produced a non-finite state; the run is void and must restart. */
  get nan(): boolean { return this.world.nan; }
  get active(): string { return this.session.active; }
  get task(): string | null { return this.tasks.get(this.active) ?? null; }
  get controllerNames(): string[] { return this.session.names; }
  /** Horizontal sternum speed, windowed (the driver's measure, as `arachne switch` reports it). */
  get speed(): number { return this.session.speed(); }
  /** Sternum velocity along the world forward axis (+z, m/s). */
  get forwardVelocity(): number { return this.world.velocities[this.world.model.sternum * VELOCITY_FLOATS + 2]; }

  reset(seed: number): void {
    this.seed = seed;
    this.session.reset(seed);
  }

  /** Builds every controller before replacing any: a bad file leaves the running ones as they were. */
  load(list: LiveController[], first?: string, defaultPhysics = false): void {
    const checked = list.map((c) => ({ name: c.name, file: validateGenomeFile(c.file) }));
    const next = driveControllers(checked);
    const wanted = drivePhysics(checked, defaultPhysics ? 'training' : 'file');
    if (JSON.stringify(wanted) !== JSON.stringify(this.world.params)) {
      this.world.dispose();
      this.world = new SpiderWorld(this.ammo, wanted);
    }
    this.tasks = new Map(checked.map((c) => [c.name, c.file.task]));
    this.install(next, first && (next.has(first) || first === REST) ? first : next.keys().next().value ?? REST);
  }

  use(name: string): boolean { return this.session.use(name); }
  tick(): void { this.session.tick(); }
  frame(): Float32Array { return this.world.frame(); }
  dispose(): void { this.world.dispose(); }

  private install(controllers: Map<string, DriverController>, first = REST): void {
    this.session = new DriveSession(this.world, controllers);
    this.session.reset(this.seed, first);
  }
}

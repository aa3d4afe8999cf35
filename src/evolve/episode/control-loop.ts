/**
 * The one control tick every runner shares (EpisodeRunner, SpiderDriver): the
 * 56 inputs are built from the world (sensors.observe) with the previous
 * tick's outputs, the phenome maps them to 56 outputs, outputs 16..55 drive
 * the 40 (ACTUATED_JOINTS) joints, physics steps.
 *
 * The outputs persist between ticks and across a change of phenome: that is
 * the paper's switch (Controller.cpp), where nothing is reset, so the walker's
 * feedback slots and the oscillator clock (the world's control ticks) carry on.
 * The one thing a new controller gets afresh is input rule 2's heading frame
 * (sensors.ts): its heading input starts at 0 when it takes over, so "forward"
 * is wherever the spider faces when a person presses W.
 *
 * Steering (drive/steering.ts): a tick with `steer` (rad/s, + turns left) rotates that frame by
 * steer / controlHz before the sensors read it, so a controller that holds its heading (a walker)
 * follows a commanded heading that turns. Whenever the steering changes (a turn starts, ends or
 * changes direction) the frame starts afresh where the spider faces: it walks straight on after
 * a turn instead of turning back, and A then D turns right at once instead of first unwinding
 * the left turn's lead.
 *
 * A held lead (`lead`, rad, + left; drive/steering.ts, walk_steer rules 5) instead sets the heading
 * input itself to -lead each tick, beyond the +-HEADING_RANGE a real error shows: a distinct "turn"
 * command. A change of lead, like one of steering, starts the frame afresh.
 *
 * The clock can be set (alignClock): from the next tick on, the clock inputs read the control time
 * plus a shift that puts the clock at a chosen phase then, and the shift carries on across switches
 * like the clock itself. A set's bridge may ask for it (drive/transitions.ts `phase`): the walker's
 * start from a stand depends on where its rhythm is when it takes over (session 21). Nothing else
 * sets it, so training and every recorded trajectory read the plain control time.
 *
 * A controller marked with a rest offset (hyperneat/rest-offset.ts) commands offsets from the rest
 * pose: its joint outputs o become rest + restOffset x o, clamped, before any soft start or kick.
 *
 * A controller with a soft start (hyperneat/soft-start.ts) has its commands blended in when it
 * takes over: from the commands in force then (the rest pose after a reset or `holdStill`, else the
 * last tick's) to its own, linearly over its softStart seconds.
 */
import { GRID_SIZE, JOINT_SLOT, clockOmega, controlTime, observe, type HeadingFrame, type Oscillator } from '../../sim/sensors.js';
import type { SpiderWorld } from '../../sim/world.js';
import type { Phenome } from '../hyperneat/phenome.js';
import { ACTUATED_JOINTS } from '../../sim/model.js';
import { restPoseActions } from '../../sim/rest-pose.js';

export type { Phenome } from '../hyperneat/phenome.js';

export class ControlLoop {
  // Re-usable buffers: a tick allocates nothing.
  private readonly inputs = new Float64Array(GRID_SIZE);
  /** The last tick's 56 outputs (zeros after reset). */
  readonly outputs = new Float64Array(GRID_SIZE);
  /** The last tick's 40 joint commands, as sent to the world (after the soft start and any kick). */
  readonly actions = new Float64Array(ACTUATED_JOINTS);
  /** The rest pose's commands, per model (restPoseActions, computed once). */
  private rest: { model: SpiderWorld['model']; actions: Float64Array } | null = null;
  private readonly headingFrame: HeadingFrame = { ref: 0, set: false };
  private lastPhenome: Phenome | null = null;
  private lastSteer = 0;
  private lastLead = 0;
  /** The soft start in progress: the commands it blends from, and its tick / length in ticks. */
  private readonly blendFrom = new Float64Array(ACTUATED_JOINTS);
  private blendTick = 0;
  private blendTicks = 0;
  /** Seconds added to the control time the clock inputs read (alignClock); 0 until then. */
  private clockShift = 0;

  /** A fresh episode: no previous outputs, the plain clock. */
  reset(): void {
    this.outputs.fill(0);
    this.clockShift = 0;
    this.headingFrame.set = false;
    this.lastPhenome = null;
    this.lastSteer = 0;
    this.lastLead = 0;
    this.blendTicks = 0;
  }

  /** One control tick of `phenome` on `world` (which must be past its preparation). */
  tick(world: SpiderWorld, phenome: Phenome, oscillator: Oscillator, kick: Float64Array | null = null, steer = 0, lead = 0): void {
    // No last phenome: a reset or holdStill came before, so the rest pose is the command in force.
    if (phenome !== this.lastPhenome) { this.headingFrame.set = false; this.startBlend(world, phenome, this.lastPhenome === null); this.lastPhenome = phenome; }
    if (steer !== this.lastSteer) { this.headingFrame.set = false; this.lastSteer = steer; }
    if (lead !== this.lastLead) { this.headingFrame.set = false; this.lastLead = lead; }
    if (steer !== 0 && this.headingFrame.set) this.headingFrame.ref += steer / world.params.controlHz;
    observe(world, this.inputs, { oscillator, previousOutputs: this.outputs, headingFrame: this.headingFrame, clockShift: this.clockShift });
    if (lead !== 0) this.inputs[2] = -lead;
    phenome.tick(this.inputs, this.outputs);
    for (let j = 0; j < ACTUATED_JOINTS; j++) {
      const o = this.outputs[JOINT_SLOT + j];
      // A phenome that emits NaN gets a neutral command instead of poisoning Bullet.
      this.actions[j] = Number.isFinite(o) ? o : 0;
    }
    if (phenome.restOffset) this.offsetFromRest(world, phenome.restOffset);
    if (this.blendTick < this.blendTicks) {
      const a = ++this.blendTick / this.blendTicks;
      for (let j = 0; j < ACTUATED_JOINTS; j++) this.actions[j] = this.blendFrom[j] + (this.actions[j] - this.blendFrom[j]) * a;
    }
    // A disturbance (episode.ts): offsets on the joint targets for a few ticks, as a shove would jolt them.
    if (kick) for (let j = 0; j < ACTUATED_JOINTS; j++) this.actions[j] += kick[j];
    world.step(this.actions);
  }

  /**
   * Sets the clock so that the next tick's clock inputs are at `phase` cycles (0 <= phase < 1:
   * sin and cos of 2 pi phase) of `oscillator`'s clock; a scheme without one is left as it is.
   */
  alignClock(world: SpiderWorld, oscillator: Oscillator, phase: number): void {
    const w = clockOmega(oscillator);
    if (w === null) return;
    const period = (2 * Math.PI) / w;
    // The next tick's observe reads controlTime(world) as it is now (the world steps after it).
    const shift = (phase * period - controlTime(world)) % period;
    this.clockShift = shift < 0 ? shift + period : shift;
  }

  /** One tick with every actuated joint commanded to its rest angle (no controller selected). */
  holdStill(world: SpiderWorld): void {
    this.lastPhenome = null;
    this.lastSteer = 0;
    this.lastLead = 0;
    this.blendTicks = 0;
    this.actions.set(this.restActions(world));
    world.step(this.actions);
  }

  /** Reads the commands as offsets from the rest pose, scaled by `s` (hyperneat/rest-offset.ts). */
  private offsetFromRest(world: SpiderWorld, s: number): void {
    const rest = this.restActions(world);
    for (let j = 0; j < ACTUATED_JOINTS; j++) {
      const a = rest[j] + s * this.actions[j];
      this.actions[j] = a > 1 ? 1 : a < -1 ? -1 : a;
    }
  }

  private restActions(world: SpiderWorld): Float64Array {
    if (this.rest?.model !== world.model) this.rest = { model: world.model, actions: restPoseActions(world.model) };
    return this.rest.actions;
  }

  /** A controller takes over: its soft start, if it has one, blends from the commands in force. */
  private startBlend(world: SpiderWorld, phenome: Phenome, fromRest: boolean): void {
    const s = phenome.softStart ?? 0;
    this.blendTick = 0;
    this.blendTicks = s > 0 ? Math.max(1, Math.round(s * world.params.controlHz)) : 0;
    if (this.blendTicks) this.blendFrom.set(fromRest ? this.restActions(world) : this.actions);
  }
}

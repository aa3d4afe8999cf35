/**
 * Which library genome drives each of the live world's controllers (walk, stand,
 * turn_left, turn_right). Assigning sends every slot's file to the live worker
 * at once; if the worker refuses one, the previous assignment stays in force.
 */
import type { GenomeLibrary } from './library/store.js';
import type { LiveClient } from './live-client.js';
import { baseTask, isTaskName, type BaseTask } from '../evolve/episode/tasks.js';
import type { Transition } from '../evolve/drive/transitions.js';
import { sharesTurner, type Steering } from '../evolve/drive/steering.js';

export const SLOTS = ['walk', 'stand', 'turn_left', 'turn_right'] as const satisfies readonly BaseTask[];
export type Slot = BaseTask;

/** The slot a task's controller can drive: the tandem tasks train a stander (walker) for the stand (walk) slot. */
export function slotForTask(task: string): Slot | null {
  return isTaskName(task) ? baseTask(task) : null;
}

export class ControllerSlots {
  private assigned = new Map<Slot, string>();
  private readonly listeners = new Set<() => void>();
  /**
   * Run in Arachne's training physics (the defaults plus TRAINING_SIM_PARAMS: gain 16, joint velocity
   * clamp, tipping is a fall) instead of the parameters recorded in the first genome file. On by
   * default: every controller trained here records exactly that physics, and the imported 2016
   * champions fall within 0.5 s under their own recorded parameters (motor gain 1) in this Bullet
   * build anyway; one spider runs all four slots, so it needs one physics.
   */
  defaultPhysics = true;
  /** The loaded set's bridged switches (transitions.ts), kept when a slot's genome changes. */
  transitions: Transition[] = [];
  /** Apply `transitions` (the Playback folder's "bridge switches"); off: every switch is direct. */
  bridges = true;
  /**
   * The loaded set's steered turns (steering.ts), kept when a slot's genome changes. One is in
   * force while its slot has no genome of its own and its controller (the walker) has one: a turner
   * assigned to the slot takes the key over, and clearing it gives the key back to the steering.
   * A set's "walking" entry (steering only while walking) shares its key with the slot's turner.
   */
  steering: Steering[] = [];
  /**
   * The loaded set's slots whose key holds the built-in rest pose (a set's `"stand": "rest"`,
   * controller-set.ts), in force while the slot has no genome of its own, like steering.
   */
  restSlots: Slot[] = [];

  constructor(private readonly library: GenomeLibrary, private readonly live: LiveClient) {}

  get(slot: Slot): string | undefined { return this.assigned.get(slot); }
  get loaded(): Slot[] { return SLOTS.filter((s) => this.assigned.has(s) || this.steered.includes(s) || this.holdsRest(s)); }
  /** Whether the slot's key holds the rest pose now (a rest slot with no genome assigned). */
  holdsRest(slot: Slot): boolean { return this.restFor(this.assigned).includes(slot); }
  /** The slots whose key steers the walker now. */
  get steered(): Slot[] { return this.steeringFor(this.assigned).map((s) => s.slot); }
  onChange(fn: () => void): void { this.listeners.add(fn); }

  /** Assigns entries to slots (null clears one) and reloads the live world; throws, changing nothing, on failure. */
  async assign(changes: Partial<Record<Slot, string | null>>, first?: string): Promise<void> {
    const next = new Map(this.assigned);
    for (const [slot, id] of Object.entries(changes) as [Slot, string | null][]) {
      if (id) next.set(slot, id);
      else next.delete(slot);
    }
    const specs = [];
    for (const slot of SLOTS) {
      const id = next.get(slot);
      if (id) specs.push({ name: slot, file: await this.library.file(id) });
    }
    const rest = this.restFor(next);
    const start = first ?? (next.has('stand') || rest.includes('stand') ? 'stand' : specs[0]?.name);
    await this.live.refresh(this.live.api.load(specs, start, this.defaultPhysics, this.bridges ? this.transitions : [], this.steeringFor(next), rest));
    this.assigned = next;
    for (const fn of this.listeners) fn();
  }

  private restFor(assigned: ReadonlyMap<Slot, string>): Slot[] {
    return this.restSlots.filter((s) => !assigned.has(s));
  }

  /** A "walking" entry keeps its slot's turner for turns from a stand; with the slot cleared it steers always. */
  private steeringFor(assigned: ReadonlyMap<Slot, string>): Steering[] {
    return this.steering.filter((s) => assigned.has(s.controller) && (sharesTurner(s) || !assigned.has(s.slot)))
      .map((s) => (sharesTurner(s) && !assigned.has(s.slot) ? { ...s, when: 'always' as const } : s));
  }

  /** Reloads the current assignment (e.g. after switching the physics source). */
  reload(): Promise<void> {
    return this.assign({});
  }
}

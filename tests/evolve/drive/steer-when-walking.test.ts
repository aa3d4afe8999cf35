/**
 * Steering that shares a slot with a turner (steering.ts `when`, controller set version 5):
 * "walking" steers the walker when the walker runs or a bridge is on its way to it, and runs the
 * slot's turner otherwise; "moving" runs the turner only from a stand or the rest pose; a steered
 * walker switches with the walker's bridges. In real Bullet, with
 * controllers that mark which of them ran each tick (their own joint-target value), so what ran
 * is read back from the commands, not from the session's own bookkeeping.
 */
import { describe, expect, it } from 'vitest';
import { parseControllerSet } from '../../../src/evolve/drive/controller-set.js';
import { DriveSession } from '../../../src/evolve/drive/drive-session.js';
import { steeredName, steeringText, validateSteering, type Steering } from '../../../src/evolve/drive/steering.js';
import type { DriverController } from '../../../src/evolve/episode/driver.js';
import { JOINT_SLOT } from '../../../src/sim/sensors.js';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../../../src/sim/world.js';

const when = (slot: 'turn_left' | 'turn_right'): Steering => ({ slot, controller: 'walk', rate: 1, when: 'walking' });

/** A controller whose joint commands are all `mark`; it records the heading input of each tick it runs. */
function marked(mark: number, seen: { mark: number; heading: number }[]): DriverController {
  return { phenome: { tick: (inputs, outputs) => { outputs.fill(mark, JOINT_SLOT, JOINT_SLOT + 40); seen.push({ mark, heading: inputs[2] }); } }, oscillator: 'rhythm' };
}

async function withSession(run: (s: DriveSession, seen: { mark: number; heading: number }[], hz: number) => void, how: Steering['when'] = 'walking'): Promise<void> {
  const world = new SpiderWorld(await loadAmmoNode());
  try {
    const seen: { mark: number; heading: number }[] = [];
    const controllers = new Map([['walk', marked(0.1, seen)], ['stand', marked(0.2, seen)], ['turn_left', marked(0.3, seen)], ['turn_right', marked(0.4, seen)]]);
    const transitions = [{ from: 'stand', to: 'walk', via: 'rest', seconds: 0.5 }, { from: 'walk', to: 'stand', via: 'rest', seconds: 0.25 },
      { from: 'turn_left', to: 'walk', via: 'rest', seconds: 0.5 }] as const;
    const s = new DriveSession(world, controllers, [...transitions], [{ ...when('turn_left'), when: how }, { ...when('turn_right'), when: how }]);
    s.reset(3, 'stand');
    while (!world.inControl) s.tick();
    seen.length = 0;
    run(s, seen, world.params.controlHz);
  } finally {
    world.dispose();
  }
}

describe('steering only while walking', () => {
  it('from a stand the key runs the turner; while walking it steers the walker, shown as its slot', () => withSession((s, seen, hz) => {
    expect(s.use('turn_left')).toBe(true);
    expect([s.running, s.active, s.requested]).toEqual(['turn_left', 'turn_left', 'turn_left']);
    s.tick();
    expect(seen.at(-1)!.mark).toBe(0.3);
    // "walking": from the left turner D runs the right turner (no bridge listed between them).
    expect(s.use('turn_right')).toBe(true);
    expect([s.running, s.requested]).toEqual(['turn_right', 'turn_right']);
    s.use('turn_left');
    // W from a turner: the set's bridge from it to the walker.
    s.use('walk');
    expect([s.running, s.requested]).toEqual(['rest', 'walk']);
    for (let k = 0; k < hz; k++) s.tick();
    expect(s.use('turn_left')).toBe(true);
    expect([s.running, s.active, s.requested]).toEqual([steeredName('turn_left'), 'turn_left', 'turn_left']);
    const from = seen.length;
    for (let k = 0; k < hz; k++) s.tick();
    const steered = seen.slice(from);
    expect(steered.every((t) => t.mark === 0.1)).toBe(true);
    // The frame turns left at 1 rad/s, so the heading input (heading - frame) goes negative.
    expect(steered.at(-1)!.heading).toBeLessThan(-0.5);
    expect(s.use('turn_left')).toBe(false);
    expect(s.use(steeredName('turn_right'))).toBe(false);
    expect(s.names.sort()).toEqual(['stand', 'turn_left', 'turn_right', 'walk']);
    // S from the steered walker takes the walker's bridge (walk > stand via rest).
    s.use('stand');
    expect([s.running, s.requested]).toEqual(['rest', 'stand']);
    for (let k = 0; k < Math.round(0.25 * hz); k++) s.tick();
    expect(s.running).toBe('stand');
  }));

  it('pressed during a bridge on its way to the walker, the bridge goes on to the steered walker', () => withSession((s, seen, hz) => {
    s.use('walk');
    expect([s.running, s.requested]).toEqual(['rest', 'walk']);
    for (let k = 0; k < 10; k++) s.tick();
    expect(s.use('turn_left')).toBe(true);
    expect([s.running, s.requested, s.requestedRun]).toEqual(['rest', 'turn_left', steeredName('turn_left')]);
    for (let k = 10; k < Math.round(0.5 * hz); k++) s.tick();
    expect(s.running).toBe(steeredName('turn_left'));
    s.tick();
    expect(seen.at(-1)!.mark).toBe(0.1);
  }));

  it('"moving": the turner only from a stand; from the other turner the key steers the walker, through its bridge', () => withSession((s, seen, hz) => {
    expect(s.use('turn_left')).toBe(true);
    expect(s.running).toBe('turn_left');
    expect(s.use('turn_left')).toBe(false);
    for (let k = 0; k < 10; k++) s.tick();
    // D while the left turner runs: turn_left > walk via rest, then the walker steered right.
    expect(s.use('turn_right')).toBe(true);
    expect([s.running, s.requested, s.requestedRun]).toEqual(['rest', 'turn_right', steeredName('turn_right')]);
    for (let k = 0; k < Math.round(0.5 * hz); k++) s.tick();
    expect(s.running).toBe(steeredName('turn_right'));
    const from = seen.length;
    for (let k = 0; k < hz; k++) s.tick();
    expect(seen.slice(from).every((t) => t.mark === 0.1)).toBe(true);
    expect(seen.at(-1)!.heading).toBeGreaterThan(0.5);
    // From a stand the key runs the turner again.
    s.use('stand');
    for (let k = 0; k < hz; k++) s.tick();
    expect(s.running).toBe('stand');
    expect(s.use('turn_right')).toBe(true);
    expect(s.running).toBe('turn_right');
  }, 'moving'));

  it('the set and the list: version 5, the turner named, the text says so', () => {
    const base = { format: 'arachne-controller-set', controllers: { walk: 'w.json', turn_left: 't.json' } };
    const list = [when('turn_left')];
    expect(parseControllerSet(JSON.stringify({ ...base, version: 5, steering: list })).steering).toEqual(list);
    expect(() => parseControllerSet(JSON.stringify({ ...base, version: 4, steering: list }))).toThrow(/"when"\) needs version 5/);
    expect(() => parseControllerSet(JSON.stringify({ ...base, version: 5, steering: [when('turn_right')] }))).toThrow(/names its turner in controllers/);
    expect(() => parseControllerSet(JSON.stringify({ ...base, version: 5, steering: [{ ...when('turn_left'), when: 'always' }] }))).toThrow(/a steered slot names no file/);
    expect(() => validateSteering([{ ...when('turn_left'), when: 'sometimes' }])).toThrow(/steering\.0\.when/);
    expect(steeringText(when('turn_left'))).toBe('turn_left steers walk at 1 rad/s while walking, else runs its turner');
    expect(steeringText({ ...when('turn_left'), when: 'moving' })).toBe('turn_left steers walk at 1 rad/s unless standing, else runs its turner');
    const moving = [{ ...when('turn_left'), when: 'moving' }];
    expect(parseControllerSet(JSON.stringify({ ...base, version: 5, steering: moving })).steering).toEqual(moving);
  });
});

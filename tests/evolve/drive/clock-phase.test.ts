/**
 * A bridge's clock phase (transitions.ts `phase`, controller set version 6; ControlLoop.alignClock):
 * the list's checks, and the clock inputs a controller sees after an alignment, against sines
 * computed here from the phase and the clock's frequency (2 pi x 1.2 Hz for 'rhythm', 2 rad/s for
 * 'sincos'), in real Bullet.
 */
import { describe, expect, it } from 'vitest';
import { transitionText, validateTransitions, type Transition } from '../../../src/evolve/drive/transitions.js';
import { parseControllerSet } from '../../../src/evolve/drive/controller-set.js';
import { DriveSession } from '../../../src/evolve/drive/drive-session.js';
import { ControlLoop, type Phenome } from '../../../src/evolve/episode/control-loop.js';
import type { DriverController } from '../../../src/evolve/episode/driver.js';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../../../src/sim/world.js';

const RHYTHM = 2 * Math.PI * 1.2; // rad/s, written out here (not the sensors' constant)

/** A phenome that records the clock inputs (slots 3 and 7) it sees; its outputs stay 0. */
function recorder(): Phenome & { seen: [number, number][] } {
  const seen: [number, number][] = [];
  return { seen, tick: (inputs) => void seen.push([inputs[3], inputs[7]]) };
}

/** The first 10 clock inputs seen start at `phase` cycles and run on at the rhythm's rate. */
function expectClockFrom(seen: readonly [number, number][], phase: number, hz: number): void {
  for (let k = 0; k < 10; k++) {
    const a = 2 * Math.PI * phase + RHYTHM * k / hz;
    expect(seen[k][0]).toBeCloseTo(Math.sin(a), 9);
    expect(seen[k][1]).toBeCloseTo(Math.cos(a), 9);
  }
}

async function withWorld(run: (world: SpiderWorld) => void): Promise<void> {
  const world = new SpiderWorld(await loadAmmoNode());
  try {
    world.reset(1);
    while (!world.inControl) world.step(null);
    run(world);
  } finally {
    world.dispose();
  }
}

const bridge = (phase?: number): Transition => ({ from: 'stand', to: 'walk', via: 'rest', seconds: 0.5, ...(phase !== undefined ? { phase } : {}) });

describe('a bridge\'s clock phase', () => {
  it('is a number of cycles in [0, 1), and needs set version 6', () => {
    expect(validateTransitions([bridge(0.1)])).toEqual([bridge(0.1)]);
    expect(validateTransitions([bridge(0)])).toEqual([bridge(0)]);
    for (const bad of [1, -0.1]) expect(() => validateTransitions([bridge(bad)])).toThrow(/transitions\.0\.phase: must be at least 0 and below 1/);
    for (const bad of [NaN, Infinity]) expect(() => validateTransitions([bridge(bad)])).toThrow(/transitions\.0\.phase/);
    expect(transitionText(bridge(0.1))).toBe('stand > walk via rest 0.5 s, clock at phase 0.1');
    expect(transitionText(bridge())).toBe('stand > walk via rest 0.5 s');
    const base = { format: 'arachne-controller-set', controllers: { walk: 'w.json' } };
    expect(parseControllerSet(JSON.stringify({ ...base, version: 6, transitions: [bridge(0.1)] })).transitions).toEqual([bridge(0.1)]);
    expect(() => parseControllerSet(JSON.stringify({ ...base, version: 5, transitions: [bridge(0.1)] }))).toThrow(/clock phase needs version 6/);
    expect(parseControllerSet(JSON.stringify({ ...base, version: 5, transitions: [bridge()] })).transitions).toEqual([bridge()]);
  });

  it('alignClock puts the next tick at the phase, and the clock runs on from there; reset restores the plain clock', () => withWorld((world) => {
    const hz = world.params.controlHz;
    const loop = new ControlLoop();
    const p = recorder();
    for (let k = 0; k < 7; k++) loop.tick(world, p, 'rhythm');
    // The plain clock: (control ticks + 2) / hz seconds, as the original counts it.
    const plain = (k: number) => RHYTHM * (k + 2) / hz;
    for (let k = 0; k < 7; k++) {
      expect(p.seen[k][0]).toBeCloseTo(Math.sin(plain(k)), 12);
      expect(p.seen[k][1]).toBeCloseTo(Math.cos(plain(k)), 12);
    }
    loop.alignClock(world, 'rhythm', 0.25);
    for (let k = 0; k < 30; k++) loop.tick(world, p, 'rhythm');
    for (let k = 0; k < 30; k++) {
      const a = 2 * Math.PI * 0.25 + RHYTHM * k / hz;
      expect(p.seen[7 + k][0]).toBeCloseTo(Math.sin(a), 9);
      expect(p.seen[7 + k][1]).toBeCloseTo(Math.cos(a), 9);
    }
    // The sincos scheme's clock is 2 rad/s: phase 0.5 is sin 0, cos -1.
    loop.alignClock(world, 'sincos', 0.5);
    loop.tick(world, p, 'sincos');
    expect(p.seen[37][0]).toBeCloseTo(0, 9);
    expect(p.seen[37][1]).toBeCloseTo(-1, 9);
    // A scheme without a clock is left as it was (its slots are constant 1, and the shift stays).
    loop.alignClock(world, 'constant', 0.5);
    loop.tick(world, p, 'constant');
    expect(p.seen[38]).toEqual([1, 1]);
    loop.reset();
    loop.tick(world, p, 'rhythm');
    expect(p.seen[39][0]).toBeCloseTo(Math.sin(plain(39)), 12);
  }));

  it('DriveSession: the controller taking over at the bridge\'s end sees its clock at the phase; without one, the plain clock', () => withWorld((world) => {
    const hz = world.params.controlHz;
    for (const phase of [0.1, 0.7, undefined]) {
      const walk = recorder();
      const controllers = new Map<string, DriverController>([
        ['walk', { phenome: walk, oscillator: 'rhythm' }],
        ['stand', { phenome: { tick: () => {} }, oscillator: 'constant' }],
      ]);
      const s = new DriveSession(world, controllers, [bridge(phase)]);
      s.reset(2, 'stand');
      while (!world.inControl) s.tick();
      for (let k = 0; k < 37; k++) s.tick(); // an arbitrary stand, so the plain clock is elsewhere
      s.use('walk');
      for (let k = 0; k < 0.5 * hz; k++) s.tick();
      expect(walk.seen).toHaveLength(0); // the rest pose ran the bridge
      const first = world.controlTicks;
      for (let k = 0; k < 10; k++) s.tick();
      expect(walk.seen).toHaveLength(10);
      for (let k = 0; k < 10; k++) {
        const a = phase === undefined ? RHYTHM * (first + k + 2) / hz : 2 * Math.PI * phase + RHYTHM * k / hz;
        expect(walk.seen[k][0]).toBeCloseTo(Math.sin(a), 9);
        expect(walk.seen[k][1]).toBeCloseTo(Math.cos(a), 9);
      }
    }
  }));

  it('a turner that shares its key with steering ("moving") takes over from the stand at the bridge\'s phase; while the walker walks the key steers it, with no bridge', () => withWorld((world) => {
    // The turners set since session 23: A from a stand runs the left turner through one tick of the
    // rest pose, its clock at phase 0.1; A while walking steers the walker.
    const hz = world.params.controlHz;
    const left = recorder();
    const walk = recorder();
    const controllers = new Map<string, DriverController>([
      ['walk', { phenome: walk, oscillator: 'rhythm' }],
      ['stand', { phenome: { tick: () => {} }, oscillator: 'constant' }],
      ['turn_left', { phenome: left, oscillator: 'rhythm' }],
    ]);
    const oneTick = 1 / hz;
    const bridges: Transition[] = [{ from: 'stand', to: 'turn_left', via: 'rest', seconds: oneTick, phase: 0.1 }];
    const s = new DriveSession(world, controllers, bridges, [{ slot: 'turn_left', controller: 'walk', rate: 1, when: 'moving' }]);
    s.reset(3, 'stand');
    while (!world.inControl) s.tick();
    for (let k = 0; k < 23; k++) s.tick();
    expect(s.use('turn_left')).toBe(true);
    expect(s.running).toBe('rest');
    s.tick();
    for (let k = 0; k < 10; k++) s.tick();
    expect(left.seen).toHaveLength(10);
    expectClockFrom(left.seen, 0.1, hz);
    // From the walker the key steers: no bridge, the walker's clock runs on.
    s.use('walk');
    for (let k = 0; k < 5; k++) s.tick();
    const seen = walk.seen.length;
    expect(s.use('turn_left')).toBe(true);
    expect(s.running).not.toBe('rest');
    s.tick();
    expect(walk.seen).toHaveLength(seen + 1);
    expect(left.seen).toHaveLength(10);
  }));

  it('from the rest pose a session starts in: a bridge via the stand (which may hold the same pose) sets the walker\'s clock too', () => withWorld((world) => {
    // The default set since session 23: { from: 'rest', to: 'walk', via: 'stand', one tick, phase 0.1 }.
    const hz = world.params.controlHz;
    const walk = recorder();
    let standTicks = 0;
    const controllers = new Map<string, DriverController>([
      ['walk', { phenome: walk, oscillator: 'rhythm' }],
      ['stand', { phenome: { tick: () => void standTicks++ }, oscillator: 'constant' }],
    ]);
    const s = new DriveSession(world, controllers, [{ from: 'rest', to: 'walk', via: 'stand', seconds: 1 / hz, phase: 0.1 }]);
    s.reset(4, 'rest');
    while (!world.inControl) s.tick();
    for (let k = 0; k < 41; k++) s.tick();
    expect(s.use('walk')).toBe(true);
    expect(s.running).toBe('stand');
    s.tick();
    expect(standTicks).toBe(1);
    for (let k = 0; k < 10; k++) s.tick();
    expect(walk.seen).toHaveLength(10);
    expectClockFrom(walk.seen, 0.1, hz);
  }));
});

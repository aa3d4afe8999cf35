/**
 * Steered turns (src/evolve/drive/steering.ts): the list's checks, the controller set's version 3,
 * the heading input a steered tick shows (against the sternum's heading computed here, tick by
 * tick), and the shipped walker really turning both ways without a handover, in real Bullet.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { steerLead, steerRate, steeredControllers, validateSteering, type Steering } from '../../../src/evolve/drive/steering.js';
import { parseControllerSet } from '../../../src/evolve/drive/controller-set.js';
import { DriveSession, driveControllers, drivePhysics, playSchedule } from '../../../src/evolve/drive/drive-session.js';
import { sessionMetrics } from '../../../src/evolve/drive/drive-metrics.js';
import { ControlLoop, type Phenome } from '../../../src/evolve/episode/control-loop.js';
import { validateGenomeFile } from '../../../src/evolve/files/genome-file.js';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { SpiderWorld, POSE_FLOATS } from '../../../src/sim/world.js';
import { HEADING_RANGE } from '../../../src/sim/sensors.js';

const steer = (slot: string, rate: number, controller = 'walk') => ({ slot, controller, rate }) as Steering;
const read = (f: string) => validateGenomeFile(JSON.parse(readFileSync(`public/genomes/${f}`, 'utf8')));

/** The sternum's yaw from its quaternion, written out here (not the sensors' code). */
function yaw(world: SpiderWorld): number {
  const p = world.poses;
  const s = world.model.sternum * POSE_FLOATS;
  const [x, y, z, w] = [p[s + 3], p[s + 4], p[s + 5], p[s + 6]];
  return Math.atan2(2 * y * w - 2 * x * z, 1 - 2 * y * y - 2 * z * z);
}
const wrap = (a: number): number => Math.atan2(Math.sin(a), Math.cos(a));

/** A prepared spider, a control loop and a phenome that records the heading input it sees (its outputs stay 0: the spider stands). */
async function withStandingSpider(run: (world: SpiderWorld, loop: ControlLoop, still: Phenome, seen: number[]) => void): Promise<void> {
  const world = new SpiderWorld(await loadAmmoNode());
  try {
    world.reset(1);
    while (!world.inControl) world.step(null);
    const seen: number[] = [];
    run(world, new ControlLoop(), { tick: (inputs) => void seen.push(inputs[2]) }, seen);
  } finally {
    world.dispose();
  }
}

describe('steering', () => {
  it('refuses what is no steering, naming the entry', () => {
    expect(validateSteering([steer('turn_left', 1), steer('turn_right', 0.5)])).toHaveLength(2);
    expect(() => validateSteering([steer('turn_left', 0)])).toThrow(/steering\.0\.rate: must be > 0 and at most 4/);
    expect(() => validateSteering([steer('turn_left', -1)])).toThrow(/rate/);
    expect(() => validateSteering([steer('turn_left', NaN)])).toThrow(/rate/);
    expect(() => validateSteering([steer('walk', 1)])).toThrow(/steering\.0\.slot/);
    expect(() => validateSteering([steer('turn_left', 1, 'stand')])).toThrow(/steering\.0\.controller/);
    expect(() => validateSteering([steer('turn_left', 1), steer('turn_left', 2)])).toThrow(/same slot twice/);
  });

  it('a held lead instead of a rate: exactly one of the two, signed by the slot', () => {
    const lead = { slot: 'turn_right', controller: 'walk', lead: 2.5 };
    expect(validateSteering([lead])).toEqual([lead]);
    expect(() => validateSteering([{ ...lead, rate: 1 }])).toThrow(/steering\.0: needs either rate \(rad\/s\) or lead \(rad\), not both/);
    expect(() => validateSteering([{ slot: 'turn_left', controller: 'walk' }])).toThrow(/needs either rate/);
    expect(() => validateSteering([{ ...lead, lead: 4.5 }])).toThrow(/steering\.0\.lead: must be > 0 and at most 4 rad/);
    const s = validateSteering([lead, { slot: 'turn_left', controller: 'walk', lead: 3 }]);
    expect(s.map(steerLead)).toEqual([-2.5, 3]);
    expect(s.map(steerRate)).toEqual([0, 0]);
    expect(steerRate(steer('turn_right', 1))).toBe(-1);
    expect(steerLead(steer('turn_right', 1))).toBe(0);
    const phenome: Phenome = { tick: () => {} };
    const made = steeredControllers(s, new Map([['walk', { phenome, oscillator: 'rhythm' as const }]]));
    expect(made.get('turn_right')).toEqual({ phenome, oscillator: 'rhythm', steer: 0, lead: -2.5 });
    expect(made.get('turn_right')!.phenome).toBe(phenome);
  });

  it('a controller set: version 3 carries it, older versions may not, a steered slot names no file', () => {
    const base = { format: 'arachne-controller-set', controllers: { walk: 'w.json' } };
    const list = [steer('turn_left', 1)];
    expect(parseControllerSet(JSON.stringify({ ...base, version: 3, steering: list })).steering).toEqual(list);
    expect(parseControllerSet(JSON.stringify({ ...base, version: 2 })).steering).toEqual([]);
    expect(() => parseControllerSet(JSON.stringify({ ...base, version: 2, steering: list }))).toThrow(/steering needs version 3/);
    expect(() => parseControllerSet(JSON.stringify({ ...base, controllers: { walk: 'w.json', turn_left: 't.json' }, version: 3, steering: list })))
      .toThrow(/a steered slot names no file/);
    const held = [{ slot: 'turn_left', controller: 'walk', lead: 3 }];
    expect(parseControllerSet(JSON.stringify({ ...base, version: 4, steering: held })).steering).toEqual(held);
    expect(() => parseControllerSet(JSON.stringify({ ...base, version: 3, steering: held }))).toThrow(/held lead needs version 4/);
    expect(() => parseControllerSet(JSON.stringify({ ...base, version: 8 }))).toThrow(/version 8 is newer than this Arachne supports \(7\)/);
  });

  it('a held lead shows -lead as the heading input every tick; ended, the frame starts afresh', () => withStandingSpider((world, loop, still, seen) => {
    for (let k = 0; k < 20; k++) loop.tick(world, still, 'rhythm', null, 0, 3);
    for (let k = 0; k < 20; k++) loop.tick(world, still, 'rhythm', null, 0, -1);
    expect(seen).toEqual([...Array(20).fill(-3), ...Array(20).fill(1)]);
    const h = yaw(world);
    loop.tick(world, still, 'rhythm');
    expect(seen[40]).toBeCloseTo(0, 12);
    const next = yaw(world);
    loop.tick(world, still, 'rhythm');
    expect(seen[41]).toBeCloseTo(wrap(next - h), 7);
  }));

  it('a steered tick shows the heading against a frame turning at the rate; steering ended, the frame starts afresh', () => withStandingSpider((world, loop, still, seen) => {
    const hz = world.params.controlHz;
    const rate = 0.9;
    const heads: number[] = [];
    for (let k = 0; k < 200; k++) { heads.push(yaw(world)); loop.tick(world, still, 'rhythm', null, rate); }
    for (let k = 0; k < 30; k++) expect(seen[k]).toBeCloseTo(wrap(heads[k] - heads[0] - (rate * k) / hz), 6);
    // Past HEADING_RANGE the input saturates and the frame is dragged along.
    expect(seen[199]).toBeCloseTo(-HEADING_RANGE, 9);
    // Steering ended: 0 at the first tick, the heading from there on.
    const h = yaw(world);
    loop.tick(world, still, 'rhythm');
    expect(seen[200]).toBeCloseTo(0, 12);
    loop.tick(world, still, 'rhythm');
    expect(seen[201]).toBeCloseTo(wrap(yaw(world) - h), 3);
  }));

  it('the shipped walker, steered, turns each way while walking and its switches reset nothing', async () => {
    const list = [{ name: 'walk', file: read('arachne-walker-handover.json') }];
    const world = new SpiderWorld(await loadAmmoNode(), drivePhysics(list, 'file'));
    try {
      const s = new DriveSession(world, driveControllers(list), [], [steer('turn_left', 1), steer('turn_right', 1)]);
      expect(s.names.sort()).toEqual(['turn_left', 'turn_right', 'walk']);
      const a = playSchedule(s, [{ key: 'W', seconds: 3 }, { key: 'A', seconds: 15 }, { key: 'W', seconds: 2 }, { key: 'D', seconds: 15 }], 5);
      const m = sessionMetrics(a.trace);
      expect(a.fell).toBe(false);
      expect(m.turnLeft.seconds).toBeCloseTo(15, 9);
      expect(m.turnLeft.radians / m.turnLeft.seconds).toBeGreaterThan(0.1);
      expect(m.turnRight.radians / m.turnRight.seconds).toBeLessThan(-0.1);
      // Unsteered, the same walk goes straight on where the steered one turned.
      const plain = playSchedule(new DriveSession(world, driveControllers(list)), [{ key: 'W', seconds: 18 }], 5);
      const hz = world.params.controlHz;
      expect(plain.trace.speed.slice(0, 3 * hz)).toEqual(a.trace.speed.slice(0, 3 * hz));
      expect(Math.abs(wrap(plain.trace.heading[18 * hz - 1] - plain.trace.heading[3 * hz]))).toBeLessThan(Math.abs(wrap(a.trace.heading[18 * hz - 1] - a.trace.heading[3 * hz])));
    } finally {
      world.dispose();
    }
  });
});

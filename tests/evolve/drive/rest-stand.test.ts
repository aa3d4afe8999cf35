/**
 * A set whose stand holds the built-in rest pose (controller set version 7, `"stand": "rest"`;
 * session 22): the schema's rules, the slots it reports, and in real Bullet that the S key then runs
 * exactly the pose a bridge's "rest" runs; the live worker's argument check for it.
 */
import { describe, expect, it } from 'vitest';
import { parseControllerSet, restSlots, setEntries } from '../../../src/evolve/drive/controller-set.js';
import { DriveSession, REST, drivePhysics, withRestSlots } from '../../../src/evolve/drive/drive-session.js';
import { fileURLToPath } from 'node:url';
import { readSet, setControllers } from '../../../src/cli/drive.js';
import { liveArg } from '../../../src/workers/live-args.js';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../../../src/sim/world.js';

const base = { format: 'arachne-controller-set', version: 7 };
/** A shipped set whose S holds the rest pose (the default set did in session 22; since session 23 it runs the brake stander). */
const REST_SET = fileURLToPath(new URL('../../../public/genomes/turners-set.json', import.meta.url));

describe('a stand that holds the rest pose', () => {
  it('is version 7, the stand slot only, and no file', () => {
    const set = parseControllerSet(JSON.stringify({ ...base, controllers: { walk: 'w.json', stand: 'rest' } }));
    expect(setEntries(set)).toEqual([{ slot: 'walk', path: 'w.json' }]);
    expect(restSlots(set)).toEqual(['stand']);
    expect(restSlots(parseControllerSet(JSON.stringify({ ...base, controllers: { walk: 'w.json', stand: 's.json' } })))).toEqual([]);
    expect(() => parseControllerSet(JSON.stringify({ ...base, version: 6, controllers: { walk: 'w.json', stand: 'rest' } }))).toThrow(/needs version 7/);
    expect(() => parseControllerSet(JSON.stringify({ ...base, controllers: { walk: 'rest' } }))).toThrow(/only the stand slot/);
    expect(() => parseControllerSet(JSON.stringify({ ...base, controllers: { stand: 'rest', turn_left: 'rest' } }))).toThrow(/only the stand slot/);
  });

  it('the shipped turners set holds it, and readSet reports it', () => {
    const set = readSet(REST_SET);
    expect(set.rest).toEqual(['stand']);
    expect(set.list.map((c) => c.name)).toEqual(['walk', 'turn_left', 'turn_right']);
  });

  it('S runs exactly the rest pose a bridge runs, in real Bullet; a slot cannot be both', async () => {
    const set = readSet(REST_SET);
    const world = new SpiderWorld(await loadAmmoNode(), drivePhysics(set.list, set.physics));
    try {
      const controllers = setControllers(set, world.model);
      expect([...controllers.keys()].sort()).toEqual(['stand', 'turn_left', 'turn_right', 'walk']);
      const hashAfter = (key: string) => {
        const s = new DriveSession(world, controllers, [], []);
        s.reset(5, 'walk');
        while (!world.inControl) s.tick();
        for (let i = 0; i < 120; i++) s.tick();
        expect(s.use(key)).toBe(true);
        for (let i = 0; i < 90; i++) s.tick();
        return world.hash();
      };
      const viaStand = hashAfter('stand');
      expect(hashAfter(REST)).toBe(viaStand);
      // (And it is not the walker going on: the key changed what runs.)
      const walkOn = new DriveSession(world, controllers, [], []);
      walkOn.reset(5, 'walk');
      while (!world.inControl) walkOn.tick();
      for (let i = 0; i < 210; i++) walkOn.tick();
      expect(world.hash()).not.toBe(viaStand);
      expect(() => withRestSlots(controllers, ['stand'], world.model)).toThrow(/both a genome file and the rest pose/);
    } finally {
      world.dispose();
    }
  });

  it('the live worker takes the stand slot only', () => {
    expect(liveArg('load', 'rest', 'restSlots', ['stand'])).toEqual(['stand']);
    expect(liveArg('load', 'rest', 'restSlots', [])).toEqual([]);
    expect(() => liveArg('load', 'rest', 'restSlots', ['walk'])).toThrow(/only the stand slot/);
    expect(() => liveArg('load', 'rest', 'restSlots', ['stand', 'stand'])).toThrow(/at most one/);
    expect(() => liveArg('load', 'rest', 'restSlots', 'stand')).toThrow(/expected a list/);
  });
});

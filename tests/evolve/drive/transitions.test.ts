/**
 * Bridged switches (src/evolve/drive/transitions.ts): the list's checks, the controller set's
 * version 2, and DriveSession running a bridge's `via` for exactly its ticks in real Bullet, with
 * the shipped controllers.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { validateTransitions, type Transition } from '../../../src/evolve/drive/transitions.js';
import { parseControllerSet } from '../../../src/evolve/drive/controller-set.js';
import { DriveSession, driveControllers, drivePhysics, playSchedule } from '../../../src/evolve/drive/drive-session.js';
import { sessionMetrics } from '../../../src/evolve/drive/drive-metrics.js';
import { validateGenomeFile } from '../../../src/evolve/files/genome-file.js';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../../../src/sim/world.js';

const t = (from: string, to: string, via: string, seconds: number) => ({ from, to, via, seconds }) as Transition;

describe('transitions', () => {
  it('refuses what would be ambiguous or no bridge at all, naming the entry', () => {
    expect(validateTransitions([t('turn_left', 'turn_right', 'walk', 1)])).toHaveLength(1);
    expect(() => validateTransitions([t('walk', 'walk', 'stand', 1)])).toThrow(/three different controllers/);
    expect(() => validateTransitions([t('stand', 'walk', 'walk', 1)])).toThrow(/three different controllers/);
    expect(() => validateTransitions([t('stand', 'walk', 'rest', 0)])).toThrow(/transitions\.0\.seconds: must be > 0 and at most 5/);
    expect(() => validateTransitions([t('stand', 'walk', 'rest', 5.5)])).toThrow(/at most 5/);
    expect(() => validateTransitions([t('stand', 'walk', 'rest', NaN)])).toThrow(/seconds/);
    expect(() => validateTransitions([t('stand', 'jump', 'rest', 1)])).toThrow(/transitions\.0\.to/);
    expect(() => validateTransitions([t('stand', 'walk', 'rest', 1), t('stand', 'walk', 'turn_left', 1)])).toThrow(/same from > to twice/);
    expect(() => validateTransitions([{ ...t('stand', 'walk', 'rest', 1), extra: 1 }])).toThrow(/transitions\.0/);
  });

  it('a controller set: version 2 carries them, version 1 may not, none means direct', () => {
    const base = { format: 'arachne-controller-set', controllers: { walk: 'w.json' } };
    const bridges = [t('stand', 'turn_left', 'walk', 1)];
    expect(parseControllerSet(JSON.stringify({ ...base, version: 2, transitions: bridges })).transitions).toEqual(bridges);
    expect(parseControllerSet(JSON.stringify({ ...base, version: 1 })).transitions).toEqual([]);
    expect(() => parseControllerSet(JSON.stringify({ ...base, version: 1, transitions: bridges }))).toThrow(/transitions need version 2/);
    expect(() => parseControllerSet(JSON.stringify({ ...base, version: 8 }))).toThrow(/version 8 is newer/);
    expect(() => parseControllerSet(JSON.stringify({ ...base, version: 2, transitions: [t('stand', 'walk', 'walk', 1)] }))).toThrow(/transitions\.0/);
  });

  it('DriveSession runs the via for exactly its ticks; a key during a bridge is a new request', async () => {
    const read = (f: string) => validateGenomeFile(JSON.parse(readFileSync(`public/genomes/${f}`, 'utf8')));
    const list = [
      { name: 'walk', file: read('arachne-walker-handover.json') },
      { name: 'stand', file: read('arachne-stander.json') },
      { name: 'turn_right', file: read('arachne-turn-right-handover.json') },
    ];
    const world = new SpiderWorld(await loadAmmoNode(), drivePhysics(list, 'file'));
    try {
      const s = new DriveSession(world, driveControllers(list), [t('stand', 'turn_right', 'walk', 0.5)]);
      const hz = world.params.controlHz;
      s.reset(3, 'stand');
      while (!world.inControl) s.tick();
      expect(s.use('turn_right')).toBe(true);
      expect([s.active, s.requested]).toEqual(['walk', 'turn_right']);
      expect(s.use('turn_right')).toBe(false); // already on its way
      for (let i = 0; i < 0.5 * hz - 1; i++) s.tick();
      expect(s.active).toBe('walk');
      s.tick();
      expect([s.active, s.requested]).toEqual(['turn_right', 'turn_right']);
      // No bridge from turn_right to stand: direct.
      expect(s.use('stand')).toBe(true);
      expect(s.active).toBe('stand');
      // Pressing the via's own key during a bridge keeps it running and drops the bridge.
      s.use('turn_right');
      expect(s.use('walk')).toBe(true);
      for (let i = 0; i < hz; i++) s.tick();
      expect([s.active, s.requested]).toEqual(['walk', 'walk']);

      // In a played schedule the periods follow the keys and `running` shows the bridge.
      const play = () => playSchedule(s, [{ key: 'S', seconds: 2 }, { key: 'D', seconds: 2 }], 4);
      const a = play();
      const first = a.trace.active.indexOf('turn_right');
      expect(first).toBe(2 * hz);
      expect(a.trace.running!.slice(first, first + 0.5 * hz).every((n) => n === 'walk')).toBe(true);
      expect(a.trace.running![first + 0.5 * hz]).toBe('turn_right');
      expect(sessionMetrics(a.trace).turnRight.seconds).toBeCloseTo(2, 9); // the held turn counts its bridge
      const b = play();
      expect(b.trace.speed).toEqual(a.trace.speed);
      // Without the bridge the same schedule runs the turner straight away.
      const direct = new DriveSession(world, driveControllers(list));
      const c = playSchedule(direct, [{ key: 'S', seconds: 2 }, { key: 'D', seconds: 2 }], 4);
      expect(c.trace.running![first]).toBe('turn_right');
      expect(c.trace.speed.slice(0, first)).toEqual(a.trace.speed.slice(0, first));
      expect(c.trace.speed.slice(first)).not.toEqual(a.trace.speed.slice(first));
    } finally {
      world.dispose();
    }
  });
});

/**
 * The mirror image of a controller (src/evolve/hyperneat/mirror.ts): the slot map against one
 * written out by hand, the wrapper against M(inner(M(x))) computed here, and, in real Bullet, the
 * shipped left turner mirrored turning right at about its own rate.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { MirroredPhenome, mirrorSlot } from '../../../src/evolve/hyperneat/mirror.js';
import type { Phenome } from '../../../src/evolve/hyperneat/phenome.js';
import { DriveSession, driveControllers, drivePhysics, playSchedule } from '../../../src/evolve/drive/drive-session.js';
import { sessionMetrics } from '../../../src/evolve/drive/drive-metrics.js';
import { validateGenomeFile } from '../../../src/evolve/files/genome-file.js';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../../../src/sim/world.js';

describe('mirror', () => {
  it('swaps each left leg slot with its right twin and leaves the body slots alone', () => {
    // Written out: contacts L1..L4 = 8..11, R1..R4 = 12..15; femur L1 = 16 ... R4 = 23; trochanter L1 = 48, R1 = 52.
    const want = new Map([[0, 0], [3, 3], [7, 7], [8, 12], [11, 15], [12, 8], [16, 20], [19, 23], [23, 19], [48, 52], [55, 51]]);
    for (const [i, j] of want) expect(mirrorSlot(i), `slot ${i}`).toBe(j);
    for (let i = 0; i < 56; i++) expect(mirrorSlot(mirrorSlot(i))).toBe(i);
    expect(new Set(Array.from({ length: 56 }, (_, i) => mirrorSlot(i))).size).toBe(56);
  });

  it('runs the inner controller on the mirrored inputs and mirrors its outputs', () => {
    // An inner controller that mixes slots unevenly, so a wrong map shows.
    const inner: Phenome = { tick: (x, y) => { for (let i = 0; i < 56; i++) y[i] = 3 * x[i] - x[(i + 5) % 56] + 0.01 * i + 0.5 * y[i]; } };
    const x = Float64Array.from({ length: 56 }, (_, i) => Math.sin(i * 1.7) + i / 10);
    const prev = Float64Array.from({ length: 56 }, (_, i) => Math.cos(i));
    // Expected, by hand: mx[j] = x[i] at j = mirror(i), roll (0) and heading (2) negated.
    const mx = new Float64Array(56);
    const mprev = new Float64Array(56);
    for (let i = 0; i < 56; i++) { mx[mirrorSlot(i)] = x[i]; mprev[mirrorSlot(i)] = prev[i]; }
    mx[0] = -x[0];
    mx[2] = -x[2];
    inner.tick(mx, mprev);
    const want = new Float64Array(56);
    for (let i = 0; i < 56; i++) want[mirrorSlot(i)] = mprev[i];
    const got = Float64Array.from(prev);
    new MirroredPhenome(inner).tick(x, got);
    expect(got).toEqual(want);
  });

  it('the shipped left turner, mirrored, turns right from rest at its own rate, without a fall', async () => {
    const file = validateGenomeFile(JSON.parse(readFileSync('public/genomes/arachne-turn-left-handover.json', 'utf8')));
    const mirrored = validateGenomeFile({ ...file, task: 'turn_right', controller: { ...file.controller, mirror: true } });
    const list = [{ name: 'turn_left', file }, { name: 'turn_right', file: mirrored }];
    const world = new SpiderWorld(await loadAmmoNode(), drivePhysics(list, 'file'));
    try {
      const s = new DriveSession(world, driveControllers(list));
      const left = sessionMetrics(playSchedule(s, [{ key: 'A', seconds: 15 }], 1).trace);
      const right = sessionMetrics(playSchedule(s, [{ key: 'D', seconds: 15 }], 1).trace);
      expect(left.falls + right.falls).toBe(0);
      const rateL = left.turnLeft.radians / left.turnLeft.seconds;
      const rateR = -right.turnRight.radians / right.turnRight.seconds;
      expect(rateL).toBeGreaterThan(1);
      // Bullet is not exactly symmetric, so the two runs part after a few ticks; the gait is the same.
      expect(rateR).toBeGreaterThan(0.8 * rateL);
      expect(rateR).toBeLessThan(1.25 * rateL);
    } finally {
      world.dispose();
    }
  });
});

import { describe, expect, it, beforeAll } from 'vitest';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';
import type { AmmoModule } from '../../src/sim/ammo-types.js';
import { SpiderWorld, SimInputError, POSE_FLOATS } from '../../src/sim/world.js';
import { ORIGINAL_SIM_PARAMS, defaultSimParams } from '../../src/sim/params.js';

let ammo: AmmoModule;
beforeAll(async () => {
  ammo = await loadAmmoNode();
});

/** Holds the rest pose: the action that targets each joint's rest angle. */
function restActions(world: SpiderWorld): Float64Array {
  const m = world.model;
  return Float64Array.from(m.actuated, (h, j) => (m.restRad[h] - m.jointMid[j]) / m.jointHalf[j]);
}

function sternumHeight(world: SpiderWorld): number {
  return world.poses[world.model.sternum * POSE_FLOATS + 1];
}

function holdRest(world: SpiderWorld, seconds: number): { minHeight: number; maxHeight: number } {
  const a = restActions(world);
  let minHeight = Infinity;
  let maxHeight = -Infinity;
  for (let t = 0; t < seconds * 60 && !world.fell; t++) {
    world.step(a);
    const h = sternumHeight(world);
    minHeight = Math.min(minHeight, h);
    maxHeight = Math.max(maxHeight, h);
  }
  return { minHeight, maxHeight };
}

describe('SpiderWorld', () => {
  it('stands holding the rest pose at the default gain', () => {
    const w = new SpiderWorld(ammo);
    w.reset(1);
    w.prepare();
    const afterPrep = sternumHeight(w);
    const r = holdRest(w, 10);
    w.dispose();
    console.log(`default gain: after prep ${afterPrep.toFixed(3)}, 10 s band [${r.minHeight.toFixed(3)}, ${r.maxHeight.toFixed(3)}], fell=${w.fell}`);
    expect(w.fell).toBe(false);
    expect(r.minHeight).toBeGreaterThan(0.6);
    expect(r.maxHeight).toBeLessThan(1.1);
  });

  it('sags and falls at the paper gain of 1', () => {
    const w = new SpiderWorld(ammo, ORIGINAL_SIM_PARAMS);
    w.reset(1);
    w.prepare();
    holdRest(w, 10);
    const fellAt = w.fellAtTick / 60;
    w.dispose();
    console.log(`gain 1 (original masses): fell=${w.fell} at ${fellAt.toFixed(2)} s`);
    expect(w.fell).toBe(true);
  });

  it('refuses every use after dispose(), the view getters and frame() included (their memory is freed)', () => {
    const w = new SpiderWorld(ammo);
    w.reset(0);
    w.prepare();
    expect(w.poses.length).toBe(w.bodyCount * POSE_FLOATS);
    w.dispose();
    for (const use of [() => w.poses, () => w.velocities, () => w.angles, () => w.contacts, () => w.frame(), () => w.hash(), () => w.step(null), () => w.reset(0)]) {
      expect(use).toThrow('SpiderWorld: used after dispose()');
    }
    w.dispose(); // a second dispose() is harmless
  });

  it('rejects non-finite actions before they reach Bullet', () => {
    const w = new SpiderWorld(ammo);
    w.reset(0);
    w.prepare();
    const a = restActions(w);
    a[3] = Number.NaN;
    expect(() => w.step(a)).toThrow(SimInputError);
    w.dispose();
  });

  it('detects a spider dropped upside down as fallen', () => {
    const w = new SpiderWorld(ammo);
    w.reset(0, { upsideDown: true });
    w.prepare();
    holdRest(w, 2);
    expect(w.fell).toBe(true);
    w.dispose();
  });

  it('counts tipping past fallUpright as a fall before any vital contact', () => {
    // Weightless, so the flipped spider floats and no vital part reaches the ground.
    const fellAt = (fallUpright: number): number => {
      const w = new SpiderWorld(ammo, { ...defaultSimParams(), gravity: 0, fallUpright });
      w.reset(0, { upsideDown: true });
      w.prepare();
      holdRest(w, 2);
      const t = w.fellAtTick;
      w.dispose();
      return t;
    };
    expect(fellAt(0)).toBeLessThanOrEqual(1); // upside down as soon as control begins
    expect(fellAt(-1)).toBe(-1); // paper's rule: no vital contact, no fall
    // An upright spider is not tipped: the rule changes nothing while it stands.
    const w = new SpiderWorld(ammo, { ...defaultSimParams(), fallUpright: 0 });
    w.reset(0);
    w.prepare();
    holdRest(w, 2);
    expect(w.fell).toBe(false);
    w.dispose();
  });

  it('gives the same hash for the same actions', () => {
    const run = (): string => {
      const w = new SpiderWorld(ammo);
      w.reset(7);
      w.prepare();
      const a = restActions(w);
      for (let t = 0; t < 120; t++) {
        for (let j = 0; j < a.length; j++) a[j] = Math.sin(t * 0.1 + j);
        w.step(a);
      }
      const h = w.hash();
      w.dispose();
      return h;
    };
    const h1 = run();
    expect(h1).toMatch(/^[0-9a-f]{16}$/);
    expect(run()).toBe(h1);
  });
});

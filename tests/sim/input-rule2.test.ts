/**
 * Input rule 2 (the 'rhythm' and 'steady' schemes, src/sim/sensors.ts): the heading input relative
 * to a frame that starts when a controller takes over and is dragged along past +-90 degrees, and
 * joint angles normalised without the original's 2 pi wrap.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { HEADING_RANGE, JOINT_INPUT_CLAMP, continuousJointAngle, eulerAngles, normalizeJointAngle, relativeHeading, type HeadingFrame } from '../../src/sim/sensors.js';
import { ControlLoop, type Phenome } from '../../src/evolve/episode/control-loop.js';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';
import type { AmmoModule } from '../../src/sim/ammo-types.js';
import { SpiderWorld } from '../../src/sim/world.js';

let ammo: AmmoModule;
beforeAll(async () => { ammo = await loadAmmoNode(); });

describe('input rule 2', () => {
  it('relative heading: 0 at the start, exact within +-90 degrees, saturated and continuous beyond, wrap-free', () => {
    const f: HeadingFrame = { ref: 0, set: false };
    expect(relativeHeading(2.5, f)).toBe(0);
    expect(relativeHeading(2.5 + 0.4, f)).toBeCloseTo(0.4, 12);
    expect(relativeHeading(2.5 - 1.2, f)).toBeCloseTo(-1.2, 12);
    // A turner going left forever: the input climbs to pi/2 and stays there, across the +-pi wrap.
    const g: HeadingFrame = { ref: 0, set: false };
    const seen: number[] = [];
    for (let k = 0; k <= 200; k++) {
      let h = 0.05 * k;
      h = Math.atan2(Math.sin(h), Math.cos(h)); // what eulerAngles reports: wrapped to (-pi, pi]
      seen.push(relativeHeading(h, g));
    }
    expect(seen.slice(0, 31).every((v, k) => Math.abs(v - 0.05 * k) < 1e-9)).toBe(true);
    expect(seen.slice(40).every((v) => Math.abs(v - HEADING_RANGE) < 1e-9)).toBe(true);
    for (let k = 1; k < seen.length; k++) expect(Math.abs(seen[k] - seen[k - 1])).toBeLessThanOrEqual(0.05 + 1e-9);
    // Turning back right leaves the saturation at once.
    expect(relativeHeading(Math.atan2(Math.sin(10 - 0.3), Math.cos(10 - 0.3)), g)).toBeCloseTo(HEADING_RANGE - 0.3, 9);
  });

  it('joint angles: the original map within the limits, continuous past them, clamped', () => {
    const lo = -0.3490658, hi = 1.0471976, mid = (lo + hi) / 2;
    for (const a of [lo, mid, hi, 0.2, -0.1]) expect(continuousJointAngle(a, lo, hi, mid)).toBeCloseTo(normalizeJointAngle(a, lo, hi, mid), 12);
    // Just past the upper limit the original wraps by -2 pi and reads about -8 (this femur range); rule 2 reads just past 1.
    expect(normalizeJointAngle(hi + 0.01, lo, hi, mid)).toBeLessThan(-7);
    expect(continuousJointAngle(hi + 0.01, lo, hi, mid)).toBeCloseTo(1 + 0.01 / (hi - mid), 9);
    expect(continuousJointAngle(lo - 0.01, lo, hi, mid)).toBeCloseTo(-1 - 0.01 / (mid - lo), 9);
    expect(continuousJointAngle(hi + 3, lo, hi, mid)).toBe(JOINT_INPUT_CLAMP);
  });

  it('the control loop gives each controller that takes over a fresh heading frame', () => {
    const world = new SpiderWorld(ammo, {});
    try {
      world.reset(0);
      world.prepare();
      const seenBy: Record<string, number[]> = { a: [], b: [] };
      // Phenomes that spin the spider (trochanters swung) and record the heading input they see.
      const spin = (name: string): Phenome => ({ tick: (inp, out) => { seenBy[name].push(inp[2]); out.fill(0); for (let j = 48; j < 56; j++) out[j] = j < 52 ? 1 : -1; } });
      const a = spin('a'), b = spin('b');
      const loop = new ControlLoop();
      const q = (): number => { const p = world.poses; const s = world.model.sternum * 7; const e = [0, 0, 0]; eulerAngles(p[s + 3], p[s + 4], p[s + 5], p[s + 6], e); return e[2]; };
      for (let t = 0; t < 120; t++) loop.tick(world, a, 'steady');
      const headingAtSwitch = q();
      for (let t = 0; t < 30; t++) loop.tick(world, b, 'steady');
      expect(seenBy.a[0]).toBe(0);
      expect(seenBy.b[0]).toBe(0); // b's frame starts where the spider faced when b took over
      expect(Math.abs(headingAtSwitch)).toBeGreaterThan(0); // it did move
      const back = seenBy.a.length;
      loop.tick(world, a, 'steady');
      expect(seenBy.a.length).toBe(back + 1);
      expect(seenBy.a[back]).toBe(0); // and a switch back to a starts afresh too
    } finally {
      world.dispose();
    }
  });
});

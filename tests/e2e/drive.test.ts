/**
 * A person driving the page: a random key schedule (seeded, uneven holds of 0.5-6 s, 36 s) typed
 * on the keyboard, the live worker stepped tick by tick between the keys, against `arachne
 * drive`'s own playing of the same schedule in Node (the same DriveSession, controllers and
 * physics). Checks: the page's per-tick speeds equal Node's bit for bit, W moves the spider, S
 * stops it, and the HUD's fall state is the world's at every key: "fallen" only while it is down,
 * and once it is up again "upright" with the count of falls `arachne drive` counts.
 *
 * With the default set (since session 23: the handover walker, S running the brake stander, A and D
 * steering the walker instead of running turners, the walker's clock set as W takes over from the
 * stand or from the rest pose the session starts in, in the page as in Node) the spider never falls on this schedule, so
 * that is asserted; nor did session 7's set, while the session-4 set fell at 3.0 s and the
 * session-3 set at 22.1 s.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { RUN_E2E, mean, openApp, simState, startHarness, waitSimTime, type Harness } from './harness.js';
import { Rng } from '../../src/core/rng.js';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';
import { POSE_FLOATS, SpiderWorld } from '../../src/sim/world.js';
import { DriveSession, drivePhysics, playSchedule } from '../../src/evolve/drive/drive-session.js';
import { sessionMetrics } from '../../src/evolve/drive/drive-metrics.js';
import { KEY_CONTROLLER, randomSchedule, scheduleText } from '../../src/evolve/drive/drive-schedule.js';
import { DEFAULT_SET, readSet, setControllers } from '../../src/cli/drive.js';

const SEED = 4;
const HZ = 60;
const PREP = 61;
let h: Harness;

describe.runIf(RUN_E2E)('driving the page with a random key schedule', () => {
  beforeAll(async () => { h = await startHarness(); }, 180_000);
  afterAll(async () => { await h?.close(); });

  it('mirrors arachne drive tick for tick: no fall, W walks, S stops, the HUD shows the fall state', async () => {
    const holds = randomSchedule(new Rng(SEED), 36, [0.5, 6]);
    // Node: the CLI's code path on the default set.
    const set = readSet(DEFAULT_SET);
    const { list, physics, transitions, steering } = set;
    expect(set.rest).toEqual([]);
    const world = new SpiderWorld(await loadAmmoNode(), drivePhysics(list, physics));
    const node = playSchedule(new DriveSession(world, setControllers(set, world.model), transitions, steering), holds, SEED);
    const p = world.poses;
    const s = world.model.sternum * POSE_FLOATS;
    const nodeEnd = { x: p[s], z: p[s + 2] };
    world.dispose();

    // The page: paused, a fresh world through its preparation, then each key at its first tick.
    const { page, errors } = await openApp(h);
    // The Drive tab lists the default set's steered turns (the A and D keys below steer the walker).
    const bridges = await page.locator('[data-testid=bridges]').textContent();
    expect(bridges).toContain('turn_left steers walk at 1 rad/s');
    expect(bridges).toContain('turn_right steers walk at 1 rad/s');
    expect(bridges).toContain('stand > walk via rest 0.0167 s, clock at phase 0.1');
    expect(bridges).toContain('rest > walk via stand 0.0167 s, clock at phase 0.1');
    // The stand slot runs the brake stander: the library's slot list says so.
    expect(await page.locator('select[data-slot=stand] option:checked').textContent()).toBe('Arachne stander, brake (generation 52) [stop_after_walk]');
    const api = 'window.__arachne.parts.live.api';
    await page.evaluate(`(async () => { await ${api}.setPaused(true); await window.__arachne.parts.live.refresh(${api}.reset(${SEED})); await ${api}.step(${PREP}); })()`);
    await waitSimTime(page, PREP / HZ - 1e-6);
    const start = await simState(page);
    const hud = page.locator('#hud .row', { hasText: 'state' }).locator('b');
    const at: { key: string; start: number; end: number; x: number; z: number; fell: boolean; down: boolean; falls: number; hud: string }[] = [];
    let tick = 0;
    let elapsed = 0;
    for (const hold of holds) {
      if (hold.key !== 'none') {
        await page.keyboard.press(hold.key.toLowerCase());
        const want = KEY_CONTROLLER[hold.key];
        // (A bridged switch runs its via first: the key's controller is the requested one.)
        await page.waitForFunction((n) => (window as any).__arachne.parts.live.status.requested === n, want);
      }
      elapsed += hold.seconds;
      const end = Math.round(elapsed * HZ);
      await page.evaluate(`${api}.step(${end - tick})`);
      await waitSimTime(page, (PREP + end) / HZ - 1e-6);
      const st = await simState(page) as Awaited<ReturnType<typeof simState>> & { fell: boolean; down: boolean; falls: number };
      at.push({ key: hold.key, start: tick, end, x: st.x, z: st.z, fell: st.fell, down: st.down, falls: st.falls, hud: (await hud.textContent()) ?? '' });
      tick = end;
    }
    const trace = await page.evaluate(() => (window as any).__arachne.trace(0)) as { speed: number[] };
    console.log(`drive e2e: ${scheduleText(holds)}; Node: fell at ${node.fellAt?.toFixed(2) ?? 'never'} s`);

    // One code path: the page's speeds are Node's, rounded to the frames' float32.
    expect(trace.speed.length).toBe(PREP + tick);
    const pageSpeeds = trace.speed.slice(PREP);
    expect(pageSpeeds).toEqual(node.trace.speed.map(Math.fround));
    expect(at[at.length - 1].x).toBe(nodeEnd.x);
    expect(at[at.length - 1].z).toBe(nodeEnd.z);

    // No fall, in Node or on the page, at any key.
    expect(node.fellAt).toBeNull();
    for (const a of at) expect(a.fell).toBe(false);
    // W from rest moves the spider; the stand that follows stops it (under 0.1, the paper's threshold) within
    // its 5 s. (Issue 9's target, below 0.1 within 1 s at the 95th percentile, is not met yet.)
    expect(holds.slice(0, 3).map((x) => x.key)).toEqual(['W', 'S', 'S']); // seed 4's schedule begins so
    expect(Math.hypot(at[0].x - start.x, at[0].z - start.z)).toBeGreaterThan(1);
    const lastSecond = (endTick: number) => mean(pageSpeeds.slice(endTick - HZ, endTick));
    expect(lastSecond(at[0].end)).toBeGreaterThan(0.5);
    console.log(`drive e2e: last second of W ${lastSecond(at[0].end).toFixed(2)} units/s, of the stand ${lastSecond(at[2].end).toFixed(2)}`);
    expect(lastSecond(at[2].end)).toBeLessThan(0.1);

    // The HUD's fall state is the world's at every key, and matches Node's: down now, and the falls so far.
    for (const a of at) {
      expect(a.fell).toBe(node.fellAt !== null && node.fellAt <= a.end / HZ + 1e-9);
      expect(a.down).toBe(node.trace.down[a.end - 1]);
      const sofar = { ...node.trace, active: node.trace.active.slice(0, a.end), speed: node.trace.speed.slice(0, a.end), heading: node.trace.heading.slice(0, a.end), down: node.trace.down.slice(0, a.end) };
      expect(a.falls).toBe(sessionMetrics(sofar).falls);
      const count = a.falls > 0 ? ` (${a.falls} fall${a.falls > 1 ? 's' : ''})` : '';
      expect(a.hud).toBe(a.down ? 'fallen' : `upright${count}`);
    }
    expect(errors).toEqual([]);
    await page.close();
  });
});


/**
 * The "Turners from a stand" set on the page (issue 9, session 11; steering "when": "moving"): D
 * from the rest pose runs the right turner (the left one's mirror image, its own task); W walks;
 * A while walking steers the walker (the key shows turn_left, the task is the walker's) instead of
 * handing over to the left turner; S, then A, runs the left turner again. In real time.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { RUN_E2E, openApp, type Harness, startHarness } from './harness.js';

let h: Harness;

describe.runIf(RUN_E2E)('the turners-from-a-stand set on the page', () => {
  beforeAll(async () => { h = await startHarness(); }, 180_000);
  afterAll(async () => { await h?.close(); });

  it('D from rest runs the turner; A while walking steers the walker; A from a stand the turner', async () => {
    const { page, errors } = await openApp(h);
    const select = page.locator('.lil-gui .lil-controller', { hasText: 'controller set' }).locator('select');
    await select.selectOption({ label: 'Turners from a stand' });
    await page.waitForFunction(() => (window as any).__arachne.parts.live.status.controllers.includes('turn_right'), null, { timeout: 30_000 });
    // Choosing fires more than one load (the select's input and change events): drive once the world stops restarting.
    const epoch = () => page.evaluate(() => (window as any).__arachne.parts.live.status.epoch as number);
    for (let last = -1, now = await epoch(); now !== last; last = now, await page.waitForTimeout(1500), now = await epoch());
    await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur()); // keys typed into the select are not driving
    const status = (want: Record<string, string>, timeout = 30_000) => page.waitForFunction((w) => {
      const s = (window as any).__arachne.parts.live.status;
      return Object.entries(w).every(([k, v]) => s[k] === v);
    }, want, { timeout });
    // A key press the page takes while a late load of the set is still arriving is undone by that load (it
    // restarts at rest, as a person would see): under a loaded machine, press again until the request shows.
    const press = async (key: string, want: Record<string, string>) => {
      for (let i = 0; ; i++) {
        await page.keyboard.press(key);
        try { return await status(want, 10_000); } catch (err) { if (i === 5) throw err; }
      }
    };
    await press('d', { requested: 'turn_right', task: 'turn_right' });
    await page.waitForTimeout(1500);
    await press('w', { requested: 'walk' });
    await page.waitForFunction(() => (window as any).__arachne.parts.live.status.active === 'walk', null, { timeout: 60_000 });
    // The walker steered, not the left turner: the walker's task runs under the turn_left key.
    await press('a', { requested: 'turn_left', active: 'turn_left', task: 'walk_after_stand' });
    await press('s', { requested: 'stand', active: 'stand' });
    await press('a', { requested: 'turn_left' });
    await page.waitForFunction(() => (window as any).__arachne.parts.live.status.active === 'turn_left', null, { timeout: 60_000 });
    // A key already requested changes nothing, but refreshes the status: the turner's task.
    await press('a', { active: 'turn_left', task: 'turn_left' });
    expect(await page.evaluate(() => (window as any).__arachne.parts.live.status.controllers)).not.toContain('turn_left:steered');
    expect(errors).toEqual([]);
    await page.close();
  }, 300_000);
});

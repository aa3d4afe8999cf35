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
    const status = (want: Record<string, string>) => page.waitForFunction((w) => {
      const s = (window as any).__arachne.parts.live.status;
      return Object.entries(w).every(([k, v]) => s[k] === v);
    }, want, { timeout: 30_000 });
    await page.keyboard.press('d');
    await status({ requested: 'turn_right', task: 'turn_right' });
    await page.waitForTimeout(1500);
    await page.keyboard.press('w');
    await status({ requested: 'walk' });
    await page.waitForFunction(() => (window as any).__arachne.parts.live.status.active === 'walk', null, { timeout: 30_000 });
    await page.keyboard.press('a');
    // The walker steered, not the left turner: the walker's task runs under the turn_left key.
    await status({ requested: 'turn_left', active: 'turn_left', task: 'walk_after_stand' });
    await page.keyboard.press('s');
    await status({ requested: 'stand', active: 'stand' });
    await page.keyboard.press('a');
    await status({ requested: 'turn_left' });
    await page.waitForFunction(() => (window as any).__arachne.parts.live.status.active === 'turn_left', null, { timeout: 30_000 });
    await page.keyboard.press('a'); // a key already requested changes nothing, but refreshes the status: the turner's task
    await status({ active: 'turn_left', task: 'turn_left' });
    expect(await page.evaluate(() => (window as any).__arachne.parts.live.status.controllers)).not.toContain('turn_left:steered');
    expect(errors).toEqual([]);
    await page.close();
  });
});

/**
 * The paper's champions on the page (issue 13): choosing the "The paper's champions" controller
 * set loads the imported walker and stander in the walker's recorded physics (the original's
 * insertion order, no fall termination). W then walks as `arachne replay` says it does (>= 15 units
 * in 10 s from the first control tick), and the HUD says "touching", never "fallen", when its belly
 * meets the ground.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { RUN_E2E, openApp, simState, startHarness, waitSimTime, type Harness } from './harness.js';

let h: Harness;

describe.runIf(RUN_E2E)("the paper's champions on the page", () => {
  beforeAll(async () => { h = await startHarness(); }, 180_000);
  afterAll(async () => { await h?.close(); });

  it('W walks the original walker at least 15 units in 10 s; vital contact shows as "touching"', async () => {
    const { page, errors } = await openApp(h);
    const select = page.locator('.lil-gui .lil-controller', { hasText: 'controller set' }).locator('select');
    await select.selectOption({ label: "The paper's champions" });
    await page.waitForFunction(() => {
      const s = (window as any).__arachne.sim();
      return s && s.controllers.includes('walk') && !s.controllers.includes('turn_left');
    }, null, { timeout: 30_000 });
    const st = await simState(page);
    expect(st.controllers).toEqual(expect.arrayContaining(['walk', 'stand']));
    const api = 'window.__arachne.parts.live.api';
    await page.evaluate(`(async () => { await ${api}.setPaused(true); await window.__arachne.parts.live.refresh(${api}.reset(1)); await ${api}.step(61); })()`);
    const prepEnd = 61 / 60;
    await page.waitForFunction((t) => Math.abs(((window as any).__arachne.sim()?.time ?? 0) - t) < 1e-6, prepEnd);
    const start = await simState(page);
    await page.keyboard.press('w');
    await page.waitForFunction(() => (window as any).__arachne.parts.live.status.active === 'walk');
    // 10 s in 1 s steps, reading the HUD after each.
    const states: string[] = [];
    for (let k = 1; k <= 10; k++) {
      await page.evaluate(`${api}.step(60)`);
      await waitSimTime(page, prepEnd + k - 1e-6);
      states.push(await page.locator('#hud .row', { hasText: 'state' }).locator('b').innerText());
    }
    const end = await simState(page);
    console.log(`paper's walker on the page: ${(end.z - start.z).toFixed(2)} units in 10 s; HUD ${states.join(' ')}`);
    expect(end.z - start.z).toBeGreaterThanOrEqual(15);
    expect(states).not.toContain('fallen');
    expect(states).toContain('touching');
    expect(errors).toEqual([]);
    await page.close();
  });
});

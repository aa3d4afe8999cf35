/**
 * Training in the page, end to end: a tiny population evaluated in the
 * browser's workers and charted; the checkpoint in IndexedDB resuming a run
 * after a reload exactly where it stopped; stop terminating a run at once.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { RUN_E2E, openApp, startHarness, type Harness } from './harness.js';

let h: Harness;

const TINY = { task: 'walk', populationSize: 6, seconds: 2, workers: 1 };
/** Bound on any main-thread long task while a generation trains (measured: at most 915 ms; see the test). */
const LONGEST_MAIN_THREAD_TASK_MS = 2000;

describe.runIf(RUN_E2E)('training in Chromium', () => {
  beforeAll(async () => { h = await startHarness(); }, 180_000);
  afterAll(async () => { await h?.close(); });

  it('trains a generation of a tiny population in the workers and charts it', async () => {
    const { page, errors } = await openApp(h);
    await page.evaluate(() => {
      (window as any).__longTasks = [];
      new PerformanceObserver((l) => { for (const e of l.getEntries()) (window as any).__longTasks.push(e.duration); }).observe({ entryTypes: ['longtask'] });
    });
    await page.click('button[data-tab=train]');
    await page.evaluate((s) => (window as any).__arachne.parts.train.start({ ...s, generations: 1 }), TINY);
    await page.waitForFunction(() => (window as any).__arachne.training().state === 'done', null, { timeout: 120_000, polling: 250 });
    const t = await page.evaluate(() => (window as any).__arachne.training());
    expect(t.generations).toBe(1);
    expect(t.charted).toBe(1);
    expect(t.best[0]).toBeGreaterThanOrEqual(0);
    expect(await page.locator('#fitness-chart canvas').count()).toBe(1);
    expect(await page.locator('[data-bar=run]').textContent()).toMatch(/1\/1 generations/);
    // The champion joined the library and plays live.
    const lib = await page.evaluate(() => (window as any).__arachne.library());
    expect(lib.some((e: { source: string }) => e.source === 'trained')).toBe(true);
    // The generation is evaluated in the workers: the main thread only draws and charts. Its long
    // tasks here are SwiftShader frames of the live view, one every ~150 ms; measured on this 2-core
    // machine: 75-440 ms with this file alone, longest 564-915 ms with other e2e files and other
    // work beside it; the bound leaves about 2x for a loaded CI machine. It catches the main thread
    // blocked for seconds (one 2 s evaluation takes 120-400 ms in Node, so this generation's six run
    // there in one go would come near or past it), not a slow frame.
    const longTasks: number[] = await page.evaluate(() => (window as any).__longTasks);
    console.log(`training: main-thread long tasks ${longTasks.length}, longest ${Math.round(Math.max(0, ...longTasks))} ms`);
    expect(Math.max(0, ...longTasks)).toBeLessThan(LONGEST_MAIN_THREAD_TASK_MS);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('resumes a run from its IndexedDB checkpoint after a reload', async () => {
    const { page, errors } = await openApp(h);
    // Not awaited in the page: start() resolves only when the run ends.
    await page.evaluate((s) => { void (window as any).__arachne.parts.train.start({ ...s, generations: 2 }); }, TINY);
    await page.waitForFunction(() => (window as any).__arachne.training().state === 'running', null, { timeout: 60_000, polling: 50 });
    // Pause during generation 0: the run stops after it, with the checkpoint
    // saved at generation 1 of 2. (Reloading while generation 1 ran raced its
    // end: a fast machine finished the run and saved "2 of 2", so no resume.)
    await page.evaluate(() => (window as any).__arachne.parts.train.session.pause());
    await page.waitForFunction(() => (window as any).__arachne.training().state === 'paused', null, { timeout: 120_000, polling: 100 });
    const first = await page.evaluate(() => (window as any).__arachne.training());
    expect(first.generations).toBe(1);
    await page.reload();
    await page.waitForFunction(() => (window as any).__arachne?.ready, null, { timeout: 60_000 });
    await page.click('button[data-tab=train]');
    const resume = page.locator('button[data-action=resume-saved]');
    await resume.waitFor({ timeout: 30_000 });
    expect(await page.locator('#panel-train').textContent()).toMatch(/saved at generation 1 of 2/);
    await resume.click();
    await page.waitForFunction(() => (window as any).__arachne.training().state === 'done', null, { timeout: 120_000, polling: 250 });
    const t = await page.evaluate(() => (window as any).__arachne.training());
    expect(t.best.length).toBe(2);
    expect(t.best[0]).toBe(first.best[0]); // the record of generation 0 came back from the checkpoint unchanged
    expect(t.charted).toBe(2);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('stop ends a run at once and the buttons follow the state', async () => {
    const { page, errors } = await openApp(h);
    await page.evaluate((s) => { void (window as any).__arachne.parts.train.start({ ...s, generations: 50 }); }, TINY);
    await page.waitForFunction(() => (window as any).__arachne.training().state === 'running');
    await page.evaluate(() => (window as any).__arachne.parts.train.session.stop());
    await page.waitForFunction(() => (window as any).__arachne.training().state === 'stopped');
    expect(await page.locator('#train-state').getAttribute('data-state')).toBe('stopped');
    expect(errors).toEqual([]);
    await page.close();
  });
});

/**
 * Shared set-up for the browser tests: one build per test run (global-setup.ts),
 * one static server and one Chromium per test file; each page collects its
 * console errors and uncaught exceptions so every test can assert there were none.
 */
import type { Page } from 'playwright-core';
import { builtDist, serve } from './server.js';
import { findChromium, launchBrowser, type LaunchedBrowser } from './browser.js';

export interface Harness {
  url: string;
  browser: LaunchedBrowser;
  close(): Promise<void>;
}

/**
 * Whether to run the browser tests. With no Chromium they fail loudly (a clean CI machine must not
 * pass by skipping them), unless ARACHNE_SKIP_E2E=1 asks to leave them out.
 */
export const SKIP_E2E = process.env.ARACHNE_SKIP_E2E === '1';
export const HAVE_BROWSER = findChromium() !== null;
export const RUN_E2E = !SKIP_E2E;
export const NO_BROWSER_MESSAGE = 'no Chrome/Chromium found for the e2e tests: install chromium (Debian: apt-get install chromium), set ARACHNE_CHROMIUM=/path/to/chrome, or set ARACHNE_SKIP_E2E=1 to skip them';

export async function startHarness(): Promise<Harness> {
  if (!HAVE_BROWSER) throw new Error(NO_BROWSER_MESSAGE);
  const server = await serve(builtDist());
  const browser = await launchBrowser();
  return {
    url: server.url,
    browser,
    async close() {
      await browser.close();
      await server.close();
    },
  };
}

export interface OpenedPage {
  page: Page;
  errors: string[];
}

/** Opens the page (optionally with a hash) and waits until the live world runs with its controllers. */
export async function openApp(h: Harness, hash = ''): Promise<OpenedPage> {
  const page = await h.browser.context.newPage();
  const errors: string[] = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(`uncaught: ${e.message}`));
  await page.goto(h.url + hash);
  await page.waitForFunction(() => {
    const a = (window as unknown as { __arachne?: { ready: boolean; sim(): { controllers: string[] } | null } }).__arachne;
    return !!a?.ready && (a.sim()?.controllers.length ?? 0) > 0;
  }, null, { timeout: 60_000 });
  return { page, errors };
}

/** Waits until the simulation's own clock reaches `t` seconds. */
export async function waitSimTime(page: Page, t: number, timeout = 60_000): Promise<void> {
  await page.waitForFunction((target) => ((window as any).__arachne.sim()?.time ?? 0) >= target, t, { timeout, polling: 50 });
}

export async function simState(page: Page): Promise<{ time: number; x: number; z: number; heading: number; speed: number; active: string; controllers: string[] }> {
  return page.evaluate(() => (window as any).__arachne.sim());
}

export function mean(xs: readonly number[]): number {
  return xs.reduce((a, b) => a + b, 0) / Math.max(1, xs.length);
}

// Plays the built page as a person does (the brief: minutes of W/S/A/D at uneven timings): holds of
// W, S, A, D or no key, 0.5-12 s each, drawn from a seed, pressed on the real keyboard of a headless
// Chromium. Prints one line per hold (key, seconds, distance, falls so far, the controller running at
// its end) and a JSON summary: falls, page errors, simulated against wall seconds.
//   npx vite build && npx vite preview --host 127.0.0.1 --port 4180 --strictPort &
//   npx tsx scripts/play-page.mts http://127.0.0.1:4180/ [--minutes 3] [--seed 1]
import { parseArgs } from 'node:util';
import { launchBrowser } from '../tests/e2e/browser.js';
import { Rng } from '../src/core/rng.js';

const { values, positionals } = parseArgs({ allowPositionals: true, options: { minutes: { type: 'string', default: '3' }, seed: { type: 'string', default: '1' } } });
const url = positionals[0];
if (!url) throw new Error('usage: play-page.mts URL [--minutes M] [--seed S]');
const minutes = Number(values.minutes);
const rng = new Rng(Number(values.seed));

type Sim = { time: number; x: number; z: number; speed: number; active: string; falls: number; fell: boolean };
const browser = await launchBrowser();
const errors: string[] = [];
try {
  const page = await browser.context.newPage();
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(() => (window as unknown as { __arachne?: { sim(): unknown } }).__arachne?.sim() != null, undefined, { timeout: 60_000 });
  const sim = (): Promise<Sim> => page.evaluate(() => (window as unknown as { __arachne: { sim(): Sim } }).__arachne.sim());
  await page.locator('canvas').first().click();
  const start = await sim();
  const wall0 = Date.now();
  const keys = ['w', 's', 'a', 'd', ''] as const;
  const holds: { key: string; seconds: number; distance: number; falls: number; active: string }[] = [];
  while (Date.now() - wall0 < minutes * 60_000) {
    const key = keys[rng.int(keys.length)];
    const seconds = Math.round(rng.uniform(0.5, 12) * 10) / 10;
    const before = await sim();
    if (key) await page.keyboard.down(key);
    await page.waitForTimeout(seconds * 1000);
    if (key) await page.keyboard.up(key);
    const after = await sim();
    const hold = { key: key || 'none', seconds, distance: Math.hypot(after.x - before.x, after.z - before.z), falls: after.falls, active: after.active };
    holds.push(hold);
    console.log(`${hold.key.padEnd(4)} ${seconds.toFixed(1).padStart(5)} s  moved ${hold.distance.toFixed(2).padStart(6)}  falls ${hold.falls}  running ${hold.active}`);
  }
  const end = await sim();
  console.log(JSON.stringify({
    url, seed: Number(values.seed), holds: holds.length, falls: end.falls - start.falls,
    sim_seconds: Math.round((end.time - start.time) * 10) / 10, wall_seconds: Math.round((Date.now() - wall0) / 100) / 10, page_errors: errors,
  }));
} finally {
  await browser.close();
}

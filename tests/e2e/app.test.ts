/**
 * The page, end to end, in Debian's Chromium (headless, SwiftShader WebGL):
 * boot, driving a shipped genome with the keyboard (and the automatic
 * experiment), the insight drawings, and the genome library's download / upload / share / hostile-file
 * paths. Judged from the simulation's own numbers (window.__arachne), not timers.
 */
import { readFileSync, writeFileSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { deflateSync, strToU8 } from 'fflate';
import { RUN_E2E, mean, openApp, simState, startHarness, waitSimTime, type Harness } from './harness.js';

const WALKER = 'shipped:original-walker.json';
let h: Harness;

describe.runIf(RUN_E2E)('the page in Chromium', () => {
  beforeAll(async () => { h = await startHarness(); }, 180_000);
  afterAll(async () => { await h?.close(); });

  it('boots with no console errors and draws the spider', async () => {
    const { page, errors } = await openApp(h);
    await waitSimTime(page, 1.5);
    const s = await page.evaluate(() => (window as any).__arachne.sample());
    expect(s.width).toBeGreaterThan(100);
    // Not blank: a good share of pixels differ from the corner, in many colours (spider, shadow, grid).
    expect(s.nonBackground).toBeGreaterThan(0.05);
    expect(s.colours).toBeGreaterThan(50);
    const st = await simState(page);
    expect(st.active).toBe('rest');
    expect(st.controllers).toEqual(expect.arrayContaining(['walk', 'stand']));
    expect(errors).toEqual([]);
    await page.close();
  });

  it('the live worker refuses bad API arguments with a clear error, changing nothing', async () => {
    const { page, errors } = await openApp(h);
    const api = 'window.__arachne.parts.live.api';
    await page.evaluate(`(async () => { await ${api}.setPaused(true); await window.__arachne.parts.live.refresh(${api}.reset(1)); await ${api}.step(61); })()`);
    await waitSimTime(page, 61 / 60 - 1e-6);
    const before = await page.evaluate(`${api}.status()`);
    const t0 = (await simState(page)).time;
    const calls = ['setSpeed(-1)', 'setSpeed(NaN)', 'step(1e9)', 'step(-1)', 'reset(-5)', 'reset(1.5)', "setAuto(['walk', 'stand'], 0)", "use('')",
      "setPaused('yes')", 'evaluate({}, 0, 1, false)', "load([{ name: 'walk', file: {} }])"];
    const answers = await page.evaluate(`(async () => {
      const out = [];
      for (const c of ${JSON.stringify(calls)}) {
        try { await new Function('api', 'return api.' + c)(${api}); out.push('resolved'); } catch (e) { out.push(String(e && e.message)); }
      }
      return out;
    })()`) as string[];
    const want = [/setSpeed\(x\): speed must be a number in \(0, 1000\] or Infinity \(got -1\)/, /setSpeed\(x\): .*\(got NaN\)/,
      /step\(n\): ticks must be a whole number in \[0, 36000\] \(got 1000000000\)/, /step\(n\): ticks/, /reset\(seed\): seed must be a whole number/,
      /reset\(seed\)/, /setAuto\(period\): period must be in \[0\.1, 3600\] s/, /use\(name\): a controller name must not be empty/,
      /setPaused\(p\): expected true or false/, /evaluate\(seconds\): seconds must be in \(0, 3600\]/, /genome file/];
    answers.forEach((a, i) => expect(a, calls[i]).toMatch(want[i]));
    // Nothing changed: same world (epoch), controllers, active one, no experiment running, still paused at the same time.
    expect(await page.evaluate(`${api}.status()`)).toEqual(before);
    await page.waitForTimeout(200);
    expect((await simState(page)).time).toBe(t0);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('steers with the shipped turning controllers: A turns left, D turns right', async () => {
    const { page, errors } = await openApp(h);
    expect((await simState(page)).controllers).toEqual(expect.arrayContaining(['turn_left', 'turn_right']));
    const api = 'window.__arachne.parts.live.api';
    const turned: Record<string, number> = {};
    for (const [key, slot] of [['a', 'turn_left'], ['d', 'turn_right']] as const) {
      // As an episode starts: a fresh world through its preparation, the key at the first control tick, 360 ticks.
      await page.evaluate(`(async () => { await ${api}.setPaused(true); await window.__arachne.parts.live.refresh(${api}.reset(1)); await ${api}.step(61); })()`);
      await waitSimTime(page, 61 / 60 - 1e-6);
      const before = await simState(page);
      await page.keyboard.down(key);
      await page.waitForFunction((s) => (window as any).__arachne.parts.live.status.requested === s, slot);
      let heading = before.heading;
      let total = 0;
      for (let k = 0; k < 12; k++) { // unwrapped in 0.5 s steps (a turn of less than pi each)
        await page.evaluate(`${api}.step(30)`);
        await waitSimTime(page, 61 / 60 + (k + 1) / 2 - 1e-6);
        const now = (await simState(page)).heading;
        let d = now - heading;
        if (d > Math.PI) d -= 2 * Math.PI; else if (d < -Math.PI) d += 2 * Math.PI;
        total += d;
        heading = now;
      }
      await page.keyboard.up(key);
      turned[slot] = total;
    }
    console.log(`steer: A turned ${turned.turn_left.toFixed(2)} rad, D ${turned.turn_right.toFixed(2)} rad in 6 s`);
    expect(turned.turn_left).toBeGreaterThan(0.3);
    expect(turned.turn_right).toBeLessThan(-0.3);
    expect(errors).toEqual([]);
  });

  it('drives a shipped genome: holding W walks forward, S slows it down', async () => {
    const { page, errors } = await openApp(h);
    // Deterministic: paused, a fresh world through its 61 preparation ticks, then W at the first control
    // tick (as an episode starts), and exactly 240 ticks (4 s) stepped by the worker; then S and 240 more.
    const api = 'window.__arachne.parts.live.api';
    await page.evaluate(`(async () => { await ${api}.setPaused(true); await window.__arachne.parts.live.refresh(${api}.reset(1)); await ${api}.step(61); })()`);
    const prepEnd = 61 / 60;
    await page.waitForFunction((t) => Math.abs(((window as any).__arachne.sim()?.time ?? 0) - t) < 1e-6, prepEnd);
    const start = await simState(page);
    await page.keyboard.down('w');
    // (W from the rest pose is bridged: one tick of the stand slot, then the walker; the key's controller is the requested one.)
    await page.waitForFunction(() => (window as any).__arachne.parts.live.status.requested === 'walk');
    await page.evaluate(`${api}.step(240)`);
    await waitSimTime(page, prepEnd + 4 - 1e-6);
    await page.keyboard.up('w');
    const walked = await simState(page);
    expect(walked.active).toBe('walk');
    const walkTrace = await page.evaluate((t) => (window as any).__arachne.trace(t), prepEnd + 2);
    await page.keyboard.press('s');
    await page.waitForFunction(() => (window as any).__arachne.parts.live.status.active === 'stand');
    await page.evaluate(`${api}.step(240)`);
    const stopAt = prepEnd + 4;
    await waitSimTime(page, stopAt + 4 - 1e-6);
    const standTrace = await page.evaluate((t) => (window as any).__arachne.trace(t), stopAt + 2);
    const forward = walked.z - start.z;
    console.log(`drive: ${forward.toFixed(2)} forward in 4 s; mean speed walking ${mean(walkTrace.speed).toFixed(2)}, standing ${mean(standTrace.speed).toFixed(2)}`);
    expect(forward).toBeGreaterThan(0.3);
    expect(mean(standTrace.speed)).toBeLessThan(0.5 * mean(walkTrace.speed));
    // The response table listed both switches.
    expect(await page.locator('#response-table tr[data-to=walk]').count()).toBeGreaterThan(0);
    expect(await page.locator('#response-table tr[data-to=stand]').count()).toBeGreaterThan(0);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('runs the automatic experiment: walk and stand alternate every 5 s of sim time', async () => {
    const { page, errors } = await openApp(h);
    await page.evaluate(() => (window as any).__arachne.parts.live.api.setSpeed(8));
    await waitSimTime(page, 1.5);
    const t0 = (await simState(page)).time;
    await page.click('button[data-action=auto]');
    // Three switches (walk, stand, walk) span 10 s of sim time; at 8x that is about 1.5 s of wall time.
    await page.waitForFunction((t) => (window as any).__arachne.parts.drive.meter.records.filter((r: any) => r.at >= t).length >= 3, t0, { timeout: 60_000 });
    const recs = await page.evaluate(() => (window as any).__arachne.parts.drive.meter.records.map((r: any) => ({ at: r.at, to: r.to, th: r.thresholds })));
    const auto = recs.filter((r: { at: number }) => r.at >= t0 - 1e-6);
    expect(auto.map((r: { to: string }) => r.to).slice(0, 3)).toEqual(['walk', 'stand', 'walk']);
    expect(auto[1].at - auto[0].at).toBeCloseTo(5, 1);
    expect(auto[2].at - auto[1].at).toBeCloseTo(5, 1);
    // Stand after walking: the thresholds are the paper's (< 1, < 0.1); walking from stand: (> 0.5, > 1.5).
    expect(auto[1].th.map((t: { threshold: object }) => t.threshold)).toEqual([{ below: 1 }, { below: 0.1 }]);
    expect(auto[2].th.map((t: { threshold: object }) => t.threshold)).toEqual([{ above: 0.5 }, { above: 1.5 }]);
    expect(await page.locator('#response-table tbody tr').count()).toBeGreaterThanOrEqual(3);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('draws the CPPN and the decoded substrate network of a genome', async () => {
    const { page, errors } = await openApp(h);
    await page.click('button[data-tab=insight]');
    await page.waitForFunction(() => (window as any).__arachne.parts.insight.drawnLinks > 0, null, { timeout: 30_000 });
    const links = await page.evaluate(() => (window as any).__arachne.parts.insight.drawnLinks);
    expect(links).toBeGreaterThan(100);
    expect(await page.locator('#fitness-terms').textContent()).toMatch(/fitness \(walk(_after_stand)?\)/);
    // The imported genome records no terms; evaluating it (in the live worker) breaks them out.
    await page.click('button[data-action=evaluate]');
    await page.waitForFunction(() => /lifespan/.test(document.getElementById('fitness-terms')?.textContent ?? ''), null, { timeout: 30_000 });
    expect(await page.locator('#fitness-terms').textContent()).toMatch(/progress/);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('download then upload gives the same genome', async () => {
    const { page, errors } = await openApp(h);
    await page.click('button[data-tab=genomes]');
    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.locator(`li[data-id="${WALKER}"] button`, { hasText: 'download' }).click(),
    ]);
    const dir = mkdtempSync(join(tmpdir(), 'arachne-dl-'));
    const path = join(dir, download.suggestedFilename());
    await download.saveAs(path);
    const before = await page.evaluate(() => (window as any).__arachne.library().length);
    await page.setInputFiles('#genome-upload', path);
    await page.waitForFunction((n) => (window as any).__arachne.library().length === n + 1, before);
    const saved = await page.evaluate(() => (window as any).__arachne.library().at(-1));
    expect(saved.source).toBe('saved');
    const [a, b] = await page.evaluate(async ([x, y]) => [await (window as any).__arachne.genomeText(x), await (window as any).__arachne.genomeText(y)], [WALKER, saved.id]);
    expect(b).toBe(a);
    expect(readFileSync(path, 'utf8')).toBe(a);
    // Saved in IndexedDB: still there after a reload.
    const again = await openApp(h);
    const ids = await again.page.evaluate(() => (window as any).__arachne.library().map((e: { id: string }) => e.id));
    expect(ids).toContain(saved.id);
    expect([...errors, ...again.errors]).toEqual([]);
    rmSync(dir, { recursive: true, force: true });
    await again.page.close();
    await page.close();
  });

  it('a share link opens the same genome', async () => {
    const { page } = await openApp(h);
    const url: string = await page.evaluate((id) => (window as any).__arachne.shareUrl(id), WALKER);
    const original: string = await page.evaluate((id) => (window as any).__arachne.genomeText(id), WALKER);
    expect(url).toContain('#genome=');
    const { page: other, errors } = await openApp(h, url.slice(url.indexOf('#')));
    const shared = await other.evaluate(() => (window as any).__arachne.library().find((e: { source: string }) => e.source === 'shared'));
    expect(shared?.task).toBe('walk');
    expect(await other.evaluate((id) => (window as any).__arachne.genomeText(id), shared.id)).toBe(original);
    expect(errors).toEqual([]);
    await other.close();
    await page.close();
  });

  it('a hostile file or link shows an error and leaves the library unchanged', async () => {
    const { page } = await openApp(h);
    const before = await page.evaluate(() => JSON.stringify((window as any).__arachne.library()));
    const dir = mkdtempSync(join(tmpdir(), 'arachne-bad-'));
    const genome = JSON.parse(readFileSync(new URL('../../public/genomes/original-walker.json', import.meta.url), 'utf8'));
    const files: Record<string, string> = {
      'proto.json': JSON.stringify({ ...genome, cppn: { ...genome.cppn } }).replace('"cppn":{', '"cppn":{"__proto__":{"polluted":1},'),
      'garbage.json': '{"format":"arachne-genome","version":1,"task":"walk","cppn":',
      'newer.json': JSON.stringify({ ...genome, version: 99 }),
      'nan.json': JSON.stringify(genome).replace(/"weight": ?-?[0-9.e-]+/, '"weight":"NaN"'),
    };
    for (const [name, text] of Object.entries(files)) writeFileSync(join(dir, name), text);
    await page.setInputFiles('#genome-upload', Object.keys(files).map((n) => join(dir, n)));
    await page.waitForFunction((n) => document.querySelectorAll('.toast.error').length >= n, Object.keys(files).length);
    const messages = await page.locator('.toast.error').allTextContents();
    expect(messages.join('\n')).toMatch(/proto\.json is not a usable genome file/);
    expect(messages.join('\n')).toMatch(/newer/i);
    expect(await page.evaluate(() => JSON.stringify((window as any).__arachne.library()))).toBe(before);
    // Prototype pollution is checked where it would happen: in the page, on its own Object.prototype.
    const pollution = () => ({
      onNewObject: typeof ({} as Record<string, unknown>).polluted,
      onPrototype: Object.prototype.hasOwnProperty.call(Object.prototype, 'polluted'),
    });
    expect(await page.evaluate(pollution)).toEqual({ onNewObject: 'undefined', onPrototype: false });
    // Drag and drop goes through the same door: a bad file is refused, a good one is added.
    const drop = (name: string, text: string) => page.evaluate(([n, t]) => {
      const dt = new DataTransfer();
      dt.items.add(new File([t], n, { type: 'application/json' }));
      window.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    }, [name, text]);
    const errorsBefore = await page.locator('.toast.error').count();
    await drop('dropped-bad.json', files['garbage.json']);
    await page.waitForFunction((n) => document.querySelectorAll('.toast.error').length > n, errorsBefore);
    expect(await page.evaluate(() => JSON.stringify((window as any).__arachne.library()))).toBe(before);
    await drop('dropped-good.json', JSON.stringify(genome));
    await page.waitForFunction((n) => (window as any).__arachne.library().length === n + 1, JSON.parse(before).length);
    // A damaged share link: an error, and the page runs on with its shipped genomes.
    const { page: bad } = await openApp(h, '#genome=AAAA$$not-base64');
    expect(await bad.locator('.toast.error').first().textContent()).toMatch(/share link cannot be opened/);
    const lib = await bad.evaluate(() => (window as any).__arachne.library());
    expect(lib.some((e: { source: string }) => e.source === 'shared')).toBe(false);
    await bad.close();
    // A well-formed link whose genome is hostile is refused by the same validation as a file.
    const evil = Buffer.from(deflateSync(strToU8(files['proto.json']))).toString('base64url');
    const { page: bad2 } = await openApp(h, `#genome=${evil}`);
    expect(await bad2.locator('.toast.error').first().textContent()).toMatch(/share link cannot be opened: genome file: .*__proto__/);
    expect((await bad2.evaluate(() => (window as any).__arachne.library())).some((e: { source: string }) => e.source === 'shared')).toBe(false);
    expect(await bad2.evaluate(pollution)).toEqual({ onNewObject: 'undefined', onPrototype: false });
    await bad2.close();
    await page.close();
    rmSync(dir, { recursive: true, force: true });
  });
});

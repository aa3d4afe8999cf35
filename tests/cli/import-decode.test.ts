import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { run as decodeRun } from '../../src/cli/decode.js';
import { run as importRun } from '../../src/cli/import-multineat.js';
import { ORIGINAL_DIR as CH } from '../fixtures/original.js';
import { multiNeatDecode, ulpDistance } from '../fixtures/multineat-dump.js';
const dir = mkdtempSync(join(tmpdir(), 'arachne-cli-'));

/** Runs a CLI entry point, collecting what it writes to stdout and stderr. */
async function capture(fn: () => Promise<number>): Promise<{ code: number; out: string; err: string }> {
  const out: string[] = [];
  const err: string[] = [];
  const o = process.stdout.write.bind(process.stdout);
  const e = process.stderr.write.bind(process.stderr);
  process.stdout.write = ((s: string) => { out.push(String(s)); return true; }) as typeof process.stdout.write;
  process.stderr.write = ((s: string) => { err.push(String(s)); return true; }) as typeof process.stderr.write;
  try {
    return { code: await fn(), out: out.join(''), err: err.join('') };
  } finally {
    process.stdout.write = o;
    process.stderr.write = e;
  }
}

async function importChampion(name: 'Walking' | 'Standing', task: 'walk' | 'stand'): Promise<string> {
  const out = join(dir, `${task}.json`);
  const r = await capture(() => importRun([`${CH}${name}Champion.genome`, '--substrate', `${CH}${name}Champion.substrate`,
    '--task', task, '--out', out, '--generation', task === 'walk' ? '285' : '272', '--created-at', '2026-01-01T00:00:00.000Z']));
  expect(r.code).toBe(0);
  return out;
}

describe('arachne import-multineat / decode', () => {
  it('reproduces the shipped champion files (apart from the creation time)', async () => {
    for (const [name, task, shipped] of [['Walking', 'walk', 'original-walker'], ['Standing', 'stand', 'original-stander']] as const) {
      const made = JSON.parse(readFileSync(await importChampion(name, task), 'utf8'));
      const ship = JSON.parse(readFileSync(`public/genomes/${shipped}.json`, 'utf8'));
      made.provenance.createdAt = ship.provenance.createdAt;
      expect(made).toEqual(ship);
      expect(made.params.sim).toMatchObject({ massPreset: 'original', motorGain: 1 });
    }
  });

  it("walker: --json gives MultiNEAT's 9,646 links, and --input the 56 outputs of one tick", async () => {
    // The expectation is PyPI MultiNEAT's own decode and tick of the original champion files
    // (tests/evolve/fixtures/multineat-0.12-links.json.gz), on the same inputs.
    const want = multiNeatDecode('walker');
    const file = await importChampion('Walking', 'walk');
    const inputs = Array.from({ length: 56 }, (_, i) => (i % 7) / 7 - 0.4);
    expect(inputs).toEqual(want.inputs);
    const r = await capture(() => decodeRun([file, '--json', `--input=${inputs.join(',')}`]));
    expect(r.code).toBe(0);
    const json = JSON.parse(r.out);
    expect(json.linkCount).toBe(9646);
    expect(json.links.length).toBe(9646);
    // Every link: source and target exactly, weight within 1 ulp (docs/RESULTS.md).
    expect(json.links.map((l: number[]) => [l[0], l[1]])).toEqual(want.links.map((l) => [l[0], l[1]]));
    expect(json.links.flatMap((l: number[], k: number) => (ulpDistance(l[2], want.links[k][2]) > 1 ? [k] : []))).toEqual([]);
    expect(json.minMargin).toBeGreaterThan(0.002);
    expect(json.outputs.length).toBe(56);
    json.outputs.forEach((o: number, k: number) => expect(Math.abs(o - want.outputs[k]), `output ${k}`).toBeLessThan(1e-13));
  });

  it('stander: only the tarsus joints receive links and move', async () => {
    const file = await importChampion('Standing', 'stand');
    const r = await capture(() => decodeRun([file, '--json', '--input', new Array(56).fill('0.3').join(',')]));
    const json = JSON.parse(r.out);
    const want = multiNeatDecode('stander');
    expect(json.links.map((l: number[]) => [l[0], l[1]])).toEqual(want.links.map((l) => [l[0], l[1]]));
    expect(json.links.every((l: number[], k: number) => ulpDistance(l[2], want.links[k][2]) <= 1)).toBe(true);
    const targets = new Set<number>(json.links.map((l: number[]) => l[1]));
    for (let slot = 16; slot < 56; slot++) {
      const tarsus = slot >= 32 && slot < 40;
      expect(targets.has(56 + slot)).toBe(tarsus);
      if (!tarsus) expect(json.outputs[slot]).toBe(0);
    }
  });

  it('reports usage and input errors with exit codes', async () => {
    expect((await capture(() => importRun(['x.genome', '--task', 'fly']))).code).toBe(2);
    expect((await capture(() => decodeRun([]))).code).toBe(2);
    const bad = await capture(() => decodeRun(['public/genomes/original-walker.json', '--input', '1,2,3']));
    expect(bad.code).toBe(1);
    expect(bad.err).toMatch(/--input needs 56/);
    const missing = await capture(() => decodeRun([join(dir, 'nope.json')]));
    expect(missing.code).toBe(1);
  });
});

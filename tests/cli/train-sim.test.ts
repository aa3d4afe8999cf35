/**
 * `arachne train` physics: new runs record TRAINING_SIM_PARAMS in their genome
 * files, `--sim` overrides them (validated, with the field named), and a file
 * written before (params.sim {}) still replays in its own, older physics.
 */
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { run as trainRun, simOverridesArg } from '../../src/cli/train.js';
import { run as replayRun } from '../../src/cli/replay.js';
import { TRAINING_SIM_PARAMS } from '../../src/sim/params.js';

const dir = mkdtempSync(join(tmpdir(), 'arachne-sim-'));
const base = ['--task', 'walk', '--population', '4', '--generations', '1', '--seconds', '0.25', '--workers', '1', '--quiet'];

async function silently(fn: () => Promise<number>): Promise<number> {
  const o = process.stdout.write.bind(process.stdout);
  const e = process.stderr.write.bind(process.stderr);
  process.stdout.write = (() => true) as typeof process.stdout.write;
  process.stderr.write = (() => true) as typeof process.stderr.write;
  try { return await fn(); } finally { process.stdout.write = o; process.stderr.write = e; }
}

describe('arachne train --sim', () => {
  it('parses key=value lists and rejects anything else', () => {
    expect(simOverridesArg('maxMotorVelocity=0,fallUpright=-1')).toEqual({ maxMotorVelocity: 0, fallUpright: -1 });
    expect(simOverridesArg('massPreset=original')).toEqual({ massPreset: 'original' });
    expect(() => simOverridesArg('maxMotorVelocity')).toThrow(/key=value/);
  });

  it('records the training physics, and --sim on top of it', async () => {
    const plain = join(dir, 'plain');
    expect(await silently(() => trainRun([...base, '--out', plain]))).toBe(0);
    const a = JSON.parse(readFileSync(join(plain, 'champion.json'), 'utf8'));
    expect(a.params.sim).toMatchObject(TRAINING_SIM_PARAMS);
    // replay --trace: one row per control tick of the candidate, the sternum starting near its rest height.
    const trace = join(plain, 'trace.csv');
    expect(await silently(() => replayRun([join(plain, 'champion.json'), '--seconds', '0.5', '--trace', trace]))).toBe(0);
    const rows = readFileSync(trace, 'utf8').trim().split('\n');
    expect(rows[0]).toBe('t,x,y,z,upright,fell');
    const fell = rows.slice(1).some((r) => r.endsWith(',1'));
    if (!fell) expect(rows).toHaveLength(1 + 30);
    const [, , y, , up] = rows[1].split(',').map(Number);
    expect(y).toBeGreaterThan(0.6);
    expect(up).toBeGreaterThan(0.9);
    const old = join(dir, 'old');
    expect(await silently(() => trainRun([...base, '--out', old, '--sim', 'maxMotorVelocity=0,fallUpright=-1']))).toBe(0);
    const b = JSON.parse(readFileSync(join(old, 'champion.json'), 'utf8'));
    expect(b.params.sim).toMatchObject({ maxMotorVelocity: 0, fallUpright: -1 });
  });

  it('names the bad field', async () => {
    await expect(trainRun([...base, '--out', join(dir, 'bad'), '--sim', 'fallUpright=3'])).rejects.toThrow(/sim\.fallUpright: 3 outside \[-1, 1\]/);
    await expect(trainRun([...base, '--out', join(dir, 'bad2'), '--sim', 'wings=2'])).rejects.toThrow(/sim\.wings: unknown parameter/);
  });
});

/**
 * `arachne train` physics: new runs record TRAINING_SIM_PARAMS in their genome
 * files, `--sim` overrides them (validated, with the field named), and a file
 * written before (params.sim {}) still replays in its own, older physics.
 */
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { run as trainRun, simOverridesArg } from '../../src/cli/train.js';
import { run as replayRun } from '../../src/cli/replay.js';
import { TRAINING_SIM_PARAMS, defaultSimParams } from '../../src/sim/params.js';
import { captured, silently } from './capture.js';

const dir = mkdtempSync(join(tmpdir(), 'arachne-sim-'));
const base = ['--task', 'walk', '--population', '4', '--generations', '1', '--seconds', '0.25', '--workers', '1', '--quiet'];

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
    const replayed = JSON.parse(await captured(() => replayRun([join(plain, 'champion.json'), '--seconds', '0.5', '--trace', trace, '--json'])));
    const rows = readFileSync(trace, 'utf8').trim().split('\n');
    expect(rows[0]).toBe('t,x,y,z,upright,fell');
    // The trace ends where the episode does: at the fall tick (the only row with fell = 1), else after 30 ticks.
    expect(rows).toHaveLength(1 + (replayed.fell ? Math.round(replayed.fell_at * 60) : 30));
    expect(rows.slice(1, -1).every((r) => r.endsWith(',0'))).toBe(true);
    expect(rows.at(-1)!.endsWith(replayed.fell ? ',1' : ',0')).toBe(true);
    const [t1, , y, , up] = rows[1].split(',').map(Number);
    expect(t1).toBeCloseTo(1 / 60, 4);
    expect(y).toBeGreaterThan(0.6);
    expect(up).toBeGreaterThan(0.9);
    // With falls switched off the same replay always runs all 30 ticks (a 0.25 s champion often falls sooner).
    const full = join(plain, 'trace-no-fall.csv');
    await captured(() => replayRun([join(plain, 'champion.json'), '--seconds', '0.5', '--trace', full, '--sim', 'fallRule=never', '--json']));
    const fullRows = readFileSync(full, 'utf8').trim().split('\n');
    expect(fullRows).toHaveLength(1 + 30);
    expect(fullRows.slice(1).every((r) => r.endsWith(',0'))).toBe(true);
    expect(fullRows.at(-1)!.split(',')[0]).toBe((30 / 60).toFixed(4));

    // A file written before the training physics (params.sim {}) replays in the defaults it was
    // trained in: exactly the run of the new file with those settings put back, not the new file's run.
    const before = join(plain, 'before.json');
    writeFileSync(before, JSON.stringify({ ...a, params: { ...a.params, sim: {} } }, null, 1));
    const replay = async (args: string[]): Promise<{ hash: string; fitness: number; distance: number }> => {
      const { hash, fitness, distance } = JSON.parse(await captured(() => replayRun([...args, '--seconds', '0.5', '--json'])));
      return { hash, fitness, distance };
    };
    const defaults = defaultSimParams();
    const restored = Object.keys(TRAINING_SIM_PARAMS).map((k) => `${k}=${defaults[k as keyof typeof defaults]}`).join(',');
    const old = await replay([before]);
    expect(old.hash).toMatch(/^[0-9a-f]{16}$/);
    expect(await replay([join(plain, 'champion.json'), '--sim', restored])).toEqual(old);
    expect((await replay([join(plain, 'champion.json')])).hash).not.toBe(old.hash);
    const oldDir = join(dir, 'old');
    expect(await silently(() => trainRun([...base, '--out', oldDir, '--sim', 'maxMotorVelocity=0,fallUpright=-1']))).toBe(0);
    const b = JSON.parse(readFileSync(join(oldDir, 'champion.json'), 'utf8'));
    expect(b.params.sim).toMatchObject({ maxMotorVelocity: 0, fallUpright: -1 });
  });

  it('names the bad field', async () => {
    await expect(trainRun([...base, '--out', join(dir, 'bad'), '--sim', 'fallUpright=3'])).rejects.toThrow(/sim\.fallUpright: 3 outside \[-1, 1\]/);
    await expect(trainRun([...base, '--out', join(dir, 'bad2'), '--sim', 'wings=2'])).rejects.toThrow(/sim\.wings: unknown parameter/);
  });
});

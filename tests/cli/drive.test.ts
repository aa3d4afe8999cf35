/**
 * `arachne drive`, in-process with real Bullet: the same command gives the same figures, a set
 * that falls reports it (and one that does not, does not), and bad input gets a clear error.
 */
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, relative, resolve } from 'node:path';
import { describe, expect, it } from 'vitest';
import { captured } from './capture.js';
import { run } from '../../src/cli/drive.js';

const lastJson = async (args: string[]) => {
  const out = (await captured(() => run([...args, '--json']))).trim().split('\n');
  return { line: out[out.length - 1], json: JSON.parse(out[out.length - 1]), table: out.slice(0, -1).join('\n') };
};

/** A set file in a temp dir naming shipped genomes by paths relative to it. */
function setFile(controllers: Record<string, string>, extra: Record<string, unknown> = {}): string {
  const dir = mkdtempSync(join(tmpdir(), 'arachne-set-'));
  const rel = Object.fromEntries(Object.entries(controllers).map(([k, f]) => [k, relative(dir, resolve('public/genomes', f))]));
  const path = join(dir, 'set.json');
  writeFileSync(path, JSON.stringify({ format: 'arachne-controller-set', version: 1, controllers: rel, ...extra }));
  return path;
}

describe('arachne drive', () => {
  it('a fixed schedule on the default set gives the same JSON twice', async () => {
    const args = ['--keys', 'W:4,S:3,A:2,D:2,none:1', '--seed', '5'];
    const a = await lastJson(args);
    const b = await lastJson(args);
    expect(b.line).toBe(a.line);
    expect(a.table).toMatch(/session +seconds +falls/);
    expect(a.json).toMatchObject({ sessions: 1, seconds: 12, start_events: 1, stop_events: 1, physics: 'file', set: 'public/genomes/default-set.json', rest_slots: [] });
    for (const k of ['falls', 'stalls', 'stop_time_p50', 'stop_time_p95', 'start_time_p50', 'start_time_p95', 'turn_rate_left', 'turn_rate_right']) {
      expect(a.json).toHaveProperty(k);
    }
    // The walker moves the spider past 1.5 from rest within its 4 s.
    expect(a.json.start_unreached).toBe(0);
  });

  it('random sessions are reproducible from --seed and differ between seeds', async () => {
    const a = await lastJson(['--random', '2', '--minutes', '0.25', '--seed', '3']);
    expect((await lastJson(['--random', '2', '--minutes', '0.25', '--seed', '3'])).line).toBe(a.line);
    expect(a.json).toMatchObject({ sessions: 2, seconds: 30 });
    expect(a.table).toMatch(/\n +all /);
    expect((await lastJson(['--random', '2', '--minutes', '0.25', '--seed', '4'])).line).not.toBe(a.line);
  });

  it('reports the fall of a set known to fall, and none for one that stands', async () => {
    // Measured: the imported 2016 walker, in the training physics the page uses, falls 0.4 s after W.
    const falling = await lastJson(['--set', setFile({ walk: 'original-walker.json', stand: 'arachne-stander.json' }), '--keys', 'W:5']);
    expect(falling.json.falls).toBeGreaterThanOrEqual(1);
    expect(falling.json.sessions_fallen).toBe(1);
    const standing = await lastJson(['--set', setFile({ stand: 'arachne-stander.json' }), '--keys', 'S:5,W:3']);
    expect(standing.json).toMatchObject({ falls: 0, sessions_fallen: 0, start_events: 0 }); // no walker: W does nothing
  });

  it("plays a set's bridged switches, and --direct leaves them out", async () => {
    const bridged = setFile(
      { walk: 'arachne-walker-handover.json', stand: 'arachne-stander.json', turn_right: 'arachne-turn-right-handover.json' },
      { version: 2, transitions: [{ from: 'stand', to: 'turn_right', via: 'walk', seconds: 1 }] },
    );
    const args = ['--keys', 'S:2,D:4', '--seed', '2', '--set', bridged];
    const a = await lastJson(args);
    const d = await lastJson([...args, '--direct']);
    expect(a.json.transitions).toEqual(['stand > turn_right via walk 1 s']);
    expect(d.json.transitions).toEqual([]);
    // The held D counts its bridge second in both; what ran in it differs.
    expect(a.json.turn_seconds_right).toBe(4);
    expect(d.json.turn_seconds_right).toBe(4);
    expect(a.json.turn_rate_right).not.toBe(d.json.turn_rate_right);
  });

  it('--help prints usage, options and an example and exits 0', async () => {
    const out = await captured(() => run(['--help']));
    expect(out).toMatch(/^usage: arachne drive/);
    expect(out).toMatch(/--keys SCHEDULE/);
    expect(out).toMatch(/--random N/);
    expect(out).toMatch(/example:\n +npx arachne drive/);
  });

  it('refuses bad input with a clear error', async () => {
    await expect(run(['--keys', 'W:1', '--random', '2'])).rejects.toThrow(/either --keys SCHEDULE or --random N/);
    await expect(run(['--random', '2'])).rejects.toThrow(/--random needs --minutes/);
    await expect(run(['--keys', 'Q:1'])).rejects.toThrow(/KEY one of W, S, A, D, R, none/);
    await expect(run(['--keys', 'W:1', '--set', setFile({ walk: 'arachne-walker.json' }, { version: 8 })])).rejects.toThrow(/version 8 is newer/);
    await expect(run(['--keys', 'W:1', '--set', setFile({ walk: 'arachne-walker.json' }, { version: 2, steering: [{ slot: 'turn_right', controller: 'walk', rate: 1 }] })])).rejects.toThrow(/steering needs version 3/);
    await expect(run(['--keys', 'W:1', '--set', setFile({ walk: 'arachne-walker.json' }, { transitions: [{ from: 'stand', to: 'walk', via: 'rest', seconds: 1 }] })])).rejects.toThrow(/transitions need version 2/);
    await expect(run(['--keys', 'W:1', '--set', setFile({ walk: 'arachne-walker.json' }, { physics: 'fast' })])).rejects.toThrow(/controller set: physics: /);
    await expect(run(['--keys', 'W:1', '--set', setFile({ walk: 'arachne-walker.json', jump: 'x.json' })])).rejects.toThrow(/controller set: controllers/);
    await expect(run(['--keys', 'W:1', '--set', setFile({})])).rejects.toThrow(/names no controller/);
    await expect(run(['--keys', 'W:1', '--set', setFile({ walk: 'missing.json' })])).rejects.toThrow(/cannot read .*missing\.json/);
  });
});

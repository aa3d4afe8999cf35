/**
 * `arachne train`'s stats.csv / stats.json: the old columns in their old order, then ticksPerSecond
 * (control ticks simulated per second, from EvalResult.ticks), for a plain run and a recipe run;
 * a resumed run whose earlier rows have no ticksPerSecond writes them empty, not "undefined"; a
 * recipe with restarts gets an attempt column, 0 until its first restart, and its log says why each restart happened.
 */
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { captured, silently } from './capture.js';
import { run as trainRun } from '../../src/cli/train.js';

const dir = mkdtempSync(join(tmpdir(), 'arachne-stats-'));

const csv = (out: string): string[][] => readFileSync(join(out, 'stats.csv'), 'utf8').trim().split('\n').map((l) => l.split(','));

describe('arachne train stats', () => {
  it('appends ticksPerSecond after the old columns, and a resume keeps older rows empty in it', async () => {
    const out = join(dir, 'plain');
    const base = ['--task', 'walk', '--population', '4', '--seconds', '0.25', '--workers', '1', '--quiet', '--out', out];
    expect(await silently(() => trainRun([...base, '--generations', '1']))).toBe(0);
    const rows = csv(out);
    expect(rows[0]).toEqual(['generation', 'best', 'mean', 'species', 'compatThreshold', 'bestEver', 'failures', 'meanNodes', 'meanConnections', 'seconds', 'evalsPerSecond', 'ticksPerSecond']);
    expect(Number(rows[1][11])).toBeGreaterThan(0);
    const json = JSON.parse(readFileSync(join(out, 'stats.json'), 'utf8')) as Record<string, number>[];
    expect(json[0].ticksPerSecond).toBeGreaterThan(json[0].evalsPerSecond * 61); // every episode prepares for 61 ticks
    // A stats.json written before the column, then a resume.
    writeFileSync(join(out, 'stats.json'), JSON.stringify(json.map(({ ticksPerSecond: _t, ...r }) => r)));
    expect(await silently(() => trainRun([...base, '--resume', '--generations', '2']))).toBe(0);
    const after = csv(out);
    expect(after[1][11]).toBe('');
    expect(Number(after[2][11])).toBeGreaterThan(0);
  });

  it('writes it for recipe runs too', async () => {
    const out = join(dir, 'recipe');
    expect(await silently(() => trainRun(['--recipe', 'tests/fixtures/recipes/tiny.json', '--out', out, '--workers', '1', '--quiet']))).toBe(0);
    const rows = csv(out);
    expect(rows[0]).toEqual(['generation', 'stage', 'best', 'mean', 'species', 'bestEver', 'episodes', 'seconds', 'evalsPerSecond', 'ticksPerSecond']);
    expect(rows.slice(1).every((r) => Number(r[9]) > 0)).toBe(true);
  });

  it('adds the attempt of each generation for a recipe with restarts', async () => {
    const out = join(dir, 'restart');
    // tiny.json with a first stage that cannot pass in its one generation, allowed one restart.
    const logged = await captured(() => trainRun(['--recipe', 'tests/fixtures/recipes/tiny-restart.json', '--out', out, '--workers', '1']));
    const rows = csv(out);
    expect(rows[0].slice(0, 4)).toEqual(['generation', 'stage', 'attempt', 'best']);
    // Stage 1 misses once (a restart), then runs its budget of 1; stages 2 and 3 run 2 each.
    expect(rows.slice(1).map((r) => [r[0], r[1], r[2]])).toEqual([
      ['0', 'first', '0'], ['0', 'first', '1'], ['1', 'robust', '1'], ['2', 'robust', '1'], ['3', 'last', '1'], ['4', 'last', '1'],
    ]);
    expect(logged).toMatch(/stage 1 \(first\) missed its fitness after 1 generations .*: restart 1, from NEAT's seed at stage 1/);
  });

  it('logs a restart by a champion check with the check\'s falls (recipe version 4)', async () => {
    const out = join(dir, 'check');
    // tiny-restart.json whose first stage reaches its fitness, but its champion's check wants both of 2 starts to fall.
    const logged = await captured(() => trainRun(['--recipe', 'tests/fixtures/recipes/tiny-check.json', '--seed', '3', '--out', out, '--workers', '1']));
    const falls = /stage 1 \(first\) reached its fitness after 1 generations \(best [-\d.]+\), but its champion's check refused it \(([01]) of 2 starts fell \(goes on with 2-2\), -?\d+\.\d\d units per 10 s\): restart 1, from NEAT's seed at stage 1/.exec(logged);
    expect(falls, logged).not.toBeNull();
    // One generation of the first attempt, then the second's through every stage.
    const attempts = csv(out).slice(1).map((r) => r[2]);
    expect(attempts[0]).toBe('0');
    expect(attempts.length).toBeGreaterThanOrEqual(6);
    expect(new Set(attempts.slice(1))).toEqual(new Set(['1']));
  });
});

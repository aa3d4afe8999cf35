/**
 * `arachne replay`. Task rules travel with the genome file: a champion records
 * the rules version that measured it, and replay scores under that version, so
 * a file from before the leap rule (session 1) still replays to its recorded
 * fitness. The JSON output splits the distance per 10 s.
 */
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { captured } from './capture.js';
import { run as trainRun } from '../../src/cli/train.js';
import { run as replayRun } from '../../src/cli/replay.js';
import { TASK_RULES } from '../../src/evolve/episode/tasks.js';


const replayJson = async (args: string[]) => JSON.parse(await captured(() => replayRun([...args, '--json'])));

describe('task rules in genome files', () => {
  it('replays a session-1 file under its own rules, and under today\'s on request', async () => {
    const leaper = 'docs/data/session1-walker.json';
    const file = JSON.parse(readFileSync(leaper, 'utf8'));
    expect(file.fitness.rules).toBe(1);
    const own = await replayJson([leaper]);
    expect(own.rules).toBe(1);
    expect(own.fitness).toBe(file.fitness.value);
    const today = await replayJson([leaper, '--rules', 'current']);
    expect(today.rules).toBe(TASK_RULES);
    expect(today.hash).toBe(own.hash); // the same trajectory, scored differently
    expect(today.terms.leaps).toBeGreaterThan(0);
    expect(today.fitness).toBeLessThan(own.fitness / 5);
    await expect(replayRun([leaper, '--rules', '9'])).rejects.toThrow(/--rules must be current or one of 1, 2/);
  });

  it('a new champion records today\'s rules and replays to its fitness', async () => {
    const out = join(mkdtempSync(join(tmpdir(), 'arachne-rules-')), 'run');
    await captured(() => trainRun(['--task', 'walk', '--population', '4', '--generations', '1', '--seconds', '0.5', '--workers', '1', '--quiet', '--out', out]));
    const champ = JSON.parse(readFileSync(join(out, 'champion.json'), 'utf8'));
    expect(champ.fitness.rules).toBe(TASK_RULES);
    const r = await replayJson([join(out, 'champion.json')]);
    expect(r.fitness).toBe(champ.fitness.value);
  });

  it('a run with --stall-stop records it, and replay applies it to reproduce the fitness', async () => {
    const root = mkdtempSync(join(tmpdir(), 'arachne-stall-'));
    const args = ['--task', 'walk', '--population', '4', '--generations', '1', '--seconds', '3', '--workers', '1', '--quiet'];
    await captured(() => trainRun([...args, '--stall-stop', '1', '--out', join(root, 'run')]));
    const champ = JSON.parse(readFileSync(join(root, 'run', 'champion.json'), 'utf8'));
    expect(champ.provenance.stallSeconds).toBe(1);
    expect(champ.fitness.terms.stalledAt).toBeDefined();
    const r = await replayJson([join(root, 'run', 'champion.json')]);
    expect(r.stall_stop).toBe(1);
    expect(r.fitness).toBe(champ.fitness.value);
    // The stander, scored as a walker, stalls: the flag ends its episode, and without it it scores more.
    const stander = ['public/genomes/arachne-stander.json', '--task', 'walk', '--seconds', '10'];
    const stopped = await replayJson([...stander, '--stall-stop', '2']);
    const unstopped = await replayJson(stander);
    expect(stopped.stalled_at).toBeGreaterThanOrEqual(2);
    expect(stopped.terms.lifespan).toBe(stopped.stalled_at);
    expect(unstopped.stall_stop).toBeUndefined();
    expect(unstopped.fitness).toBeGreaterThan(stopped.fitness);
    await expect(trainRun([...args, '--stall-stop', '3', '--out', join(root, 'bad')])).rejects.toThrow(/stall stop must be whole seconds in \[1, 3\)/);
    await expect(trainRun([...args, '--task', 'stand', '--stall-stop', '1', '--out', join(root, 'bad2')])).rejects.toThrow(/stall stop is for the walking tasks, not stand/);
  });

  it('reports the forward distance per 10 s, so a gait that stops shows', async () => {
    const r = await replayJson(['public/genomes/arachne-walker.json', '--seconds', '25']);
    expect(r.fell).toBe(false);
    expect(r.distance_per_10s).toHaveLength(2); // whole 10 s spans only
    const d = await replayJson(['public/genomes/arachne-walker.json', '--seconds', '20']);
    // Measured from the first control tick, so within a tick's motion of the episode's distance.
    expect(Math.abs(d.distance_per_10s[0] + d.distance_per_10s[1] - d.distance)).toBeLessThan(0.05);
    expect(d.distance_per_10s[0]).toBeCloseTo(r.distance_per_10s[0], 12);
  });
});

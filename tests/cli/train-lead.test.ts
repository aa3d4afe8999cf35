/**
 * `arachne train --lead` end to end: a tiny stand_after_walk run behind the
 * fixture walker resumes from its checkpoint exactly, and `arachne replay` of
 * its champion (which embeds the lead) reproduces the recorded fitness; likewise --before and
 * --handoff.
 */
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { run as trainRun } from '../../src/cli/train.js';
import { run as replayRun } from '../../src/cli/replay.js';

const LEAD = 'tests/evolve/fixtures/lead-walker.json';
const dir = mkdtempSync(join(tmpdir(), 'arachne-lead-'));

async function quiet(fn: () => Promise<number>): Promise<{ code: number; out: string }> {
  const out: string[] = [];
  const o = process.stdout.write.bind(process.stdout);
  process.stdout.write = ((s: string) => { out.push(String(s)); return true; }) as typeof process.stdout.write;
  try {
    return { code: await fn(), out: out.join('') };
  } finally {
    process.stdout.write = o;
  }
}

const args = (out: string, generations: number) => ['--task', 'stand_after_walk', '--lead', LEAD, '--lead-seconds', '0.25,0.75',
  '--population', '4', '--generations', String(generations), '--seconds', '0.25', '--seed', '3', '--workers', '1', '--out', out, '--quiet'];

describe('arachne train --lead', () => {
  it('resumes exactly from a checkpoint, and replay reproduces the champion\'s fitness', async () => {
    const straight = join(dir, 'straight');
    const split = join(dir, 'split');
    expect((await quiet(() => trainRun(args(straight, 2)))).code).toBe(0);
    expect((await quiet(() => trainRun(args(split, 1)))).code).toBe(0);
    expect((await quiet(() => trainRun(['--resume', '--generations', '2', '--out', split, '--workers', '1', '--quiet']))).code).toBe(0);
    const cp = (d: string) => JSON.parse(readFileSync(join(d, 'checkpoint.json'), 'utf8'));
    const a = cp(straight);
    expect(cp(split)).toEqual(a);
    expect(a.config.lead.seconds).toEqual([0.25, 0.75]);
    expect(a.config.lead.path).toBe(LEAD);

    const champion = JSON.parse(readFileSync(join(straight, 'champion.json'), 'utf8'));
    expect(champion.task).toBe('stand_after_walk');
    expect(champion.lead.task).toBe('walk');
    expect(champion.lead.secondsRange).toEqual([0.25, 0.75]);
    expect(champion.lead.seconds).toBe(a.champion.leadSeconds);
    expect(champion.fitness.value).toBeGreaterThan(0);
    const r = await quiet(() => replayRun([join(straight, 'champion.json'), '--json']));
    const replay = JSON.parse(r.out);
    expect(replay.fitness).toBe(champion.fitness.value);
    expect(replay.lead).toBe('recorded');
    // An explicit --lead with the same file is the same evaluation.
    const again = JSON.parse((await quiet(() => replayRun([join(straight, 'champion.json'), '--lead', LEAD, '--json']))).out);
    expect(again.fitness).toBe(champion.fitness.value);
    // Without the lead it is another evaluation (the terms lose the lead-in).
    const alone = JSON.parse((await quiet(() => replayRun([join(straight, 'champion.json'), '--no-lead', '--json']))).out);
    expect(alone.terms.leadSeconds).toBeUndefined();
  });

  it('--before adds a chain before the lead, recorded in the checkpoint and the champion, and replay reproduces it', async () => {
    const out = join(dir, 'before');
    const chainArgs = ['--task', 'walk', '--lead', LEAD, '--lead-seconds', '0.25,0.5', '--before', 'public/genomes/original-stander.json', '--before', LEAD,
      '--before-count', '1,2', '--before-seconds', '0.25,0.5', '--population', '4', '--generations', '1', '--seconds', '0.25', '--seed', '2', '--workers', '1', '--out', out, '--quiet'];
    expect((await quiet(() => trainRun(chainArgs))).code).toBe(0);
    const cp = JSON.parse(readFileSync(join(out, 'checkpoint.json'), 'utf8'));
    expect(cp.config.lead.before.count).toEqual([1, 2]);
    expect(cp.config.lead.before.pool.map((p: { path: string }) => p.path)).toEqual(['public/genomes/original-stander.json', LEAD]);
    const champion = JSON.parse(readFileSync(join(out, 'champion.json'), 'utf8'));
    expect(champion.lead.before.length).toBeGreaterThanOrEqual(1);
    const replay = JSON.parse((await quiet(() => replayRun([join(out, 'champion.json'), '--json']))).out);
    expect(replay.fitness).toBe(champion.fitness.value);
    expect(replay.lead_before).toBe(champion.lead.before.length);
    await expect(trainRun(['--task', 'walk', '--before', LEAD, '--out', join(dir, 'bad'), '--quiet'])).rejects.toThrow(/--before needs --lead/);
    await expect(trainRun(['--task', 'walk', '--lead', LEAD, '--before', LEAD, '--before-count', '0,9', '--out', join(dir, 'bad'), '--quiet'])).rejects.toThrow(/before.count/);
  });

  it('--handoff scores the handover to a follower, resumes exactly, and replay reproduces it (--no-handoff: without)', async () => {
    const straight = join(dir, 'handoff');
    const split = join(dir, 'handoff-split');
    const handoffArgs = (out: string, generations: number) => ['--task', 'stand', '--handoff', LEAD, '--handoff', 'public/genomes/original-stander.json',
      '--handoff-seconds', '0.25,0.5', '--handoff-weight', '0.75', '--population', '4', '--generations', String(generations), '--seconds', '0.25',
      '--seed', '5', '--sim', 'restNoise=0.01', '--workers', '1', '--out', out, '--quiet'];
    expect((await quiet(() => trainRun(handoffArgs(straight, 2)))).code).toBe(0);
    expect((await quiet(() => trainRun(handoffArgs(split, 1)))).code).toBe(0);
    expect((await quiet(() => trainRun(['--resume', '--generations', '2', '--out', split, '--workers', '1', '--quiet']))).code).toBe(0);
    const cp = JSON.parse(readFileSync(join(straight, 'checkpoint.json'), 'utf8'));
    expect(JSON.parse(readFileSync(join(split, 'checkpoint.json'), 'utf8'))).toEqual(cp);
    expect([cp.config.handoff.seconds, cp.config.handoff.weight, cp.config.handoff.speed]).toEqual([[0.25, 0.5], 0.75, 1]);
    const champion = JSON.parse(readFileSync(join(straight, 'champion.json'), 'utf8'));
    expect(champion.handoff.secondsRange).toEqual([0.25, 0.5]);
    const replay = JSON.parse((await quiet(() => replayRun([join(straight, 'champion.json'), '--json']))).out);
    expect(replay.fitness).toBe(champion.fitness.value);
    expect(replay.handoff_seconds).toBe(champion.handoff.seconds);
    const alone = JSON.parse((await quiet(() => replayRun([join(straight, 'champion.json'), '--no-handoff', '--json']))).out);
    expect(alone.terms.handoffScore).toBeUndefined();
    expect(alone.fitness).toBeGreaterThanOrEqual(replay.fitness);
    await expect(trainRun(['--task', 'stand', '--handoff-weight', '0.5', '--out', join(dir, 'bad'), '--quiet'])).rejects.toThrow(/need --handoff FILE/);
    await expect(trainRun(['--task', 'stand', '--handoff', LEAD, '--handoff-speed', '0', '--out', join(dir, 'bad'), '--quiet'])).rejects.toThrow(/handoff speed/);
  });
});

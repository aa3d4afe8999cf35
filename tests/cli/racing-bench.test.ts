/**
 * `arachne bench --racing` on the tiny test recipe's raced stage: the four ways score the same
 * population, racing runs fewer episodes than every draw, its draws are the every-draw run's to the
 * bit, and each way's champion is reported with its true (every-draw) rank.
 */
import { describe, expect, it } from 'vitest';
import { run as benchRun } from '../../src/cli/bench.js';
import { captured } from './capture.js';

interface WayRow {
  way: string; episodes: number; ticks: number; ratio: number; champion: number; champion_true_rank: number; top_tenth_kept: number;
  cpu_seconds: number; episode_cpu_seconds: number | null; ratio_paired: number | null;
}

describe('arachne bench --racing', () => {
  it('compares every-draw, raced and raced + stall scoring on one population', async () => {
    const out = await captured(() => benchRun(['--racing', '--recipe', 'tests/fixtures/recipes/tiny.json', '--stage', '2', '--genomes', '10', '--json']));
    const j = JSON.parse(out.trim().split('\n').pop()!) as { ways: WayRow[]; same_draws: boolean; genomes: number; draws: number };
    expect(j.ways.map((w) => w.way)).toEqual(['before', 'every', 'raced', 'stall']);
    expect(j.same_draws).toBe(true);
    const [before, every, raced] = j.ways;
    expect(before.episodes).toBe(j.genomes * j.draws);
    expect(every.episodes).toBe(j.genomes * j.draws);
    expect(before.ratio).toBe(1);
    expect(every.champion_true_rank).toBe(1);
    // Racing 2 draws with keep 1/2: every genome runs 1, half of them a second.
    expect(raced.episodes).toBe(j.genomes + j.genomes / 2);
    for (const w of j.ways) expect(w.champion_true_rank).toBeGreaterThanOrEqual(1);
    expect(out).toMatch(/raced and before draws equal the every-draw run's to the bit: yes/);
  });

  it('races other keep fractions too, the stage\'s own one running exactly the raced episodes', async () => {
    const out = await captured(() => benchRun(['--racing', '--recipe', 'tests/fixtures/recipes/tiny.json', '--stage', '2', '--genomes', '12', '--keep', '0.5,0.25', '--json']));
    const j = JSON.parse(out.trim().split('\n').pop()!) as { ways: WayRow[]; genomes: number };
    const by = new Map(j.ways.map((w) => [w.way, w]));
    const raced = by.get('raced')!, half = by.get('keep 0.5')!, quarter = by.get('keep 0.25')!;
    // keep 0.5 is the tiny stage's own fraction: the very episodes the raced way ran.
    expect([half.episodes, half.ticks, half.champion]).toEqual([raced.episodes, raced.ticks, raced.champion]);
    expect(half.episode_cpu_seconds).toBe(raced.episode_cpu_seconds);
    // 12 genomes, 2 draws, keep 1/4: 12 first draws, then 3 second ones.
    expect(quarter.episodes).toBe(12 + 3);
    expect(quarter.episode_cpu_seconds).toBeLessThan(half.episode_cpu_seconds!);
    // Before and every draw are one paired pass: each its own sum, before's paired ratio 1; the stall stop has none.
    expect(by.get('before')!.ratio_paired).toBe(1);
    expect(by.get('every')!.episode_cpu_seconds).toBe(by.get('every')!.cpu_seconds);
    expect(by.get('stall')!.ratio_paired).toBeNull();
  });

  it('refuses a keep fraction outside (0, 1]', async () => {
    await expect(benchRun(['--racing', '--recipe', 'tests/fixtures/recipes/tiny.json', '--stage', '2', '--genomes', '10', '--keep', '0.5,1.5'])).rejects.toThrow(/--keep/);
  });

  it('refuses a stage with one draw', async () => {
    await expect(benchRun(['--racing', '--recipe', 'tests/fixtures/recipes/tiny.json', '--stage', '1', '--genomes', '10'])).rejects.toThrow(/nothing to race/);
  });
});

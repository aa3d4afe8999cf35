/**
 * `arachne bench --racing` on the tiny test recipe's raced stage: the four ways score the same
 * population, racing runs fewer episodes than every draw, its draws are the every-draw run's to the
 * bit, and each way's champion is reported with its true (every-draw) rank.
 */
import { describe, expect, it } from 'vitest';
import { run as benchRun } from '../../src/cli/bench.js';
import { captured } from './capture.js';

interface WayRow { way: string; episodes: number; ratio: number; champion: number; champion_true_rank: number; top_tenth_kept: number }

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

  it('refuses a stage with one draw', async () => {
    await expect(benchRun(['--racing', '--recipe', 'tests/fixtures/recipes/tiny.json', '--stage', '1', '--genomes', '10'])).rejects.toThrow(/nothing to race/);
  });
});

/**
 * `arachne bench --profile` on the tiny test recipe's 2 s stage, in seconds: it runs, its taken-apart
 * evaluations are the real ones (same bits as EvalContext), every variant scores the raced genomes
 * the same to the bit, and the phenome cache decodes each genome once. No timing is asserted.
 */
import { describe, expect, it } from 'vitest';
import { run as benchRun } from '../../src/cli/bench.js';
import { captured } from './capture.js';

describe('arachne bench --profile', () => {
  it('takes an evaluation apart and compares the variants on equal scores', async () => {
    const out = await captured(() => benchRun(['--profile', '--recipe', 'tests/fixtures/recipes/tiny.json', '--stage', '2', '--genomes', '4', '--rounds', '1', '--no-pool', '--json']));
    const j = JSON.parse(out.trim().split('\n').pop()!);
    expect(j.same_bits).toBe(true);
    expect(j.robust.same_scores).toBe(true);
    expect(j.control_ticks).toBe(61 + 120);
    const r = j.robust;
    expect(r.variants.before.decodes).toBe(r.episodes);
    expect(r.variants.kernel.decodes).toBe(r.episodes);
    expect(r.variants.after.decodes).toBeLessThanOrEqual(r.genomes);
    for (const v of ['before', 'after']) {
      const sum = Object.values(j.sampled_share[v] as Record<string, number>).reduce((a, b) => a + b, 0);
      expect(sum).toBeCloseTo(1, 2);
    }
    expect(out).toMatch(/control physics \(SpiderWorld\.step\)/);
    expect(out).toMatch(/after \/ before: [\d.]+ wall, [\d.]+ per CPU-second/);
  });
});

/**
 * `arachne bench --time-to-walker` on the tiny test recipe, in seconds: with a criterion any champion
 * passes, every seed succeeds after its first generation; with the real criterion and no time, the
 * --max-minutes cap ends the seed as a failure; the JSON line has the fields the issue asks for; a
 * recipe's restarts are counted, and the champion of a stage that restarts is checked too.
 */
import { describe, expect, it } from 'vitest';
import { run as benchRun } from '../../src/cli/bench.js';
import { captured } from './capture.js';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';
import { SerialEvaluator } from '../../src/evolve/train/evaluator.js';
import { Trainer, defaultTrainConfig } from '../../src/evolve/train/trainer.js';
import { WALKER_CRITERION, checkWalker } from '../../bench/time-to-walker.js';
import { readGenomeFile } from '../../src/cli/genome-io.js';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const TINY = ['--time-to-walker', '--recipe', 'tests/fixtures/recipes/tiny.json', '--workers', '1', '--json'];
const lastJson = (out: string): Record<string, unknown> => JSON.parse(out.trim().split('\n').pop()!) as Record<string, unknown>;

describe('arachne bench --time-to-walker', () => {
  it('reports seconds, generations and success per seed, the success rate and evals/s', async () => {
    const out = await captured(() => benchRun([...TINY, '--seeds', '2', '--distance=-1000', '--falls', '2', '--starts', '2', '--check-seconds', '1']));
    const j = lastJson(out);
    expect(j.generations).toEqual([1, 1]);
    expect(j.success).toEqual([true, true]);
    expect(j.success_rate).toBe(1);
    expect((j.seconds as number[]).every((s) => s > 0)).toBe(true);
    expect(j.evals_per_s).toBeGreaterThan(0);
    expect(out).toMatch(/seed 1: walker after 1 generations/);
    expect(out).toMatch(/success 2 of 2/);
    expect(j.run_seeds).toEqual([1, 2]);
    // --first-seed runs a later seed alone, as it runs in the sequence.
    const second = lastJson(await captured(() => benchRun([...TINY, '--seeds', '1', '--first-seed', '2', '--distance=-1000', '--falls', '2', '--starts', '2', '--check-seconds', '1'])));
    expect(second.run_seeds).toEqual([2]);
    expect([second.episodes, second.best_check]).toEqual([[(j.episodes as number[])[1]], [(j.best_check as unknown[])[1]]]);
  });

  it('with --save writes the champion that passed as a genome file, and only a passing one', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'arachne-ttw-'));
    try {
      const pass = ['--seeds', '1', '--starts', '2', '--check-seconds', '1', '--save', dir];
      const j = lastJson(await captured(() => benchRun([...TINY, ...pass, '--distance=-1000', '--falls', '2'])));
      const file = readGenomeFile(join(dir, 'walker-seed-1.json'));
      expect(j.saved).toEqual([join(dir, 'walker-seed-1.json')]);
      expect([file.task, file.provenance.seed, file.provenance.generation]).toEqual(['walk', 1, 0]);
      rmSync(join(dir, 'walker-seed-1.json'));
      // The real criterion: the tiny recipe's champions do not pass, so nothing is written.
      const none = lastJson(await captured(() => benchRun([...TINY, ...pass, '--max-minutes', '0'])));
      expect(none.saved).toEqual([null]);
      expect(existsSync(join(dir, 'walker-seed-1.json'))).toBe(false);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });

  it('counts the recipe\'s restarts, and checks the champion of a stage that restarts', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'arachne-ttw-'));
    try {
      const recipe = JSON.parse(readFileSync('tests/fixtures/recipes/tiny.json', 'utf8')) as { version: number; stages: { advance: object }[] };
      recipe.version = 3;
      recipe.stages[0].advance = { fitness: 1e6, maxGenerations: 1, restarts: 2 };
      const file = join(dir, 'restart.json');
      writeFileSync(file, JSON.stringify(recipe));
      const args = ['--time-to-walker', '--recipe', file, '--workers', '1', '--json', '--seeds', '1', '--starts', '1', '--check-seconds', '1'];
      // No walker: two restarts of one generation each, then the three stages (1 + 2 + 2 generations).
      const none = await captured(() => benchRun(args));
      expect(lastJson(none)).toMatchObject({ success: [false], restarts: [2], generations: [7], why: ['the recipe ended without a walker'] });
      expect(none).toMatch(/seed 1: no walker .* after 7 generations, .* after 2 restart\(s\)/);
      // Any champion passes: the first attempt's, checked as its stage restarts.
      const pass = lastJson(await captured(() => benchRun([...args, '--distance=-1000', '--falls', '1'])));
      expect(pass).toMatchObject({ success: [true], restarts: [0], generations: [1] });
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });

  it('stops a seed at --max-minutes, as a failure', async () => {
    const j = lastJson(await captured(() => benchRun([...TINY, '--seeds', '1', '--max-minutes', '0', '--starts', '1', '--check-seconds', '1'])));
    expect(j.success).toEqual([false]);
    expect(j.generations).toEqual([1]);
    expect(j.why).toEqual(['--max-minutes 0 reached']);
    expect(j.criterion).toEqual({ distance: 15, starts: 1, seconds: 1, noise: 0.01, falls: 0 });
  });

  it('checks a champion as it was trained: with its stage\'s soft start', async () => {
    const serial = new SerialEvaluator(await loadAmmoNode());
    try {
      const config = defaultTrainConfig('walk', { populationSize: 6, seconds: 0.5, seed: 2, generations: 1, io: 'rhythm', softStart: 1 });
      const trainer = Trainer.create(config);
      await trainer.runGeneration(serial);
      const c = { ...WALKER_CRITERION, starts: 2, seconds: 1.5 };
      const { softStart: _, ...plain } = config;
      const soft = await checkWalker(serial, trainer.champion!, config, c);
      expect(await checkWalker(serial, trainer.champion!, config, c)).toEqual(soft);
      expect((await checkWalker(serial, trainer.champion!, plain, c)).per10s).not.toBe(soft.per10s);
    } finally {
      await serial.close();
    }
  });

  it('states the criterion in --help', async () => {
    const help = await captured(() => benchRun(['--help']));
    expect(help).toMatch(/--time-to-walker[\s\S]*--max-minutes[\s\S]*>= 15 units in 10 s without falling[\s\S]*at most --falls/);
  });
});

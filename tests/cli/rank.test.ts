/**
 * `arachne rank`: the same seeds for every candidate, ranked by mean fitness;
 * a checkpoint's best written as a genome file that replays to its recorded
 * fitness. Real evaluations (ammo in Node).
 */
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { captured } from './capture.js';
import { run as trainRun } from '../../src/cli/train.js';
import { run as replayRun } from '../../src/cli/replay.js';
import { run as rankRun } from '../../src/cli/rank.js';
import { rankSeeds } from '../../src/evolve/train/seed-rank.js';
import { Trainer, defaultTrainConfig } from '../../src/evolve/train/trainer.js';

const rankJson = async (args: string[]) => JSON.parse(await captured(() => rankRun([...args, '--json', '--workers', '1'])));

describe('arachne rank', () => {
  it('draws distinct, repeatable seeds', () => {
    const a = rankSeeds(1, 5);
    expect(new Set(a).size).toBe(5);
    expect(rankSeeds(1, 5)).toEqual(a);
    expect(rankSeeds(2, 5)).not.toEqual(a);
    expect(() => rankSeeds(1, 0)).toThrow(/seeds/);
  });

  it('a perturbed start (restNoise) is what makes the seeds differ', async () => {
    const walker = 'public/genomes/arachne-walker.json';
    const still = await rankJson([walker, '--seeds', '3', '--seconds', '2', '--sim', 'restNoise=0']);
    expect(still.entries[0].min).toBe(still.entries[0].max); // no noise: every seed starts from the same pose
    const noisy = await rankJson([walker, '--seeds', '3', '--seconds', '2', '--sim', 'restNoise=0.05']);
    expect(new Set(noisy.entries[0].fitness).size).toBe(3);
  });

  it('--soft-start runs every candidate with that soft start, 0 with none, as a file recording it would', async () => {
    const file = 'public/genomes/arachne-walker-rhythm.json';
    const args = [file, '--seeds', '2', '--seconds', '1.5'];
    const plain = await rankJson(args);
    const soft = await rankJson([...args, '--soft-start', '1']);
    expect(soft.entries[0].fitness).not.toEqual(plain.entries[0].fitness);
    const raw = JSON.parse(readFileSync(file, 'utf8'));
    const recorded = join(mkdtempSync(join(tmpdir(), 'arachne-rank-')), 'soft.json');
    writeFileSync(recorded, JSON.stringify({ ...raw, controller: { ...raw.controller, softStart: 1 } }));
    expect((await rankJson([recorded, '--seeds', '2', '--seconds', '1.5'])).entries[0].fitness).toEqual(soft.entries[0].fitness);
    expect((await rankJson([recorded, '--seeds', '2', '--seconds', '1.5', '--soft-start', '0'])).entries[0].fitness).toEqual(plain.entries[0].fitness);
    await expect(rankJson([...args, '--soft-start', '9'])).rejects.toThrow(/soft-start/);
  });

  it('ranks a checkpoint by mean, and --out writes the best so that replay reproduces it', async () => {
    const dir = join(mkdtempSync(join(tmpdir(), 'arachne-rank-')), 'run');
    await captured(() => trainRun(['--task', 'walk', '--population', '6', '--generations', '1', '--seconds', '1', '--workers', '1', '--quiet', '--out', dir, '--sim', 'restNoise=0.05']));
    const out = join(dir, 'best.json');
    const r = await rankJson([join(dir, 'checkpoint.json'), '--seeds', '3', '--out', out]);
    expect(r.candidates).toBe(7); // the champion and the 6 genomes of the next generation
    const means = r.entries.map((e: { mean: number }) => e.mean);
    expect(means).toEqual([...means].sort((a, b) => b - a));
    const best = JSON.parse(readFileSync(out, 'utf8'));
    expect(best.provenance.notes).toContain(`mean fitness ${r.entries[0].mean.toFixed(4)} over 3 seeds`);
    expect(best.params.sim.restNoise).toBe(0.05);
    const replayed = JSON.parse(await captured(() => replayRun([out, '--json'])));
    expect(replayed.fitness).toBe(best.fitness.value);
    // The recorded evaluation is the median seed's (the lower one of an even count).
    const sorted = [...r.entries[0].fitness].sort((a: number, b: number) => a - b);
    expect(best.fitness.value).toBe(sorted[1]);
    await expect(rankRun(['public/genomes/arachne-walker.json', '--out', out])).rejects.toThrow(/--out needs a training checkpoint/);
  });

  it("ranks a mirrored run's genomes mirrored, and --out writes them so", async () => {
    // A checkpoint of a run that evaluates mirror images (TrainConfig.mirror), from the left turner's genome.
    const left = JSON.parse(readFileSync('public/genomes/arachne-turn-left-handover.json', 'utf8'));
    const dir = mkdtempSync(join(tmpdir(), 'arachne-rank-mirror-'));
    const config = { ...defaultTrainConfig('turn_right', { populationSize: 3, seconds: 4, seed: 2, generations: 1, io: 'rhythm', sim: left.params.sim }), initialGenome: left.cppn.genome, mirror: true };
    writeFileSync(join(dir, 'checkpoint.json'), JSON.stringify(Trainer.create(config).toCheckpoint()));
    const out = join(dir, 'best.json');
    const mirrored = await rankJson([join(dir, 'checkpoint.json'), '--seeds', '2', '--out', out]);
    writeFileSync(join(dir, 'plain.json'), JSON.stringify(Trainer.create({ ...config, mirror: false }).toCheckpoint()));
    const plain = await rankJson([join(dir, 'plain.json'), '--seeds', '2']);
    // The left turner's copies turn right only mirrored.
    expect(mirrored.entries[0].mean).toBeGreaterThan(2 * plain.entries[0].mean);
    const best = JSON.parse(readFileSync(out, 'utf8'));
    expect(best.controller.mirror).toBe(true);
    const replayed = JSON.parse(await captured(() => replayRun([out, '--json'])));
    expect(replayed.fitness).toBe(best.fitness.value);
  }, 60_000);
});

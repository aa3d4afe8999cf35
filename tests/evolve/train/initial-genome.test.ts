import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { Trainer, defaultTrainConfig, type TrainerCheckpoint } from '../../../src/evolve/train/trainer.js';
import { EvalContext } from '../../../src/evolve/train/eval-context.js';
import { parseGenomeFile } from '../../../src/evolve/files/genome-file.js';
import { genomeProblems } from '../../../src/evolve/neat/genome-ops.js';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { validateSimParams, type SimParams } from '../../../src/sim/params.js';

/** A file's whole physics (its params.sim is relative to the defaults, not to the training physics). */
function physicsOf(sim: unknown): SimParams {
  const v = validateSimParams(sim);
  if (!v.ok) throw new Error(v.errors.join('; '));
  return v.params;
}

describe('training from a given genome (--init)', () => {
  it('starts with the genome itself plus valid mutated copies, and the copy scores as the original', async () => {
    const stander = parseGenomeFile(readFileSync('public/genomes/arachne-stander.json', 'utf8'));
    const config = { ...defaultTrainConfig('stand', { populationSize: 6, seconds: stander.provenance.episodeSeconds ?? 10, seed: 2, sim: physicsOf(stander.params.sim) }), initialGenome: stander.cppn.genome };
    const trainer = Trainer.create(config);
    const requests = trainer.requests();
    expect(requests[0].genome).toEqual(stander.cppn.genome);
    for (const r of requests.slice(1)) expect(genomeProblems(r.genome)).toEqual([]);
    expect(requests.slice(1).some((r) => JSON.stringify(r.genome) !== JSON.stringify(stander.cppn.genome))).toBe(true);
    const ctx = new EvalContext(await loadAmmoNode());
    const first = ctx.evaluate({ ...requests[0], seed: stander.provenance.evalSeed ?? 0 });
    expect(first.fitness).toBe(stander.fitness.value);
    // The initial genome is part of the checkpointed config.
    const cp = JSON.parse(JSON.stringify(trainer.toCheckpoint())) as TrainerCheckpoint;
    expect(Trainer.fromCheckpoint(cp).requests()[0].genome).toEqual(stander.cppn.genome);
    ctx.dispose();
  });
});

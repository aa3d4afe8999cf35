/** The genomes a benchmark scores, taken from a training run. */
import { readFileSync } from 'node:fs';
import { Trainer, type TrainerCheckpoint } from '../src/evolve/train/trainer.js';
import type { CppnGenome } from '../src/evolve/genome/genome-types.js';

/** The first n genomes of a training checkpoint's next generation (a trainer or a recipe checkpoint). */
export function checkpointGenomes(path: string, n: number): CppnGenome[] {
  const raw = JSON.parse(readFileSync(path, 'utf8')) as { trainer?: TrainerCheckpoint } & TrainerCheckpoint;
  return Trainer.fromCheckpoint(raw.trainer ?? raw).nextGenomes.slice(0, n);
}

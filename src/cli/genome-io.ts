/** Turning a trained champion into a genome file, and reading genome files from disk, for the CLI. */
import { readFileSync, writeFileSync, renameSync } from 'node:fs';
import { createGenomeFile, parseGenomeFile, serializeGenomeFile, type GenomeFile } from '../evolve/genome-file.js';
import type { Champion, TrainConfig } from '../evolve/trainer.js';
import { WASM_BUILD_ID } from '../sim/wasm-build-id.js';
import { ARACHNE_VERSION } from '../core/version.js';

export function championFile(config: TrainConfig, champion: Champion): GenomeFile {
  return createGenomeFile({
    task: config.task,
    genome: champion.genome,
    substrate: config.substrate,
    controller: { feedbackSlots: config.task === 'stand' ? [] : [4, 5, 6], oscillator: config.task === 'stand' ? 'constant' : 'sincos' },
    params: { sim: { ...config.sim } as Record<string, number | string>, neat: config.neat as unknown as Record<string, number> },
    fitness: { value: champion.fitness, terms: champion.terms },
    provenance: {
      seed: config.seed,
      generation: champion.generation,
      arachneVersion: ARACHNE_VERSION,
      wasmBuild: WASM_BUILD_ID,
      createdAt: new Date().toISOString(),
      source: 'arachne',
      evalSeed: champion.seed,
      episodeSeconds: config.seconds,
    },
  });
}

export function readGenomeFile(path: string): GenomeFile {
  let text: string;
  try {
    text = readFileSync(path, 'utf8');
  } catch (err) {
    throw new Error(`cannot read ${path}: ${(err as Error).message}`);
  }
  return parseGenomeFile(text);
}

/** Write-then-rename, so a crash mid-write never leaves a truncated file behind. */
export function writeFileAtomic(path: string, text: string): void {
  const tmp = `${path}.tmp`;
  writeFileSync(tmp, text);
  renameSync(tmp, path);
}

export function writeGenomeFile(path: string, file: GenomeFile): void {
  writeFileAtomic(path, serializeGenomeFile(file));
}

/**
 * A trained champion as a genome file. Mirrors src/cli/genome-io.ts's
 * championFile (the UI may not import the CLI); it belongs in src/evolve.
 */
import { createGenomeFile, type GenomeFile } from '../../evolve/genome-file.js';
import type { Champion, TrainConfig } from '../../evolve/trainer.js';
import { WASM_BUILD_ID } from '../../sim/wasm-build-id.js';
import { ARACHNE_VERSION } from '../../core/version.js';

export function championFile(config: TrainConfig, champion: Champion): GenomeFile {
  const stand = config.task === 'stand';
  return createGenomeFile({
    task: config.task,
    genome: champion.genome,
    substrate: config.substrate,
    controller: { feedbackSlots: stand ? [] : [4, 5, 6], oscillator: stand ? 'constant' : 'sincos' },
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

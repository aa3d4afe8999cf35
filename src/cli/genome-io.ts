/** Turning a trained champion into a genome file, and reading genome files from disk, for the CLI. */
import { readFileSync, writeFileSync, renameSync } from 'node:fs';
import { createGenomeFile, parseGenomeFile, serializeGenomeFile, type GenomeFile } from '../evolve/genome-file.js';
import type { Champion, TrainConfig } from '../evolve/trainer.js';
import { baseTask } from '../evolve/tasks.js';
import { drawLeadSeconds } from '../evolve/lead.js';
import { WASM_BUILD_ID } from '../sim/wasm-build-id.js';
import { ARACHNE_VERSION } from '../core/version.js';

/** A champion as a genome file; trained with a lead, the file embeds the lead (and its lead-in seconds) for replay. */
export function championFile(config: TrainConfig, champion: Champion): GenomeFile {
  const stand = baseTask(config.task) === 'stand';
  const lead = config.lead;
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
    ...(lead ? {
      lead: {
        task: lead.file.task,
        genome: lead.file.cppn.genome,
        substrate: lead.file.substrate,
        controller: lead.file.controller,
        fitness: lead.file.fitness.value,
        provenance: lead.file.provenance,
        ...(lead.path !== undefined ? { path: lead.path.slice(-200) } : {}),
        seconds: champion.leadSeconds ?? drawLeadSeconds(champion.seed, lead.seconds),
        secondsRange: lead.seconds,
      },
    } : {}),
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

/**
 * A trained champion as a genome file, for the CLI and the page alike. The
 * creation time is passed in: src/evolve reads no clock. Trained with a lead,
 * the file embeds the lead (and its lead-in seconds) so a replay can rerun it.
 */
import { createGenomeFile, type GenomeFile } from './genome-file.js';
import type { Champion, TrainConfig } from './trainer.js';
import { TASK_RULES, baseTask } from './tasks.js';
import { drawLeadSeconds } from './lead.js';
import { WASM_BUILD_ID } from '../sim/wasm-build-id.js';
import { ARACHNE_VERSION } from '../core/version.js';

export function championFile(config: TrainConfig, champion: Champion, createdAt: string): GenomeFile {
  const stand = baseTask(config.task) === 'stand';
  const lead = config.lead;
  return createGenomeFile({
    task: config.task,
    genome: champion.genome,
    substrate: config.substrate,
    controller: { feedbackSlots: stand ? [] : [4, 5, 6], oscillator: stand ? 'constant' : 'sincos' },
    params: { sim: { ...config.sim } as Record<string, number | string>, neat: config.neat as unknown as Record<string, number> },
    fitness: { value: champion.fitness, rules: TASK_RULES, terms: champion.terms },
    provenance: {
      seed: config.seed,
      generation: champion.generation,
      arachneVersion: ARACHNE_VERSION,
      wasmBuild: WASM_BUILD_ID,
      createdAt,
      source: 'arachne',
      evalSeed: champion.seed,
      episodeSeconds: config.seconds,
      ...(config.stallSeconds ? { stallSeconds: config.stallSeconds } : {}),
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

/**
 * A trained champion as a genome file, for the CLI and the page alike. The
 * creation time is passed in: src/evolve reads no clock. Trained with a lead,
 * the file embeds the lead (and its lead-in seconds) so a replay can rerun it.
 */
import { createGenomeFile, type GenomeFile } from '../files/genome-file.js';
import { runController, type Champion, type TrainConfig } from './trainer.js';
import { beforeChainFor, leadAt, leadIndexFor, restSecondsFor } from './lead-config.js';
import { followerFor, handoffRequest } from './handoff-config.js';
import { TASK_RULES } from '../episode/tasks.js';
import { feedbackSlotsFor } from '../episode/controller-kinds.js';
import { drawLeadSeconds } from '../episode/lead.js';
import { WASM_BUILD_ID } from '../../sim/wasm-build-id.js';
import { ARACHNE_VERSION } from '../../core/version.js';
import { MATH_RULE } from '../../core/det-math.js';

export function championFile(config: TrainConfig, champion: Champion, createdAt: string): GenomeFile {
  const { oscillator, mirror, softStart, restOffset } = runController(config);
  // The lead that drove the evaluation the file's fitness records (one of a handover pool).
  const pool = config.lead;
  const lead = pool ? leadAt(pool, champion.leadIndex ?? leadIndexFor(pool, champion.seed)) : undefined;
  const before = pool ? beforeChainFor(pool, champion.seed) : [];
  // The follower that took over in that evaluation (episode/handoff.ts).
  const follower = config.handoff ? followerFor(config.handoff, champion.seed) : undefined;
  const handed = config.handoff ? handoffRequest(config.handoff, champion.seed) : undefined;
  return createGenomeFile({
    task: config.task,
    genome: champion.genome,
    substrate: config.substrate,
    controller: { feedbackSlots: feedbackSlotsFor(oscillator), oscillator, ...(mirror ? { mirror } : {}), ...(softStart ? { softStart } : {}), ...(restOffset ? { restOffset } : {}) },
    params: { sim: { ...config.sim } as Record<string, number | string>, neat: config.neat as unknown as Record<string, number> },
    fitness: { value: champion.drawFitness ?? champion.fitness, rules: TASK_RULES, math: MATH_RULE, terms: champion.terms },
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
      ...(config.kicks ? { kicks: { ...config.kicks } } : {}),
      ...(config.robust ? { robust: { ...config.robust } } : {}),
      ...(config.robust ? { notes: `Scored over ${config.robust.draws} draws (${config.robust.aggregate}${config.robust.racing ? ', raced' : ''}): ${champion.fitness.toFixed(4)}; the recorded fitness is the median draw's (evalSeed), which replay reproduces.` } : {}),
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
        seconds: champion.leadSeconds ?? drawLeadSeconds(champion.seed, pool!.seconds),
        secondsRange: pool!.seconds,
        ...(before.length ? {
          before: before.map((b) => ({
            task: b.file.file.task, genome: b.file.file.cppn.genome, substrate: b.file.file.substrate, controller: b.file.file.controller,
            ...(b.file.path !== undefined ? { path: b.file.path.slice(-200) } : {}), seconds: b.seconds,
          })),
        } : {}),
        ...(pool!.rest ? { rest: restSecondsFor(pool!, champion.seed), restRange: pool!.rest } : {}),
      },
    } : {}),
    ...(follower ? {
      handoff: {
        task: follower.file.task, genome: follower.file.cppn.genome, substrate: follower.file.substrate, controller: follower.file.controller,
        ...(follower.path !== undefined ? { path: follower.path.slice(-200) } : {}),
        seconds: handed!.seconds, secondsRange: config.handoff!.seconds, weight: handed!.weight, speed: handed!.speed,
        ...(handed!.at !== undefined ? { at: handed!.at, atRange: config.handoff!.at! } : {}),
      },
    } : {}),
  });
}

/**
 * The lead-in part of a training run's config (TrainConfig.lead): which controllers drive before
 * each candidate, checked at the boundary, and the per-evaluation draws that turn it into a
 * request's lead (lead.ts): the pool's pick, the lead-in seconds and the chain before the lead,
 * each from the evaluation seed's own stream, so a request depends on nothing but its seed.
 */
import { MAX_LEADS, beforeDrawProblems, drawBefore, drawLeadSeconds, drawRestSeconds, leadRangeProblems, pickLead, restRangeProblems, type BeforeDraw, type LeadRequest } from '../episode/lead.js';
import { validateGenomeFile, type GenomeFile } from '../files/genome-file.js';
import { leadSpec } from './file-request.js';

export interface LeadConfig {
  /** The lead controller's genome file (its contents: the checkpoint is self-contained). */
  file: GenomeFile;
  /** Lead-in seconds are drawn per evaluation, uniform in [lo, hi). */
  seconds: [number, number];
  /** Where the file was read from (provenance only). */
  path?: string;
  /**
   * A handover pool: more lead controllers. Each evaluation's lead is drawn uniformly from
   * [file, ...others] (lead.ts pickLead), so a candidate learns to take over from every
   * controller a person may switch from (stand, the turners, ...) at random moments.
   */
  others?: LeadFile[];
  /**
   * A chain of earlier controllers before the lead (lead.ts LeadRequest.before), drawn per
   * evaluation from `pool`: what a person pressed before the key that hands over through the
   * lead (e.g. stand or a turn, then 1-2 s of the walker's bridge, then the candidate).
   */
  before?: LeadBefore;
  /**
   * The rest pose after the lead (lead.ts LeadRequest.rest), seconds drawn per evaluation,
   * uniform in [lo, hi): a candidate that takes over from a controller set's bridge via "rest".
   */
  rest?: [number, number];
}

export interface LeadBefore extends BeforeDraw {
  pool: LeadFile[];
}

export interface LeadFile {
  file: GenomeFile;
  path?: string;
}
/** Validates a lead (file and range) at the boundary: from the CLI, the page or a checkpoint. */
export function checkedLead(lead: LeadConfig): LeadConfig {
  const problems = leadRangeProblems(lead.seconds);
  if (problems.length) throw new Error(problems.join('; '));
  const file = validateGenomeFile(lead.file);
  const others = lead.others ?? [];
  if (!Array.isArray(others) || others.length + 1 > MAX_LEADS) throw new Error(`a handover pool holds at most ${MAX_LEADS} leads`);
  return {
    file, seconds: [lead.seconds[0], lead.seconds[1]], ...(lead.path !== undefined ? { path: lead.path } : {}),
    ...(others.length ? { others: others.map(checkedLeadFile) } : {}),
    ...(lead.before ? { before: checkedBefore(lead.before) } : {}),
    ...(lead.rest !== undefined ? { rest: checkedRest(lead.rest) } : {}),
  };
}

function checkedRest(r: [number, number]): [number, number] {
  const problems = restRangeProblems(r);
  if (problems.length) throw new Error(problems.join('; '));
  return [r[0], r[1]];
}

/** The rest seconds after the lead of the evaluation with seed `seed` (0: none). */
export function restSecondsFor(lead: LeadConfig, seed: number): number {
  return lead.rest ? drawRestSeconds(seed, lead.rest) : 0;
}

function checkedLeadFile(o: LeadFile): LeadFile {
  return { file: validateGenomeFile(o.file), ...(o.path !== undefined ? { path: o.path } : {}) };
}

function checkedBefore(b: LeadBefore): LeadBefore {
  const pool = Array.isArray(b.pool) ? b.pool : [];
  const problems = beforeDrawProblems(b, pool.length);
  if (problems.length) throw new Error(problems.join('; '));
  return { pool: pool.map(checkedLeadFile), count: [b.count[0], b.count[1]], seconds: [b.seconds[0], b.seconds[1]] };
}

/** The `before` chain of the evaluation with seed `seed`: which pool file drives each step, and how long. */
export function beforeChainFor(lead: LeadConfig, seed: number): { file: LeadFile; seconds: number }[] {
  const b = lead.before;
  return b ? drawBefore(seed, b.pool.length, b).map((s) => ({ file: b.pool[s.index], seconds: s.seconds })) : [];
}

/** Lead `k` of the pool (0: lead.file). */
export function leadAt(lead: LeadConfig, k: number): LeadFile {
  return k === 0 ? { file: lead.file, ...(lead.path !== undefined ? { path: lead.path } : {}) } : lead.others![k - 1];
}

/** Which lead drives the evaluation with seed `seed`. */
export function leadIndexFor(lead: LeadConfig, seed: number): number {
  return pickLead(seed, 1 + (lead.others?.length ?? 0));
}

/** The lead part of the request with seed `seed`. */
export function leadRequest(lead: LeadConfig, seed: number): LeadRequest {
  const before = beforeChainFor(lead, seed).map((s) => ({ ...leadSpec(s.file.file), seconds: s.seconds }));
  const rest = restSecondsFor(lead, seed);
  return { ...leadSpec(leadAt(lead, leadIndexFor(lead, seed)).file), seconds: drawLeadSeconds(seed, lead.seconds), ...(before.length ? { before } : {}), ...(rest > 0 ? { rest } : {}) };
}

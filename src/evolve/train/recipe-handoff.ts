/**
 * A recipe stage's handoff (recipe.ts, format version 2): the followers that take over after each
 * evaluation of the stage and scale its fitness by how far they get (episode/handoff.ts, as
 * `arachne train --handoff FILE`):
 *   handoff  { files?: [PATH under public/], stages?: [NAME of an earlier stage], seconds?: [lo, hi],
 *              weight?, speed?, at?: [lo, hi] }
 * Files and stage champions are found as a lead's are (recipe-leads.ts): read once when the run is
 * created and kept in its checkpoint, so a resume needs nothing from disk.
 */
import { DEFAULT_HANDOFF_SECONDS, DEFAULT_HANDOFF_SPEED, DEFAULT_HANDOFF_WEIGHT, MAX_FOLLOWERS, handoffProblems } from '../episode/handoff.js';
import type { HandoffConfig } from './handoff-config.js';
import { earlierStage, leadPool, type LeadSources } from './recipe-leads.js';
import type { Recipe } from './recipe-format.js';

/** Problems with stage `k`'s handoff as far as the recipe alone tells ([] when fine). */
export function stageHandoffProblems(recipe: Recipe, k: number): string[] {
  const s = recipe.stages[k];
  const h = s.handoff;
  if (!h) return [];
  const at = `stages.${k}.handoff`;
  const n = (h.files?.length ?? 0) + (h.stages?.length ?? 0);
  if (n < 1 || n > MAX_FOLLOWERS) return [`${at}: names ${n} followers; give 1-${MAX_FOLLOWERS} (files or stages)`];
  const problems = handoffProblems(drawOf(h), s.seconds).map((p) => `${at}: ${p}`);
  (h.stages ?? []).forEach((name, i) => {
    const j = earlierStage(recipe, k, name);
    if (typeof j === 'string') problems.push(`${at}.stages.${i}: ${j}`);
  });
  return problems;
}

/** Stage `k`'s handoff config (undefined: it has none) from the run's `sources`. */
export function stageHandoff(recipe: Recipe, k: number, sources: LeadSources): HandoffConfig | undefined {
  const h = recipe.stages[k].handoff;
  return h ? { pool: leadPool(recipe, k, h, sources), ...drawOf(h) } : undefined;
}

function drawOf(h: NonNullable<Recipe['stages'][number]['handoff']>): Omit<HandoffConfig, 'pool'> {
  const seconds = h.seconds ?? DEFAULT_HANDOFF_SECONDS;
  return {
    seconds: [seconds[0], seconds[1]], weight: h.weight ?? DEFAULT_HANDOFF_WEIGHT, speed: h.speed ?? DEFAULT_HANDOFF_SPEED,
    ...(h.at ? { at: [h.at[0], h.at[1]] as [number, number] } : {}),
  };
}

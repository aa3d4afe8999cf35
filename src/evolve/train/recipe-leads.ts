/**
 * Recipe stages with a lead controller (recipe.ts, format version 2). A stage's
 *
 *   lead  { files?: [PATH, ...], stages?: [STAGE NAME, ...], seconds?: [lo, hi],
 *           before?: { files?: [PATH, ...], stages?: [STAGE NAME, ...], count?: [lo, hi], seconds?: [lo, hi] } }
 *
 * makes every evaluation of that stage start after a lead-in by another controller, as `arachne
 * train --lead FILE [--lead FILE ...]` does (lead-config.ts: the lead and handover pool): the pool is the
 * files, then the champions of the named earlier stages, in that order; each evaluation draws one
 * of them and its lead-in seconds, uniform in `seconds` (default DEFAULT_LEAD_SECONDS, 2-5 s), from
 * its own seed. The *_after_* tasks (stand_after_walk, stop_after_walk, walk_after_stand) need a lead, and at least
 * one lead of the kind they take over from (a mover for stand_after_walk and stop_after_walk, a stander for
 * walk_after_stand). `before` adds a lead-in chain (lead-config.ts LeadConfig.before): per evaluation
 * `count` controllers (default 1-2) of its pool, files then stage champions as above, drive before
 * the lead, `seconds` each (default 1-10 s), as a person's earlier keys do on the page.
 *
 * A lead file is named by its path under public/, the page's root, e.g.
 * "genomes/arachne-stander.json": the page fetches "./" + PATH and the CLI reads public/PATH, for
 * a shipped recipe and a user's recipe file alike (a path has no "." or ".." segment). The files
 * are read once, when a run is created, and kept in its checkpoint (RecipeCheckpoint.leads), so
 * a resume continues exactly even if they change since. A stage champion that a later stage's
 * lead names is kept there too (RecipeCheckpoint.champions): the genome file of its stage's end,
 * created at LEAD_CREATED_AT, because src/evolve reads no clock and a resumed run's checkpoint
 * must equal a straight run's to the bit.
 */
import { validateGenomeFile, type GenomeFile } from '../files/genome-file.js';
import { controllerKind, type ControllerKindName } from '../episode/controller-kinds.js';
import { DEFAULT_LEAD_SECONDS, MAX_LEADS, beforeDrawProblems, leadRangeProblems } from '../episode/lead.js';
import { takesOverFrom, type TaskName } from '../episode/task-registry.js';
import type { LeadConfig, LeadFile } from './lead-config.js';
import type { Recipe, RecipeStage } from './recipe-format.js';

/** A path under public/: segments of letters, digits, '_', '-', '.' (none starting with '.'), ending in .json. */
export const LEAD_PATH = /^([A-Za-z0-9_-][A-Za-z0-9._-]*\/)*[A-Za-z0-9_-][A-Za-z0-9._-]*\.json$/;
/** The creation time of a stage champion's genome file kept as a lead (no clock: see the header). */
export const LEAD_CREATED_AT = '1970-01-01T00:00:00.000Z';

/** What a stage's lead may be drawn from: the run's lead files by path, and the ended stages' champions by stage name. */
export interface LeadSources {
  files: Readonly<Record<string, GenomeFile>>;
  champions: Readonly<Record<string, GenomeFile>>;
}

/** The kind a *_after_* task takes over from; null for the others (any lead will do). */
function handoverFrom(task: TaskName): ControllerKindName | null {
  const from = takesOverFrom(task);
  return from === null ? null : controllerKind(from).name;
}

/** Why these leads cannot train `task` (null: they can): an *_after_* task needs one lead of the kind it takes over from. */
export function leadKindProblem(task: TaskName, kinds: readonly ControllerKindName[]): string | null {
  const want = handoverFrom(task);
  if (want === null || kinds.includes(want)) return null;
  return `${task} takes over from a ${want === 'mover' ? 'mover (walk or turn)' : 'stander'}, and no lead is one (${kinds.length ? kinds.join(', ') : 'none'})`;
}

/** Index of the one stage named `name` before stage `k`, or a problem. */
export function earlierStage(recipe: Recipe, k: number, name: string): number | string {
  const at = recipe.stages.flatMap((s, j) => (s.name === name ? [j] : []));
  if (at.length === 0) return `no stage is named ${name}`;
  if (at.length > 1) return `${at.length} stages are named ${name}`;
  if (at[0] >= k) return `stage ${name} does not come before this one (its champion is a lead only once it has ended)`;
  return at[0];
}

/**
 * Problems with stage `k`'s lead as far as the recipe alone tells ([] when fine): its shape, its
 * stage references, and for a pool of stage champions only, their kinds. `kindOfStage` gives the
 * controller kind a stage trains; `task` is the stage's task.
 */
export function stageLeadProblems(recipe: Recipe, k: number, task: TaskName, kindOfStage: (j: number) => ControllerKindName): string[] {
  const s = recipe.stages[k];
  const at = `stages.${k}`;
  if (!s.lead) return handoverFrom(task) ? [`${at}.task: ${task} is trained from another controller's handover: give the stage a lead (files or earlier stages)`] : [];
  const files = s.lead.files ?? [];
  const refs = s.lead.stages ?? [];
  if (files.length + refs.length === 0) return [`${at}.lead: names no lead (give files or stages)`];
  if (files.length + refs.length > MAX_LEADS) return [`${at}.lead: ${files.length + refs.length} leads; a pool holds at most ${MAX_LEADS}`];
  const problems: string[] = [];
  if (s.lead.seconds) problems.push(...leadRangeProblems(s.lead.seconds).map((p) => `${at}.lead.seconds: ${p}`));
  const kinds: ControllerKindName[] = [];
  refs.forEach((name, i) => {
    const j = earlierStage(recipe, k, name);
    if (typeof j === 'string') problems.push(`${at}.lead.stages.${i}: ${j}`);
    else kinds.push(kindOfStage(j));
  });
  if (problems.length === 0 && files.length === 0) {
    const kind = leadKindProblem(task, kinds);
    if (kind) problems.push(`${at}.lead: ${kind}`);
  }
  const b = s.lead.before;
  if (b) {
    const n = (b.files?.length ?? 0) + (b.stages?.length ?? 0);
    problems.push(...beforeDrawProblems({ count: b.count ?? DEFAULT_BEFORE_COUNT, seconds: b.seconds ?? DEFAULT_BEFORE_SECONDS }, n).map((p) => `${at}.lead.${p}`));
    (b.stages ?? []).forEach((name, i) => {
      const j = earlierStage(recipe, k, name);
      if (typeof j === 'string') problems.push(`${at}.lead.before.stages.${i}: ${j}`);
    });
  }
  return problems;
}

/** A chain's steps and seconds when the recipe does not say: as `train --before`. */
export const DEFAULT_BEFORE_COUNT: readonly [number, number] = [1, 2];
export const DEFAULT_BEFORE_SECONDS: readonly [number, number] = [1, 10];

/** Every lead file the recipe names, once each, in order of appearance. */
export function recipeLeadPaths(recipe: Recipe): string[] {
  return [...new Set(recipe.stages.flatMap((s) => [...(s.lead?.files ?? []), ...(s.lead?.before?.files ?? []), ...(s.handoff?.files ?? [])]))];
}

/** The names of the stages whose champions a later stage's lead names. */
export function leadStageNames(recipe: Recipe): Set<string> {
  return new Set(recipe.stages.flatMap((s) => [...(s.lead?.stages ?? []), ...(s.lead?.before?.stages ?? []), ...(s.handoff?.stages ?? [])]));
}

/**
 * The recipe's lead files, checked, from what was read at their paths (`read`: path -> parsed
 * JSON; other entries are left out). Throws naming the stage and the path: a file not read, one
 * that is not a genome file, or a pool with no lead of the kind its *_after_* task takes over from
 * (the kinds of its stage champions included).
 */
export function checkedLeadFiles(recipe: Recipe, read: Readonly<Record<string, unknown>>, taskOf: (k: number) => TaskName, kindOfStage: (j: number) => ControllerKindName): Record<string, GenomeFile> {
  const files: Record<string, GenomeFile> = {};
  recipe.stages.forEach((s, k) => {
    const named: [string, string[]][] = [['lead.files', s.lead?.files ?? []], ['lead.before.files', s.lead?.before?.files ?? []], ['handoff.files', s.handoff?.files ?? []]];
    for (const [field, paths] of named) {
      paths.forEach((path, i) => {
        if (files[path]) return;
        if (!Object.prototype.hasOwnProperty.call(read, path) || read[path] === undefined) throw new Error(`recipe: stages.${k}.${field}.${i}: ${path} was not read (lead files are paths under public/)`);
        try {
          files[path] = validateGenomeFile(read[path]);
        } catch (err) {
          throw new Error(`recipe: stages.${k}.${field}.${i}: ${path} is not a genome file: ${(err as Error).message}`);
        }
      });
    }
    if (s.lead?.files?.length) {
      const kinds = [...s.lead.files.map((p) => controllerKind(files[p].task).name), ...(s.lead.stages ?? []).map((n) => kindOfStage(recipe.stages.findIndex((t) => t.name === n)))];
      const problem = leadKindProblem(taskOf(k), kinds);
      if (problem) throw new Error(`recipe: stages.${k}.lead: ${problem}`);
    }
  });
  return files;
}

/** The file name `arachne train --recipe` gives stage `j`'s champion in its output directory. */
export function stageFileName(recipe: Recipe, j: number): string {
  return `stage-${j + 1}-${recipe.stages[j].name}.json`;
}

/**
 * Stage `k`'s lead (undefined: it has none) from `sources`. A stage champion's path is its
 * stage file's name (provenance only). Throws if a source is missing: the run keeps them all.
 */
export function stageLead(recipe: Recipe, k: number, sources: LeadSources): LeadConfig | undefined {
  const s: RecipeStage = recipe.stages[k];
  if (!s.lead) return undefined;
  const pool = leadPool(recipe, k, s.lead, sources);
  const seconds = s.lead.seconds ?? DEFAULT_LEAD_SECONDS;
  const b = s.lead.before;
  const count = b?.count ?? DEFAULT_BEFORE_COUNT;
  const bSeconds = b?.seconds ?? DEFAULT_BEFORE_SECONDS;
  return {
    file: pool[0].file, path: pool[0].path, seconds: [seconds[0], seconds[1]], ...(pool.length > 1 ? { others: pool.slice(1) } : {}),
    ...(b ? { before: { pool: leadPool(recipe, k, b, sources), count: [count[0], count[1]], seconds: [bSeconds[0], bSeconds[1]] } } : {}),
  };
}

/** The genome files a lead (or its chain, or a handoff) names: its files, then the named stages' champions. */
export function leadPool(recipe: Recipe, k: number, names: { files?: string[]; stages?: string[] }, sources: LeadSources): LeadFile[] {
  return [
    ...(names.files ?? []).map((path) => {
      const file = sources.files[path];
      if (!file) throw new Error(`recipe: stages.${k}.lead: the lead file ${path} is not in the run`);
      return { file, path };
    }),
    ...(names.stages ?? []).map((name) => {
      const file = sources.champions[name];
      if (!file) throw new Error(`recipe: stages.${k}.lead: stage ${name}'s champion is not in the run`);
      return { file, path: stageFileName(recipe, recipe.stages.findIndex((t) => t.name === name)) };
    }),
  ];
}

/**
 * The Arachne genome file, version 1: one evolved (or imported) controller with everything needed
 * to run it again and to know where it came from. JSON:
 *
 *   format      "arachne-genome"
 *   version     1 (a newer version is refused with a message saying so, never misread)
 *   task        "walk" | "stand" | "turn_left" | "turn_right"
 *   cppn        { network: neataptic Network.toJSON(), genome: the NEAT genome (ids, innovations) }
 *               The genome is the source of truth; the network must agree with it exactly.
 *   substrate   decoder settings (max weight, activations, link flags, passes per tick)
 *   controller  { feedbackSlots: input slots fed the previous output, as the oscillator (the IO scheme) implies:
 *               checked, controller-kinds.ts; oscillator; mirror (optional, absent false: the
 *               controller runs mirrored, left and right legs swapped, hyperneat/mirror.ts);
 *               softStart (optional, seconds, absent 0: its commands are blended in when it
 *               takes over, hyperneat/soft-start.ts); restOffset (optional, absent: none: its
 *               joint outputs are offsets from the rest pose, scaled by it, hyperneat/rest-offset.ts) }
 *   params      { sim, neat }: the parameter trees used (validated strictly by their own modules)
 *   fitness     { value (finite, >= 0, maximised), rules (optional: the task-rules version that
 *               measured it, tasks.ts; absent means 2), math (optional: the math rule that measured
 *               it, src/core/det-math.ts; absent means 'native', Node's Math), terms (named numbers,
 *               for display) }
 *   provenance  { seed, generation, arachneVersion, wasmBuild, createdAt, source, ... }
 *   lead        optional: the controller that drove first in the evaluation that measured
 *               `fitness` (genome, substrate, controller, its provenance, the lead-in seconds
 *               and the range they were drawn from; optionally `before`, the chain of controllers
 *               that drove before it), so a replay can reproduce the fitness
 *   handoff     optional: the follower that took over after it in that evaluation (genome,
 *               substrate, controller, its seconds and their range, the score's weight and speed;
 *               episode/handoff.ts), likewise
 *
 * Loading never evaluates anything from the file, rejects `__proto__` / `constructor` /
 * `prototype` keys anywhere, and reports the first problem with the path of the field.
 */
import * as v from 'valibot';
import type { CppnGenome } from '../genome/genome-types.js';
import type { ControllerSpec } from '../hyperneat/controller.js';
import {
  GENOME_FORMAT, GENOME_LIMITS, GENOME_VERSION, GenomeFileSchema,
} from './genome-schema.js';
import { cppnToNetworkJson, innovationDataOf, networkToCppn } from './neataptic-cppn.js';
import { genomeProblems } from '../neat/genome-ops.js';
import { TASK_RULES_WHEN_ABSENT, type TaskRules } from '../episode/tasks.js';
import { feedbackSlotsFor } from '../episode/controller-kinds.js';
import { MATH_RULE_WHEN_ABSENT, type MathRule } from '../../core/det-math.js';

export type GenomeFile = v.InferOutput<typeof GenomeFileSchema>;
export type GenomeTask = GenomeFile['task'];

/** What runs a file's controller (or its lead's): genome, substrate, IO scheme, and mirror, soft start and rest offset only when set. */
export function controllerSpecOf(c: { genome: CppnGenome; substrate: GenomeFile['substrate']; controller: GenomeFile['controller'] }): ControllerSpec {
  return {
    genome: c.genome, substrate: c.substrate, oscillator: c.controller.oscillator,
    ...(c.controller.mirror ? { mirror: true } : {}), ...(c.controller.softStart ? { softStart: c.controller.softStart } : {}),
    ...(c.controller.restOffset ? { restOffset: c.controller.restOffset } : {}),
  };
}

/** The task rules that measured a file's fitness: a replay scores with them to reproduce it. */
export function fileTaskRules(file: GenomeFile): TaskRules {
  return file.fitness.rules ?? TASK_RULES_WHEN_ABSENT;
}

/** The math rule that measured a file's fitness (files from before the field: Node's Math). */
export function fileMathRule(file: GenomeFile): MathRule {
  return file.fitness.math ?? MATH_RULE_WHEN_ABSENT;
}

/** How the evaluation that measured a file's fitness was run: evaluating the same way reproduces it. */
export interface RecordedEvaluation {
  rules: TaskRules;
  /** Transcendental math (det-math.ts): 'native' reproduces a file from before the rule only in Node. */
  math: MathRule;
  /** Control-phase seconds (10 when the file records none). */
  seconds: number;
  /** Evaluation seed (0 when the file records none). */
  seed: number;
  /** Stall stop in whole seconds; 0: none. */
  stallSeconds: number;
  /** Disturbances (episode.ts), if the evaluation had them. */
  kicks?: { count: number; strength: number };
}

export function recordedEvaluation(file: GenomeFile): RecordedEvaluation {
  const p = file.provenance;
  return { rules: fileTaskRules(file), math: fileMathRule(file), seconds: p.episodeSeconds ?? 10, seed: p.evalSeed ?? 0, stallSeconds: p.stallSeconds ?? 0, ...(p.kicks ? { kicks: { ...p.kicks } } : {}) };
}

export class GenomeFileError extends Error {
  /** Dot path of the offending field ("" for the whole file), e.g. "cppn.genome.connections.3.weight". */
  readonly path: string;
  constructor(path: string, message: string) {
    super(path ? `genome file: ${path}: ${message}` : `genome file: ${message}`);
    this.name = 'GenomeFileError';
    this.path = path;
  }
}

const FORBIDDEN_KEYS = new Set(['__proto__', 'constructor', 'prototype']);

/** Path of the first forbidden key in a plainly parsed value (only run once one was seen). */
function forbiddenPath(value: unknown, path: string[] = [], depth = 0): string | null {
  if (typeof value !== 'object' || value === null || depth > 64) return null;
  for (const k of Object.keys(value)) {
    if (FORBIDDEN_KEYS.has(k)) return [...path, k].join('.');
    const found = forbiddenPath((value as Record<string, unknown>)[k], [...path, k], depth + 1);
    if (found) return found;
  }
  return null;
}

function parseJson(text: string): unknown {
  let forbidden: string | null = null;
  let value: unknown;
  try {
    value = JSON.parse(text, (k, val: unknown) => {
      if (FORBIDDEN_KEYS.has(k)) {
        forbidden = k;
        throw new Error('forbidden key');
      }
      return val;
    });
  } catch (err) {
    if (forbidden !== null) {
      const path = forbiddenPath(JSON.parse(text)) ?? forbidden;
      throw new GenomeFileError(path, `forbidden key "${forbidden}"`);
    }
    throw new GenomeFileError('', `not valid JSON (truncated?): ${(err as Error).message}`);
  }
  return value;
}

function checkHeader(raw: unknown): void {
  if (typeof raw !== 'object' || raw === null || Array.isArray(raw)) throw new GenomeFileError('', 'expected a JSON object');
  const { format, version } = raw as Record<string, unknown>;
  if (format !== GENOME_FORMAT) throw new GenomeFileError('format', `expected "${GENOME_FORMAT}", got ${JSON.stringify(format) ?? 'nothing'}: not an Arachne genome file`);
  if (typeof version === 'number' && Number.isInteger(version) && version > GENOME_VERSION) {
    throw new GenomeFileError('version', `genome file version ${version} is newer than this Arachne supports (${GENOME_VERSION}); update Arachne to load it`);
  }
  if (version !== GENOME_VERSION) throw new GenomeFileError('version', `expected ${GENOME_VERSION}, got ${JSON.stringify(version) ?? 'nothing'}`);
}

/** Rules across fields that the schema cannot express. */
function checkSemantics(file: GenomeFile): void {
  const g = file.cppn.genome as CppnGenome;
  const problems = genomeProblems(g);
  if (problems.length > 0) throw new GenomeFileError('cppn.genome', problems.slice(0, 5).join('; '));
  const kinds = (k: string): number => g.nodes.filter((n) => n.kind === k).length;
  if (kinds('input') !== 6 || kinds('bias') !== 1 || kinds('output') !== 2) {
    throw new GenomeFileError('cppn.genome.nodes', `a substrate CPPN has 6 inputs, 1 bias and 2 outputs; found ${kinds('input')}, ${kinds('bias')}, ${kinds('output')}`);
  }
  let fromNetwork: CppnGenome;
  try {
    fromNetwork = networkToCppn(file.cppn.network, innovationDataOf(g));
  } catch (err) {
    throw new GenomeFileError('cppn.network', `does not match cppn.genome: ${(err as Error).message}`);
  }
  const diff = firstDifference(fromNetwork, g);
  if (diff) throw new GenomeFileError(`cppn.network`, `disagrees with cppn.genome at ${diff}`);
  if (file.lead) {
    const leadProblems = genomeProblems(file.lead.genome as CppnGenome);
    if (leadProblems.length > 0) throw new GenomeFileError('lead.genome', leadProblems.slice(0, 5).join('; '));
    const [lo, hi] = file.lead.secondsRange;
    if (lo > hi) throw new GenomeFileError('lead.secondsRange', `lo ${lo} > hi ${hi}`);
    (file.lead.before ?? []).forEach((b, i) => {
      const p = genomeProblems(b.genome as CppnGenome);
      if (p.length > 0) throw new GenomeFileError(`lead.before[${i}].genome`, p.slice(0, 5).join('; '));
    });
  }
  if (file.handoff) {
    const p = genomeProblems(file.handoff.genome as CppnGenome);
    if (p.length > 0) throw new GenomeFileError('handoff.genome', p.slice(0, 5).join('; '));
    const [lo, hi] = file.handoff.secondsRange;
    if (lo > hi) throw new GenomeFileError('handoff.secondsRange', `lo ${lo} > hi ${hi}`);
  }
  // The IO scheme decides which slots feed back (sensors.ts observe); the field records it, and must agree.
  const controllers: [string, GenomeFile['controller']][] = [
    ['controller', file.controller],
    ...(file.lead ? [['lead.controller', file.lead.controller] as [string, GenomeFile['controller']]] : []),
    ...(file.lead?.before ?? []).map((b, i) => [`lead.before[${i}].controller`, b.controller] as [string, GenomeFile['controller']]),
    ...(file.handoff ? [['handoff.controller', file.handoff.controller] as [string, GenomeFile['controller']]] : []),
  ];
  for (const [path, c] of controllers) {
    const want = feedbackSlotsFor(c.oscillator);
    if (c.feedbackSlots.length !== want.length || c.feedbackSlots.some((s, i) => s !== want[i])) {
      throw new GenomeFileError(`${path}.feedbackSlots`, `the '${c.oscillator}' scheme feeds back slots [${want.join(', ')}], the file says [${c.feedbackSlots.join(', ')}]`);
    }
  }
}

function firstDifference(a: CppnGenome, b: CppnGenome): string | null {
  if (a.nodes.length !== b.nodes.length) return 'nodes (count)';
  if (a.connections.length !== b.connections.length) return 'connections (count)';
  for (let i = 0; i < a.nodes.length; i++) {
    for (const k of ['id', 'kind', 'activation', 'slope', 'shift', 'splitY'] as const) {
      if (a.nodes[i][k] !== b.nodes[i][k]) return `node id ${b.nodes[i].id} (${k})`;
    }
  }
  for (let i = 0; i < a.connections.length; i++) {
    for (const k of ['innovation', 'from', 'to', 'weight', 'enabled', 'recurrent'] as const) {
      if (a.connections[i][k] !== b.connections[i][k]) return `connection ${b.connections[i].innovation} (${k})`;
    }
  }
  return null;
}

/** Validate an already parsed value (e.g. from IndexedDB) as a genome file. */
export function validateGenomeFile(raw: unknown): GenomeFile {
  checkHeader(raw);
  const result = v.safeParse(GenomeFileSchema, raw);
  if (!result.success) {
    const issue = result.issues[0];
    const path = v.getDotPath(issue) ?? '';
    const more = result.issues.length > 1 ? ` (and ${result.issues.length - 1} more problems)` : '';
    throw new GenomeFileError(path, `${issue.message}${more}`);
  }
  checkSemantics(result.output);
  return result.output;
}

/** Parse and validate genome file text. Throws GenomeFileError naming the field. */
export function parseGenomeFile(text: string): GenomeFile {
  if (typeof text !== 'string') throw new GenomeFileError('', 'expected text');
  if (text.length > GENOME_LIMITS.textChars) {
    throw new GenomeFileError('', `file is ${text.length} characters; the limit is ${GENOME_LIMITS.textChars}`);
  }
  return validateGenomeFile(parseJson(text));
}

/** Serialize a genome file; validates first, so an invalid file is never written. */
export function serializeGenomeFile(file: GenomeFile): string {
  const checked = validateGenomeFile(JSON.parse(JSON.stringify(file)));
  return `${JSON.stringify(checked, null, 2)}\n`;
}

/** What a caller supplies; format, version and the neataptic network are filled in. */
export type GenomeFileInput = Omit<GenomeFile, 'format' | 'version' | 'cppn'> & { genome: CppnGenome };

export function createGenomeFile(input: GenomeFileInput): GenomeFile {
  const { genome, ...rest } = input;
  return validateGenomeFile({
    format: GENOME_FORMAT,
    version: GENOME_VERSION,
    ...rest,
    cppn: { network: cppnToNetworkJson(genome), genome },
  });
}

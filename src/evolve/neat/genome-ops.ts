/**
 * Genome-level helpers shared by mutation, crossover and speciation: the seed CPPN, copying,
 * canonical gene order, MultiNEAT's dead-end test, the compatibility distance, and a validity check.
 *
 * Canonical order (MultiNEAT Genome::SortGenes): nodes by id, connections by innovation. Every
 * operator here returns genomes in that order, because the distance and crossover walk the
 * connection lists in step, and CompiledCppn takes its input order (bias last) from node order.
 */
import type { ConnectionGene, CppnGenome, NodeGene } from '../genome/genome-types.js';
import type { Rng } from '../../core/rng.js';
import type { NeatParams } from './params.js';

/**
 * MultiNEAT `Genome(0, cppnInputs, 0, cppnOutputs, FS_NEAT=false, output, hidden, seedType=0)`:
 * inputs 1..n-1, bias n, outputs n+1..n+m, every input (bias included) linked to every output,
 * innovations numbered output-major from 1. Weights are 0 here; `randomizeWeights` sets them.
 * Outputs start at A = (minA+maxA)/2 (3.5 with the defaults) and splitY 1; inputs at splitY 0.
 */
export function seedGenome(params: Readonly<NeatParams>): CppnGenome {
  const nIn = params.cppnInputs;
  const nodes: NodeGene[] = [];
  for (let id = 1; id <= nIn; id++) {
    nodes.push({ id, kind: id === nIn ? 'bias' : 'input', activation: 'linear', slope: 1, shift: 0, splitY: 0 });
  }
  const slope = (params.minActivationA + params.maxActivationA) / 2;
  const shift = (params.minActivationB + params.maxActivationB) / 2;
  for (let o = 0; o < params.cppnOutputs; o++) {
    nodes.push({ id: nIn + 1 + o, kind: 'output', activation: params.seedOutputActivation, slope, shift, splitY: 1 });
  }
  const connections: ConnectionGene[] = [];
  let innovation = 1;
  for (let o = 0; o < params.cppnOutputs; o++) {
    for (let i = 1; i <= nIn; i++) {
      connections.push({ innovation: innovation++, from: i, to: nIn + 1 + o, weight: 0, enabled: true, recurrent: false });
    }
  }
  return { nodes, connections };
}

/** Every link weight uniform in [-range, range] (MultiNEAT Randomize_LinkWeights). In place. */
export function randomizeWeights(g: CppnGenome, range: number, rng: Rng): void {
  for (const c of g.connections) c.weight = rng.uniform(-1, 1) * range;
}

export function cloneGenome(g: CppnGenome): CppnGenome {
  return { nodes: g.nodes.map((n) => ({ ...n })), connections: g.connections.map((c) => ({ ...c })) };
}

/**
 * A string that two genomes share iff they are the same network: CompiledCppn computes the same
 * function from both, to the bit. It holds the nodes in order (id, kind, activation, slope, shift)
 * and the enabled links in order (from, to, weight), numbers written shortest-round-trip (exact
 * for doubles, -0 kept apart). Left out, because evaluation never reads them: innovation numbers,
 * splitY, the recurrent flag and disabled links (they shape later mutations and crossovers only).
 */
export function networkKey(g: CppnGenome): string {
  const num = (x: number): string => (Object.is(x, -0) ? '-0' : String(x));
  let k = '';
  for (const n of g.nodes) k += `${n.id} ${n.kind} ${n.activation} ${num(n.slope)} ${num(n.shift)};`;
  k += '|';
  for (const c of g.connections) if (c.enabled) k += `${c.from} ${c.to} ${num(c.weight)};`;
  return k;
}

/** Freeze a genome deeply: the current generation is shared with callers and must not change under them. */
export function freezeGenome(g: CppnGenome): CppnGenome {
  for (const n of g.nodes) Object.freeze(n);
  for (const c of g.connections) Object.freeze(c);
  Object.freeze(g.nodes);
  Object.freeze(g.connections);
  return Object.freeze(g);
}

/** Canonical order, in place. */
export function sortGenes(g: CppnGenome): CppnGenome {
  g.nodes.sort((a, b) => a.id - b.id);
  g.connections.sort((a, b) => a.innovation - b.innovation);
  return g;
}

export const isInputKind = (n: NodeGene): boolean => n.kind === 'input' || n.kind === 'bias';

/**
 * MultiNEAT Genome::HasDeadEnds: a hidden neuron with no incoming or no outgoing link (self-loops
 * and links from the bias do not count as incoming; self-loops do not count as outgoing), or an
 * output with exactly one link in and one link out (a lonely self-loop), or, for a single-output
 * genome, an output with no links at all. Such offspring are discarded and bred again.
 */
export function hasDeadEnds(g: CppnGenome): boolean {
  const kind = new Map(g.nodes.map((n) => [n.id, n.kind]));
  const inCount = new Map<number, number>();
  const outCount = new Map<number, number>();
  const realIn = new Set<number>();
  const realOut = new Set<number>();
  for (const c of g.connections) {
    inCount.set(c.to, (inCount.get(c.to) ?? 0) + 1);
    outCount.set(c.from, (outCount.get(c.from) ?? 0) + 1);
    if (c.from === c.to) continue;
    if (kind.get(c.from) !== 'bias') realIn.add(c.to);
    realOut.add(c.from);
  }
  const outputs = g.nodes.filter((n) => n.kind === 'output');
  for (const n of g.nodes) {
    if (n.kind === 'hidden' && (!realIn.has(n.id) || !realOut.has(n.id))) return true;
    if (n.kind !== 'output') continue;
    const i = inCount.get(n.id) ?? 0;
    const o = outCount.get(n.id) ?? 0;
    if (i === 1 && o === 1) return true;
    if (outputs.length === 1 && i === 0 && o === 0) return true;
  }
  return false;
}

/**
 * MultiNEAT Genome::CompatibilityDistance (no size normalisation):
 *   excessCoeff*E + disjointCoeff*D + weightDiffCoeff*mean|dw| (matching links)
 *   + activationADiffCoeff*mean|dA| + activationBDiffCoeff*mean|dB|
 *   + activationFunctionDiffCoeff*(matching non-input neurons whose activation differs)/(matching neurons).
 * Excess genes are those past the end of the shorter innovation list. Both genomes must be sorted.
 */
export function compatibilityDistance(a: CppnGenome, b: CppnGenome, p: Readonly<NeatParams>): number {
  const ca = a.connections;
  const cb = b.connections;
  let i = 0;
  let j = 0;
  let excess = 0;
  let disjoint = 0;
  let matching = 0;
  let weightDiff = 0;
  while (i < ca.length || j < cb.length) {
    if (i >= ca.length) { excess++; j++; }
    else if (j >= cb.length) { excess++; i++; }
    else if (ca[i].innovation === cb[j].innovation) { matching++; weightDiff += Math.abs(ca[i].weight - cb[j].weight); i++; j++; }
    else if (ca[i].innovation < cb[j].innovation) { disjoint++; i++; }
    else { disjoint++; j++; }
  }
  const other = new Map(b.nodes.map((n) => [n.id, n]));
  let neurons = 0;
  let dA = 0;
  let dB = 0;
  let dAct = 0;
  for (const n of a.nodes) {
    if (isInputKind(n)) continue;
    const m = other.get(n.id);
    if (!m) continue;
    neurons++;
    dA += Math.abs(n.slope - m.slope);
    dB += Math.abs(n.shift - m.shift);
    if (n.activation !== m.activation) dAct++;
  }
  const links = matching || 1;
  const nn = neurons || 1;
  return p.excessCoeff * excess + p.disjointCoeff * disjoint + p.weightDiffCoeff * (weightDiff / links)
    + p.activationADiffCoeff * (dA / nn) + p.activationBDiffCoeff * (dB / nn)
    + p.activationFunctionDiffCoeff * (dAct / nn);
}

/**
 * Structural problems of a genome (empty list = valid): duplicate node ids or innovations, a
 * duplicate from->to pair, links to missing nodes or into inputs/bias, genes out of canonical order.
 */
export function genomeProblems(g: CppnGenome): string[] {
  const problems: string[] = [];
  const kinds = new Map<number, NodeGene['kind']>();
  g.nodes.forEach((n, k) => {
    if (kinds.has(n.id)) problems.push(`duplicate node id ${n.id}`);
    kinds.set(n.id, n.kind);
    if (k > 0 && g.nodes[k - 1].id >= n.id) problems.push(`nodes not sorted by id at ${n.id}`);
  });
  const innovations = new Set<number>();
  const pairs = new Set<string>();
  g.connections.forEach((c, k) => {
    if (innovations.has(c.innovation)) problems.push(`duplicate innovation ${c.innovation}`);
    innovations.add(c.innovation);
    const pair = `${c.from}>${c.to}`;
    if (pairs.has(pair)) problems.push(`duplicate link ${pair}`);
    pairs.add(pair);
    if (k > 0 && g.connections[k - 1].innovation >= c.innovation) problems.push(`links not sorted at innovation ${c.innovation}`);
    if (!kinds.has(c.from)) problems.push(`link ${c.innovation} from missing node ${c.from}`);
    const tk = kinds.get(c.to);
    if (tk === undefined) problems.push(`link ${c.innovation} to missing node ${c.to}`);
    else if (tk === 'input' || tk === 'bias') problems.push(`link ${c.innovation} into input ${c.to}`);
    if (!Number.isFinite(c.weight)) problems.push(`link ${c.innovation} has weight ${c.weight}`);
  });
  return problems;
}

/** Index of a draw from `weights` in proportion to them (MultiNEAT RNG::Roulette, zero weights never drawn). */
export function roulette(weights: readonly number[], rng: Rng): number {
  let total = 0;
  for (const w of weights) total += w;
  if (!(total > 0)) throw new RangeError('roulette: no positive weight');
  const r = rng.next() * total;
  let acc = 0;
  let last = -1;
  for (let k = 0; k < weights.length; k++) {
    if (weights[k] <= 0) continue;
    acc += weights[k];
    last = k;
    if (r < acc) return k;
  }
  return last; // only reached through rounding at the top end
}

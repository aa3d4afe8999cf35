/**
 * NEAT crossover aligned by innovation number, after MultiNEAT Genome::Mate.
 *
 * Matching genes (same innovation) come from a random parent (multipoint) or take the mean weight
 * (averaging; MultiNEAT picks averaging with probability 1 - MultipointCrossoverRate). Disjoint and
 * excess genes come only from the fitter parent; on equal fitness the genome with fewer links is
 * "fitter" (smaller networks preferred), and on equal size a coin decides. An interspecies mating
 * keeps the disjoint and excess genes of both parents.
 *
 * Disabled genes (NEAT's rule, not MultiNEAT's): a matching gene disabled in either parent is
 * disabled in the baby with probability `disableInheritanceProb` (the paper's 0.75) and enabled
 * otherwise, so a link disabled by a split can come back; a disjoint or excess gene keeps its state.
 *
 * Inputs and the bias come from the mother; each output neuron from a random parent (so its
 * activation and slope are inherited); a hidden neuron is taken, from a random parent when both
 * have it, the first time an inherited link needs it. A link whose from->to pair the baby already
 * has is skipped.
 */
import type { ConnectionGene, CppnGenome, NodeGene } from '../genome/genome-types.js';
import type { Rng } from '../../core/rng.js';
import { isInputKind, sortGenes } from './genome-ops.js';

export interface Parent {
  genome: CppnGenome;
  /** Raw fitness, used only to decide which parent is fitter. */
  fitness: number;
}

export interface CrossoverOptions {
  /** Average the weights of matching genes instead of picking one parent's gene. */
  average: boolean;
  /** Mother and father are from different species: inherit disjoint/excess genes from both. */
  interspecies: boolean;
  /** Probability that a matching gene disabled in either parent is disabled in the baby. @default 0.75 */
  disableInheritanceProb?: number;
}

export function crossover(mum: Parent, dad: Parent, opts: CrossoverOptions, rng: Rng): CppnGenome {
  const m = mum.genome;
  const d = dad.genome;
  const mumBetter = fitterIsMum(mum, dad, rng);

  const nodes: NodeGene[] = m.nodes.filter(isInputKind).map((n) => ({ ...n }));
  const dadOutputs = d.nodes.filter((n) => n.kind === 'output');
  m.nodes.filter((n) => n.kind === 'output').forEach((n, k) => {
    const pick = rng.chance(0.5) || !dadOutputs[k] ? n : dadOutputs[k];
    nodes.push({ ...pick });
  });
  const babyNodes = new Set(nodes.map((n) => n.id));
  const mumNodes = new Map(m.nodes.map((n) => [n.id, n]));
  const dadNodes = new Map(d.nodes.map((n) => [n.id, n]));
  const inherit = (id: number): void => {
    if (babyNodes.has(id)) return;
    const a = mumNodes.get(id);
    const b = dadNodes.get(id);
    const pick = a && b ? (rng.chance(0.5) ? a : b) : (a ?? b);
    if (!pick) throw new Error(`crossover: link refers to node ${id} that neither parent has`);
    nodes.push({ ...pick });
    babyNodes.add(id);
  };

  const connections: ConnectionGene[] = [];
  const pairs = new Set<string>();
  const take = (gene: ConnectionGene, fromFitter: boolean): void => {
    if (!fromFitter && !opts.interspecies) return;
    const pair = `${gene.from}>${gene.to}`;
    if (pairs.has(pair)) return;
    pairs.add(pair);
    connections.push({ ...gene });
    inherit(gene.from);
    inherit(gene.to);
  };

  const disableProb = opts.disableInheritanceProb ?? 0.75;
  const cm = m.connections;
  const cd = d.connections;
  let i = 0;
  let j = 0;
  while (i < cm.length || j < cd.length) {
    if (i >= cm.length) take(cd[j++], !mumBetter);
    else if (j >= cd.length) take(cm[i++], mumBetter);
    else if (cm[i].innovation === cd[j].innovation) {
      let gene: ConnectionGene;
      if (opts.average) gene = { ...cm[i], weight: (cm[i].weight + cd[j].weight) / 2 };
      else gene = rng.chance(0.5) ? cm[i] : cd[j];
      if (!cm[i].enabled || !cd[j].enabled) gene = { ...gene, enabled: !rng.chance(disableProb) };
      take(gene, true);
      i++;
      j++;
    } else if (cm[i].innovation < cd[j].innovation) take(cm[i++], mumBetter);
    else take(cd[j++], !mumBetter);
  }
  return sortGenes({ nodes, connections });
}

function fitterIsMum(mum: Parent, dad: Parent, rng: Rng): boolean {
  if (mum.fitness !== dad.fitness) return mum.fitness > dad.fitness;
  const a = mum.genome.connections.length;
  const b = dad.genome.connections.length;
  if (a !== b) return a < b;
  return rng.chance(0.5);
}

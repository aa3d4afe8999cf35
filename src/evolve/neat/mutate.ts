/**
 * NEAT mutation operators, after MultiNEAT Genome::Mutate_* and Species::MutateGenome.
 *
 * Each operator changes the genome in place and returns whether it did anything; `mutateGenome`
 * draws ONE operator by roulette over the *Prob weights and redraws until one succeeds (MultiNEAT:
 * mutations are mutually exclusive, and a baby is always changed by at least one).
 *
 * Structural operators ask the InnovationDb for markings, so identical mutations within a
 * generation line up in crossover. All genomes stay in canonical order (genome-ops.ts).
 */
import { MULTINEAT_ACTIVATION_ORDER } from '../genome/activations.js';
import type { ActivationName, ConnectionGene, CppnGenome, NodeGene } from '../genome/genome-types.js';
import type { Rng } from '../../core/rng.js';
import { hasDeadEnds, isInputKind, roulette, sortGenes } from './genome-ops.js';
import type { InnovationDb } from './innovation.js';
import type { NeatParams } from './params.js';

type P = Readonly<NeatParams>;

/** Redraws allowed before mutateGenome reports failure (a genome where every operator fails). */
const MAX_MUTATION_DRAWS = 64;

/** A random activation drawn by the activationProbs weights (MultiNEAT GetRandomActivation). */
export function randomActivation(p: P, rng: Rng): ActivationName {
  return MULTINEAT_ACTIVATION_ORDER[roulette(MULTINEAT_ACTIVATION_ORDER.map((n) => p.activationProbs[n]), rng)];
}

/** One mutation, chosen by roulette and redrawn until it succeeds. */
export function mutateGenome(g: CppnGenome, p: P, db: InnovationDb, rng: Rng): boolean {
  const ops: Array<[number, () => boolean]> = [
    [p.mutateAddNeuronProb, () => mutateAddNeuron(g, p, db, rng)],
    [p.mutateAddLinkProb, () => mutateAddLink(g, p, db, rng)],
    [p.mutateRemSimpleNeuronProb, () => mutateRemoveSimpleNeuron(g, db, rng)],
    [p.mutateRemLinkProb, () => mutateRemoveLink(g, rng)],
    [p.mutateNeuronActivationTypeProb, () => mutateActivationType(g, p, rng)],
    [p.mutateWeightsProb, () => (mutateWeights(g, p, rng), true)],
    [p.mutateActivationAProb, () => (mutateActivationA(g, p, rng), true)],
    [p.mutateActivationBProb, () => (mutateActivationB(g, p, rng), true)],
  ];
  const weights = ops.map(([w]) => w);
  if (!weights.some((w) => w > 0)) return false;
  for (let k = 0; k < MAX_MUTATION_DRAWS; k++) if (ops[roulette(weights, rng)][1]()) return true;
  return false;
}

/**
 * Split a random enabled link a->b into a->new (weight 1) and new->b (the old weight); the old link
 * stays in the genome, disabled (NEAT: the split gene is disabled, not deleted, so the child still
 * lines up with its parent gene for gene and stays within the compatibility threshold of it).
 */
export function mutateAddNeuron(g: CppnGenome, p: P, db: InnovationDb, rng: Rng): boolean {
  const links = g.connections;
  const byId = new Map(g.nodes.map((n) => [n.id, n]));
  const candidates = links.filter((c) => c.enabled);
  if (candidates.length === 0) return false;
  let chosen: ConnectionGene | undefined;
  for (let tries = 0; tries < 32 && !chosen; tries++) {
    const c = candidates[rng.int(candidates.length)];
    if (byId.get(c.from)?.kind === 'bias') {
      if (candidates.length === 1) return false;
      continue; // splitting a bias link would only put a constant through a neuron
    }
    if (c.recurrent && !p.splitRecurrent) continue;
    if (c.from === c.to && !p.splitLoopedRecurrent) continue;
    chosen = c;
  }
  if (!chosen) return false;
  const { from, to } = chosen;
  const m = db.splitLink(from, to, (id) => byId.has(id));
  const splitY = (byId.get(from)!.splitY + byId.get(to)!.splitY) / 2;
  const slope = rng.uniform(0, 1) * (p.maxActivationA - p.minActivationA) + p.minActivationA;
  const shift = rng.uniform(0, 1) * (p.maxActivationB - p.minActivationB) + p.minActivationB;
  g.nodes.push({ id: m.nodeId, kind: 'hidden', activation: randomActivation(p, rng), slope, shift, splitY });
  const split = chosen;
  g.connections = links.map((c) => (c === split ? { ...c, enabled: false } : c));
  const base = { enabled: true, recurrent: chosen.recurrent };
  g.connections.push({ innovation: m.inInnovation, from, to: m.nodeId, weight: 1, ...base });
  g.connections.push({ innovation: m.outInnovation, from: m.nodeId, to, weight: chosen.weight, ...base });
  sortGenes(g);
  return true;
}

/**
 * A new link between unconnected neurons: forward (source splitY <= target splitY, never out of an
 * output, never closing a cycle), recurrent (backward), or a self-loop, by recurrentProb /
 * recurrentLoopProb; up to linkTries attempts. The weight is U(-1,1) * newLinkWeightRange, or
 * weightReplacementMaxPower when that is 0.
 */
export function mutateAddLink(g: CppnGenome, p: P, db: InnovationDb, rng: Rng): boolean {
  const nodes = g.nodes;
  const targets = nodes.filter((n) => !isInputKind(n));
  if (targets.length === 0) return false;
  const linked = new Set(g.connections.map((c) => `${c.from}>${c.to}`));
  const has = (a: NodeGene, b: NodeGene): boolean => linked.has(`${a.id}>${b.id}`);
  const recurrent = rng.chance(p.recurrentProb);
  const looped = recurrent && rng.chance(p.recurrentLoopProb);
  const fromBias = !recurrent && rng.chance(p.mutateAddLinkFromBiasProb);
  let pair: [NodeGene, NodeGene] | undefined;
  const attempt = (draw: () => [NodeGene, NodeGene], bad: (a: NodeGene, b: NodeGene) => boolean): void => {
    for (let t = 0; t < p.linkTries && !pair; t++) {
      const [a, b] = draw();
      if (!bad(a, b)) pair = [a, b];
    }
  };
  if (looped) {
    attempt(() => { const n = rng.pick(targets); return [n, n]; }, has);
  } else if (recurrent) {
    attempt(() => [rng.pick(targets), rng.pick(targets)], (a, b) => a.splitY <= b.splitY || a === b || has(a, b));
  } else {
    const bias = nodes.find((n) => n.kind === 'bias');
    if (fromBias && bias) attempt(() => [bias, rng.pick(targets)], has);
    // Forward means forward: a link that would close a cycle of forward links (b already reaches a,
    // e.g. two hidden neurons of equal splitY linked both ways) is refused, so recurrentProb 0 gives
    // feed-forward networks.
    attempt(() => [rng.pick(nodes), rng.pick(targets)],
      (a, b) => a.splitY > b.splitY || a === b || a.kind === 'output' || has(a, b) || reaches(g, b.id, a.id));
  }
  if (!pair) return false;
  const [a, b] = pair;
  const weight = clamp(rng.uniform(-1, 1) * (p.newLinkWeightRange || p.weightReplacementMaxPower), -p.maxWeight, p.maxWeight);
  g.connections.push({ innovation: db.linkInnovation(a.id, b.id), from: a.id, to: b.id, weight, enabled: true, recurrent });
  sortGenes(g);
  return true;
}

/**
 * Remove one random link (uniform; MultiNEAT's index formula never picks the last link), redrawn up
 * to 128 times until the result keeps at least one link and has no dead ends. Dangling neurons are
 * not pruned here, which is why dead-end offspring are rejected.
 */
export function mutateRemoveLink(g: CppnGenome, rng: Rng): boolean {
  if (g.connections.length < 2) return false;
  for (let tries = 0; tries < 128; tries++) {
    const drop = rng.int(g.connections.length);
    const candidate = { nodes: g.nodes, connections: g.connections.filter((_, k) => k !== drop) };
    if (!hasDeadEnds(candidate)) {
      g.connections = candidate.connections;
      return true;
    }
  }
  return false;
}

/**
 * Replace a hidden neuron that has exactly one link in (a->n) and one out (n->b) by a link a->b. If
 * the genome holds a->b disabled (typically the link the neuron was split from), it is enabled again
 * with its own weight, undoing the split; otherwise a new a->b gets the in-link's weight.
 */
export function mutateRemoveSimpleNeuron(g: CppnGenome, db: InnovationDb, rng: Rng): boolean {
  const simple = g.nodes.filter((n) => n.kind === 'hidden'
    && g.connections.filter((c) => c.to === n.id).length === 1
    && g.connections.filter((c) => c.from === n.id).length === 1);
  if (simple.length === 0) return false;
  const n = rng.pick(simple);
  const inLink = g.connections.find((c) => c.to === n.id)!;
  const outLink = g.connections.find((c) => c.from === n.id)!;
  const from = inLink.from;
  const to = outLink.to;
  const existing = g.connections.find((c) => c.from === from && c.to === to);
  const bypass = from !== n.id && !existing;
  g.nodes = g.nodes.filter((x) => x !== n);
  g.connections = g.connections.filter((c) => c.from !== n.id && c.to !== n.id)
    .map((c) => (c === existing && !c.enabled ? { ...c, enabled: true } : c));
  if (bypass) {
    g.connections.push({
      innovation: db.linkInnovation(from, to), from, to, weight: inLink.weight, enabled: true,
      recurrent: inLink.recurrent || outLink.recurrent || from === to,
    });
  }
  sortGenes(g);
  return true;
}

/**
 * A random non-input neuron (outputs included, as in MultiNEAT) gets a random activation. Drawing
 * the one it has changes nothing and counts as a failure, so mutateGenome draws again.
 */
export function mutateActivationType(g: CppnGenome, p: P, rng: Rng): boolean {
  const candidates = g.nodes.filter((n) => !isInputKind(n));
  if (candidates.length === 0) return false;
  const n = rng.pick(candidates);
  const old = n.activation;
  n.activation = randomActivation(p, rng);
  return n.activation !== old;
}

/**
 * MultiNEAT Mutate_LinkWeights. A severe mutation replaces ~10% and perturbs ~70% of the links;
 * otherwise the newest 5% (the genome tail) are perturbed with probability 0.2, and the rest are
 * perturbed with probability weightMutationRate (half the time 10% of them are replaced instead).
 * Perturb: w += U(-1,1)*weightMutationMaxPower; replace: w = U(-1,1)*weightReplacementMaxPower;
 * clamp to +-maxWeight. With weightReplacementRate > 0, the NEAT paper's scheme instead: every link is
 * replaced with that probability and perturbed otherwise (no severe or tail cases).
 */
export function mutateWeights(g: CppnGenome, p: P, rng: Rng): void {
  if (p.weightReplacementRate > 0) {
    // The NEAT paper's scheme: every link, replaced with probability weightReplacementRate, else perturbed.
    for (const c of g.connections) {
      const w = rng.next() < p.weightReplacementRate ? rng.uniform(-1, 1) * p.weightReplacementMaxPower
        : c.weight + rng.uniform(-1, 1) * p.weightMutationMaxPower;
      c.weight = clamp(w, -p.maxWeight, p.maxWeight);
    }
    return;
  }
  const tail = Math.floor(g.connections.length * 0.95);
  const severe = rng.chance(p.mutateWeightsSevereProb);
  g.connections.forEach((c, i) => {
    let soft: number;
    let hard: number;
    if (severe) { soft = 0.3; hard = 0.1; }
    else if (i > tail) { soft = 0.8; hard = 0; }
    else if (rng.chance(0.5)) { soft = 1 - p.weightMutationRate; hard = 1 - p.weightMutationRate - 0.1; }
    else { soft = 1 - p.weightMutationRate; hard = soft; }
    const r = rng.next();
    let w = c.weight;
    if (r > soft) w += rng.uniform(-1, 1) * p.weightMutationMaxPower;
    else if (r > hard) w = rng.uniform(-1, 1) * p.weightReplacementMaxPower;
    c.weight = clamp(w, -p.maxWeight, p.maxWeight);
  });
}

/** Every non-input neuron: A += U(-1,1)*activationAMutationMaxPower, clamped to [minA, maxA]. */
export function mutateActivationA(g: CppnGenome, p: P, rng: Rng): void {
  for (const n of g.nodes) {
    if (!isInputKind(n)) n.slope = clamp(n.slope + rng.uniform(-1, 1) * p.activationAMutationMaxPower, p.minActivationA, p.maxActivationA);
  }
}

/** Every non-input neuron: B += U(-1,1)*activationBMutationMaxPower, clamped to [minB, maxB]. */
export function mutateActivationB(g: CppnGenome, p: P, rng: Rng): void {
  for (const n of g.nodes) {
    if (!isInputKind(n)) n.shift = clamp(n.shift + rng.uniform(-1, 1) * p.activationBMutationMaxPower, p.minActivationB, p.maxActivationB);
  }
}

/**
 * Whether node `from` reaches node `to` along the genome's forward (non-recurrent) links, disabled
 * ones too (crossover may enable them). Loops through a recurrent link are recurrence by design.
 */
function reaches(g: CppnGenome, from: number, to: number): boolean {
  if (from === to) return true;
  const seen = new Set<number>([from]);
  const stack = [from];
  while (stack.length > 0) {
    const n = stack.pop()!;
    for (const c of g.connections) {
      if (c.from !== n || c.recurrent || seen.has(c.to)) continue;
      if (c.to === to) return true;
      seen.add(c.to);
      stack.push(c.to);
    }
  }
  return false;
}

function clamp(x: number, lo: number, hi: number): number {
  return x < lo ? lo : x > hi ? hi : x;
}

/**
 * A CPPN as a neataptic `Network`: the exchange format stored in genome files next to the NEAT
 * genome, so a CPPN can be opened with neataptic's tools (graph drawing, JSON) by anyone.
 *
 * neataptic is only the container. It does not evaluate Arachne's CPPNs: its activation runs
 * nodes one after another in list order and adds node biases, while MultiNEAT (and CompiledCppn)
 * runs 8 synchronous passes without biases. What neataptic has no field for lives in
 * CppnInnovationData: node ids, MultiNEAT's slope A / shift B / split-y, innovation numbers,
 * recurrent flags and disabled genes.
 *
 * Activations are registered in neataptic's `methods.activation` under fixed names
 * (ARACHNE_SIGNED_SIGMOID, ...). neataptic saves a node's squash as `squash.name` and loads it by
 * looking that name up, so each function's `name` is set explicitly: a minifier renames
 * functions, and a renamed squash would load as undefined ("this.squash is not a function").
 * The registered functions use A = 1, B = 0; the real A and B are in the innovation data.
 *
 * neataptic's constructors draw Math.random for initial weights and biases. fromJSON overwrites
 * every one of them, and nothing Arachne computes reads a neataptic value that was not set from
 * the genome, so those draws never reach a result.
 */
import neataptic, { type NeatapticNetworkJson, type Network, type Squash } from 'neataptic';
import { ACTIVATIONS, ACTIVATION_NAMES, isActivationName } from '../genome/activations.js';
import type { ActivationName, ConnectionGene, CppnGenome, NodeGene } from '../genome/genome-types.js';

export type NetworkJson = NeatapticNetworkJson;

/** neataptic squash name of each activation. */
export const SQUASH_NAMES: Readonly<Record<ActivationName, string>> = Object.freeze(
  Object.fromEntries(ACTIVATION_NAMES.map((n) => [n, `ARACHNE_${n.toUpperCase()}`])) as Record<ActivationName, string>,
);
const ACTIVATION_OF_SQUASH = new Map<string, ActivationName>(ACTIVATION_NAMES.map((n) => [SQUASH_NAMES[n], n]));

/** The activation named by a neataptic squash name, or undefined for any other name. */
export function activationOfSquash(squash: string): ActivationName | undefined {
  return ACTIVATION_OF_SQUASH.get(squash);
}

/** Adds the Arachne activations to neataptic's table (idempotent; runs on import). */
export function registerArachneActivations(): void {
  const table = neataptic.methods.activation;
  for (const name of ACTIVATION_NAMES) {
    const key = SQUASH_NAMES[name];
    if (table[key]) continue;
    const f = ACTIVATIONS[name];
    // neataptic asks for the derivative when it trains; a central difference is enough for that.
    const squash: Squash = (x, derivate) => (derivate ? (f(x + 1e-6, 1, 0) - f(x - 1e-6, 1, 0)) / 2e-6 : f(x, 1, 0));
    Object.defineProperty(squash, 'name', { value: key });
    table[key] = squash;
  }
}
registerArachneActivations();

/** What a neataptic network cannot hold, per network node index and per connection gene. */
export interface CppnInnovationData {
  nodes: { id: number; bias: boolean; slope: number; shift: number; splitY: number }[];
  /** Every connection gene; the weights of enabled genes live in the network, disabled ones here. */
  connections: { innovation: number; from: number; to: number; recurrent: boolean; enabled: boolean; weight?: number }[];
}

/** Network node order: inputs (bias last among them) first and outputs last, as neataptic requires. */
function networkOrder(genome: CppnGenome): NodeGene[] {
  const rank = { input: 0, bias: 1, hidden: 2, output: 3 } as const;
  return genome.nodes.map((n, i) => ({ n, i })).sort((a, b) => rank[a.n.kind] - rank[b.n.kind] || a.i - b.i).map((e) => e.n);
}

export function innovationDataOf(genome: CppnGenome): CppnInnovationData {
  return {
    nodes: networkOrder(genome).map((n) => ({ id: n.id, bias: n.kind === 'bias', slope: n.slope, shift: n.shift, splitY: n.splitY })),
    connections: genome.connections.map((c) => ({
      innovation: c.innovation, from: c.from, to: c.to, recurrent: c.recurrent, enabled: c.enabled,
      ...(c.enabled ? {} : { weight: c.weight }),
    })),
  };
}

/** The neataptic JSON of a CPPN: every bias 0 (MultiNEAT ignores CPPN biases), every weight set. */
export function cppnToNetworkJson(genome: CppnGenome): NetworkJson {
  const order = networkOrder(genome);
  const index = new Map(order.map((n, i) => [n.id, i]));
  const connections = genome.connections.filter((c) => c.enabled).map((c) => {
    const from = index.get(c.from);
    const to = index.get(c.to);
    if (from === undefined || to === undefined) throw new RangeError(`connection ${c.innovation} refers to a missing node`);
    return { weight: c.weight, from, to, gater: null };
  });
  return {
    nodes: order.map((n, i) => ({ bias: 0, type: n.kind === 'bias' ? 'input' : n.kind, squash: SQUASH_NAMES[n.activation], mask: 1, index: i })),
    connections,
    input: order.filter((n) => n.kind === 'input' || n.kind === 'bias').length,
    output: order.filter((n) => n.kind === 'output').length,
    dropout: 0,
  };
}

export function cppnToNetwork(genome: CppnGenome): Network {
  return neataptic.Network.fromJSON(cppnToNetworkJson(genome));
}

/**
 * Rebuild the genome from a network (or its JSON) and its innovation data. Nodes come out sorted
 * by id and connections by innovation (the canonical NEAT order). Throws on any disagreement.
 */
export function networkToCppn(network: NetworkJson | Network, data: CppnInnovationData): CppnGenome {
  const json = 'toJSON' in network && typeof network.toJSON === 'function' ? network.toJSON() : (network as NetworkJson);
  if (json.nodes.length !== data.nodes.length) throw new RangeError(`network has ${json.nodes.length} nodes, innovation data ${data.nodes.length}`);
  if (json.dropout !== 0) throw new RangeError('a CPPN network has no dropout');
  const nodes: NodeGene[] = json.nodes.map((n, i) => {
    const d = data.nodes[i];
    const activation = activationOfSquash(n.squash);
    if (!activation || !isActivationName(activation)) throw new RangeError(`node ${i}: unknown squash "${n.squash}"`);
    if (n.type !== 'input' && n.type !== 'hidden' && n.type !== 'output') throw new RangeError(`node ${i}: unknown type "${String(n.type)}"`);
    if (d.bias && n.type !== 'input') throw new RangeError(`node ${i}: the bias must be a network input`);
    const kind = d.bias ? 'bias' : n.type;
    return { id: d.id, kind, activation, slope: d.slope, shift: d.shift, splitY: d.splitY };
  });
  const count = (type: string): number => json.nodes.filter((n) => n.type === type).length;
  if (json.input !== count('input') || json.output !== count('output')) throw new RangeError('network input/output sizes disagree with its nodes');
  const weightOf = new Map<string, number>();
  for (const c of json.connections) {
    if (c.gater !== null && c.gater !== undefined) throw new RangeError('a CPPN has no gated connections');
    const from = nodes[c.from];
    const to = nodes[c.to];
    if (!from || !to) throw new RangeError(`connection ${c.from} -> ${c.to} refers to a missing node`);
    const key = `${from.id}>${to.id}`;
    if (weightOf.has(key)) throw new RangeError(`duplicate network connection ${key}`);
    weightOf.set(key, c.weight);
  }
  const connections: ConnectionGene[] = data.connections.map((d) => {
    const key = `${d.from}>${d.to}`;
    let weight = d.enabled ? weightOf.get(key) : d.weight;
    // neataptic drops a self-loop of weight 0 from its JSON (weight 0 means "no self-loop" there).
    if (weight === undefined && d.enabled && d.from === d.to) weight = 0;
    if (weight === undefined) throw new RangeError(`connection gene ${d.innovation} (${key}) has no weight in the network`);
    weightOf.delete(key);
    return { innovation: d.innovation, from: d.from, to: d.to, weight, enabled: d.enabled, recurrent: d.recurrent };
  });
  const orphan = weightOf.keys().next();
  if (!orphan.done) throw new RangeError(`network connection ${orphan.value} has no innovation number`);
  nodes.sort((a, b) => a.id - b.id);
  connections.sort((a, b) => a.innovation - b.innovation);
  return { nodes, connections };
}

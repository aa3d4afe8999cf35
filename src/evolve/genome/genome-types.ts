/**
 * The NEAT genome of a CPPN: the one representation that NEAT (mutation,
 * crossover, speciation), the CPPN compiler, the genome file and the MultiNEAT
 * importer share. Plain data (JSON-safe), so it crosses worker boundaries.
 *
 * Historical markings: every connection carries an innovation number, every
 * node a stable id (MultiNEAT-style: inputs 1..6, bias 7, outputs 8..9, hidden
 * from 10 upward when built fresh; imported genomes keep their file's ids).
 */
export type ActivationName =
  | 'signed_sigmoid'
  | 'unsigned_sigmoid'
  | 'tanh'
  | 'tanh_cubic'
  | 'signed_step'
  | 'unsigned_step'
  | 'signed_gauss'
  | 'unsigned_gauss'
  | 'abs'
  | 'signed_sine'
  | 'unsigned_sine'
  | 'linear'
  | 'relu'
  | 'softplus';

export type NodeKind = 'input' | 'bias' | 'hidden' | 'output';

export interface NodeGene {
  /** Stable id (historical marking for nodes). */
  id: number;
  kind: NodeKind;
  activation: ActivationName;
  /** MultiNEAT's A: slope / frequency of the activation. */
  slope: number;
  /** MultiNEAT's B: shift of the activation (0 in every Arachne preset). */
  shift: number;
  /** MultiNEAT's split-y (depth hint used when splitting links); kept for fidelity. */
  splitY: number;
}

export interface ConnectionGene {
  innovation: number;
  from: number;
  to: number;
  weight: number;
  enabled: boolean;
  recurrent: boolean;
}

export interface CppnGenome {
  nodes: NodeGene[];
  connections: ConnectionGene[];
}

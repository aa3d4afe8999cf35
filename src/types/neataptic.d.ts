/**
 * The small part of neataptic 1.4.7 (CommonJS, no bundled types) that Arachne uses: a Network as
 * a container and exchange format for CPPNs, built through fromJSON/toJSON. Arachne never lets
 * neataptic evaluate or evolve a CPPN (its activation order and biases differ from MultiNEAT's).
 */
declare module 'neataptic' {
  export interface NeatapticNodeJson {
    bias: number;
    type: 'input' | 'hidden' | 'output';
    squash: string;
    mask: number;
    index?: number;
  }
  export interface NeatapticConnectionJson {
    weight: number;
    from: number;
    to: number;
    gater: number | null;
  }
  export interface NeatapticNetworkJson {
    nodes: NeatapticNodeJson[];
    connections: NeatapticConnectionJson[];
    input: number;
    output: number;
    dropout: number;
  }
  export type Squash = (x: number, derivate?: boolean) => number;
  export interface NeatapticNode {
    bias: number;
    type: string;
    squash: Squash;
  }
  export interface NeatapticConnection {
    from: NeatapticNode;
    to: NeatapticNode;
    weight: number;
  }
  export class Network {
    constructor(input: number, output: number);
    input: number;
    output: number;
    nodes: NeatapticNode[];
    connections: NeatapticConnection[];
    selfconns: NeatapticConnection[];
    activate(input: number[]): number[];
    toJSON(): NeatapticNetworkJson;
    static fromJSON(json: NeatapticNetworkJson): Network;
  }
  const neataptic: {
    Network: typeof Network;
    methods: { activation: Record<string, Squash> };
  };
  export default neataptic;
}

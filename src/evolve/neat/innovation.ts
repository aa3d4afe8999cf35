/**
 * The innovation database: NEAT's historical markings.
 *
 * The same structural mutation (a link a->b, or the split of link a->b) made by several genomes of
 * one generation gets the same innovation number and the same new node id, so crossover can line
 * the genes up and speciation can measure how far two genomes have drifted apart.
 *
 * MultiNEAT semantics (InnovationsForever = false): the list of innovations is flushed after every
 * generation, but the counters are not, so innovation numbers and node ids are never reused; a link
 * re-invented ten generations later gets a fresh number.
 */
import type { CppnGenome } from '../genome/genome-types.js';

/** One recorded innovation: a new link from->to, or a new neuron made by splitting from->to. */
export interface InnovationRecord {
  kind: 'link' | 'neuron';
  from: number;
  to: number;
  /** Innovation number (link) or node id (neuron). */
  id: number;
}

export interface InnovationDbJson {
  nextInnovation: number;
  nextNodeId: number;
  records: InnovationRecord[];
}

/** The link innovations and node id that a split of from->to uses. */
export interface SplitMarking {
  nodeId: number;
  inInnovation: number;
  outInnovation: number;
}

export class InnovationDb {
  private records: InnovationRecord[] = [];
  // Keyed lookups: a generation of 150 babies makes a few hundred records, looked up per mutation.
  private links = new Map<string, number>();
  private splits = new Map<string, number[]>();

  private constructor(private nextInnovation: number, private nextNodeId: number) {}

  /** A database whose counters start past every marking in `seed` (MultiNEAT InnovationDatabase::Init). */
  static forSeed(seed: CppnGenome): InnovationDb {
    const maxInnov = seed.connections.reduce((m, c) => Math.max(m, c.innovation), 0);
    const maxNode = seed.nodes.reduce((m, n) => Math.max(m, n.id), 0);
    return new InnovationDb(maxInnov + 1, maxNode + 1);
  }

  /** Innovation number already given to link from->to in this period, if any. */
  findLink(from: number, to: number): number | undefined {
    return this.links.get(key(from, to));
  }

  /** The innovation number of link from->to: the recorded one, or a new one. */
  linkInnovation(from: number, to: number): number {
    const known = this.findLink(from, to);
    if (known !== undefined) return known;
    const id = this.nextInnovation++;
    this.push({ kind: 'link', from, to, id });
    return id;
  }

  /**
   * Markings for splitting link from->to in a genome that already holds the node ids in `has`.
   * Reuses the first recorded split of from->to whose node the genome does not have (so two genomes
   * making the same split share ids, while one genome splitting the same link twice gets two nodes);
   * otherwise records a new node and its two links.
   */
  splitLink(from: number, to: number, has: (nodeId: number) => boolean): SplitMarking {
    for (const nodeId of this.splits.get(key(from, to)) ?? []) {
      if (has(nodeId)) continue;
      const inInnovation = this.findLink(from, nodeId);
      const outInnovation = this.findLink(nodeId, to);
      if (inInnovation !== undefined && outInnovation !== undefined) return { nodeId, inInnovation, outInnovation };
    }
    const nodeId = this.nextNodeId++;
    this.push({ kind: 'neuron', from, to, id: nodeId });
    // New node ids are fresh, so these two links are always new innovations.
    return { nodeId, inInnovation: this.linkInnovation(from, nodeId), outInnovation: this.linkInnovation(nodeId, to) };
  }

  /** Forget this period's innovations (end of a generation when InnovationsForever is false). */
  flush(): void {
    this.records = [];
    this.links.clear();
    this.splits.clear();
  }

  get size(): number {
    return this.records.length;
  }

  /** The next innovation number / node id that would be given out (for tests and reports). */
  counters(): { nextInnovation: number; nextNodeId: number } {
    return { nextInnovation: this.nextInnovation, nextNodeId: this.nextNodeId };
  }

  toJSON(): InnovationDbJson {
    return { nextInnovation: this.nextInnovation, nextNodeId: this.nextNodeId, records: this.records.map((r) => ({ ...r })) };
  }

  static fromJSON(json: InnovationDbJson): InnovationDb {
    const ok = (n: unknown): boolean => Number.isInteger(n) && (n as number) > 0;
    if (!ok(json?.nextInnovation) || !ok(json?.nextNodeId) || !Array.isArray(json.records)) {
      throw new Error('InnovationDb.fromJSON: expected {nextInnovation, nextNodeId, records[]}');
    }
    const db = new InnovationDb(json.nextInnovation, json.nextNodeId);
    for (const r of json.records) {
      if ((r.kind !== 'link' && r.kind !== 'neuron') || ![r.from, r.to, r.id].every(ok)) {
        throw new Error(`InnovationDb.fromJSON: bad record ${JSON.stringify(r)}`);
      }
      db.push({ kind: r.kind, from: r.from, to: r.to, id: r.id });
    }
    return db;
  }

  private push(r: InnovationRecord): void {
    this.records.push(r);
    const k = key(r.from, r.to);
    if (r.kind === 'link') this.links.set(k, r.id);
    else {
      const list = this.splits.get(k);
      if (list) list.push(r.id);
      else this.splits.set(k, [r.id]);
    }
  }
}

function key(from: number, to: number): string {
  return `${from}>${to}`;
}

/**
 * A CPPN compiled to typed arrays, evaluated the way MultiNEAT evaluates it:
 * Flush() (all activations 0), set the inputs, then `passes` synchronous
 * Activate() calls: every connection's signal uses the activations of the
 * previous pass; sums are gathered per target; every non-input node then gets
 * y = f(sum). Node biases are not added (MultiNEAT's Activate() ignores them).
 *
 * Depth matters: the original walking champion has a 9-hop path, longer than
 * the 8 passes, so a topological (depth-first) evaluation gives other outputs.
 */
import { ACTIVATION_CODE, activate, activateRange } from './activations.js';
import type { CppnGenome } from './genome-types.js';
import { bitsDiffer } from '../../core/det-math.js';

/** MultiNEAT's `dp = 8` in Genome::BuildHyperNEATPhenotype. */
export const CPPN_PASSES = 8;

export class CompiledCppn {
  readonly inputCount: number;
  readonly outputCount: number;
  private readonly nodeCount: number;
  /** Indices of the non-input nodes: the ones Activate() updates. */
  private readonly live: Int32Array;
  private readonly actCode: Int32Array;
  private readonly slope: Float64Array;
  private readonly shift: Float64Array;
  private readonly connFrom: Int32Array;
  private readonly connTo: Int32Array;
  private readonly connWeight: Float64Array;
  private readonly inputSlots: Int32Array;
  private readonly outputSlots: Int32Array;
  // Re-usable working arrays: a decode runs 18,816 queries, so nothing is allocated per query.
  private readonly act: Float64Array;
  private readonly sum: Float64Array;
  // Batch working arrays, [node * capacity + query], grown on demand.
  private batchCapacity = 0;
  private batchAct = new Float64Array(0);
  private batchSum = new Float64Array(0);
  private batchTmp = new Float64Array(0);

  constructor(genome: CppnGenome, readonly passes = CPPN_PASSES) {
    const index = new Map<number, number>();
    genome.nodes.forEach((n, i) => {
      if (index.has(n.id)) throw new Error(`CPPN has duplicate node id ${n.id}`);
      index.set(n.id, i);
    });
    this.nodeCount = genome.nodes.length;
    this.actCode = new Int32Array(this.nodeCount);
    this.slope = new Float64Array(this.nodeCount);
    this.shift = new Float64Array(this.nodeCount);
    const inputs: number[] = [];
    const outputs: number[] = [];
    const live: number[] = [];
    genome.nodes.forEach((n, i) => {
      const code = ACTIVATION_CODE[n.activation];
      if (code === undefined) throw new Error(`CPPN node ${n.id} has unknown activation ${String(n.activation)}`);
      this.actCode[i] = code;
      this.slope[i] = n.slope;
      this.shift[i] = n.shift;
      if (n.kind === 'input' || n.kind === 'bias') {
        inputs.push(i);
      } else {
        live.push(i);
        if (n.kind === 'output') outputs.push(i);
      }
    });
    // MultiNEAT orders its inputs with the bias last; node order in the genome decides.
    this.live = Int32Array.from(live);
    this.inputSlots = Int32Array.from(inputs);
    this.outputSlots = Int32Array.from(outputs);
    this.inputCount = inputs.length;
    this.outputCount = outputs.length;
    const conns = genome.connections.filter((c) => c.enabled);
    this.connFrom = new Int32Array(conns.length);
    this.connTo = new Int32Array(conns.length);
    this.connWeight = new Float64Array(conns.length);
    conns.forEach((c, k) => {
      const f = index.get(c.from);
      const t = index.get(c.to);
      if (f === undefined || t === undefined) throw new Error(`CPPN connection ${c.innovation} refers to a missing node`);
      this.connFrom[k] = f;
      this.connTo[k] = t;
      this.connWeight[k] = c.weight;
    });
    this.act = new Float64Array(this.nodeCount);
    this.sum = new Float64Array(this.nodeCount);
  }

  /**
   * One query: flush, inputs, `passes` synchronous activations, outputs into `out`.
   *
   * Stops early once a pass changes no activation (to the bit, sign of zero included): every
   * pass is the same function of the previous activations, so all later passes would repeat it.
   * A feed-forward CPPN of depth d settles after d + 1 passes; the result is unchanged.
   */
  query(inputs: ArrayLike<number>, out: Float64Array | number[]): void {
    const { act, sum, connFrom, connTo, connWeight, live, actCode, slope, shift } = this;
    const nn = this.nodeCount;
    for (let i = 0; i < nn; i++) act[i] = 0;
    for (let i = 0; i < this.inputCount; i++) act[this.inputSlots[i]] = inputs[i];
    const nc = connFrom.length;
    const nl = live.length;
    for (let p = 0; p < this.passes; p++) {
      for (let i = 0; i < nn; i++) sum[i] = 0;
      for (let k = 0; k < nc; k++) sum[connTo[k]] += act[connFrom[k]] * connWeight[k];
      let changed = false;
      for (let m = 0; m < nl; m++) {
        const i = live[m];
        const y = activate(actCode[i], sum[i], slope[i], shift[i]);
        const old = act[i];
        if (bitsDiffer(y, old)) changed = true;
        act[i] = y;
      }
      if (!changed) break;
    }
    for (let o = 0; o < this.outputCount; o++) out[o] = act[this.outputSlots[o]];
  }

  /**
   * `count` queries at once, in lock-step: the same operations per query, in the same order, as
   * `query` (so the results are identical to the bit), but each loop runs over the queries
   * innermost, contiguously, which the JIT turns into tight loops. The decoder sends the 168
   * sources of one target as one batch.
   *
   * Layouts: inputs[i * count + q] (input i of query q); out[o * count + q].
   */
  queryBatch(inputs: Float64Array, count: number, out: Float64Array): void {
    if (count > this.batchCapacity) {
      this.batchCapacity = count;
      this.batchAct = new Float64Array(this.nodeCount * count);
      this.batchSum = new Float64Array(this.nodeCount * count);
      this.batchTmp = new Float64Array(count);
    }
    const B = count;
    const { batchAct: act, batchSum: sum, batchTmp: tmp, connFrom, connTo, connWeight, live, actCode, slope, shift } = this;
    act.fill(0, 0, this.nodeCount * B);
    for (let i = 0; i < this.inputCount; i++) act.set(inputs.subarray(i * B, i * B + B), this.inputSlots[i] * B);
    const nc = connFrom.length;
    for (let p = 0; p < this.passes; p++) {
      sum.fill(0, 0, this.nodeCount * B);
      for (let k = 0; k < nc; k++) {
        const w = connWeight[k];
        const f = connFrom[k] * B;
        const t = connTo[k] * B;
        for (let q = 0; q < B; q++) sum[t + q] += act[f + q] * w;
      }
      let changed = false;
      for (let m = 0; m < live.length; m++) {
        const i = live[m];
        const code = actCode[i];
        const a = slope[i];
        const b = shift[i];
        const o = i * B;
        activateRange(code, sum, o, o + B, a, b, tmp);
        for (let q = o, r = 0; q < o + B; q++, r++) {
          const y = tmp[r];
          const old = act[q];
          if (bitsDiffer(y, old)) changed = true;
          act[q] = y;
        }
      }
      // Settled queries would repeat themselves; the batch stops once all have settled.
      if (!changed) break;
    }
    for (let o = 0; o < this.outputCount; o++) out.set(act.subarray(this.outputSlots[o] * B, this.outputSlots[o] * B + B), o * B);
  }
}

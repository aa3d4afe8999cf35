/**
 * HyperNEAT decoding: CPPN genome -> substrate controller, as MultiNEAT's
 * Genome::BuildHyperNEATPhenotype did at the original's commit (b1aa1e7).
 *
 * Query order (it fixes the link order, and so the order of every sum in the controller):
 *   for each target neuron i in 56..167 (the 56 outputs, then the 56 hidden)
 *     for each source neuron j in 0..167 (inputs, outputs, hidden)
 *       skip if the substrate flags forbid the (type j -> type i) pair; inputs never receive links
 *       CPPN inputs = (x_j, y_j, z_j, x_i, y_i, z_i, ..., bias 1.0 in the last slot)
 *       Flush, 8 synchronous passes (CompiledCppn), link iff out[0] > 0, weight = out[1] * maxWeight
 * There is no minimum-|w| threshold, no LEO and no distance input.
 */
import { CompiledCppn } from '../genome/cppn.js';
import type { CppnGenome } from '../genome/genome-types.js';
import {
  HIDDEN_OFFSET, NEURON_COUNT, OUTPUT_OFFSET, SLOT_COUNT, neuronCoords,
  type ConnectionFlags, type SubstrateSettings,
} from './substrate.js';
import { SubstrateNetwork } from './substrate-network.js';

/** Facts about one decode, for tests and diagnostics. */
export interface DecodeStats {
  /** CPPN queries made (18,816 with every flag on). */
  queries: number;
  /** Links expressed. */
  links: number;
  /** min |out[0]| over all queries: how close any query came to flipping a link on or off. */
  minMargin: number;
}

type NeuronType = 0 | 1 | 2; // input, output, hidden (MultiNEAT's order of the layers)

function typeOf(neuron: number): NeuronType {
  return neuron < OUTPUT_OFFSET ? 0 : neuron < HIDDEN_OFFSET ? 1 : 2;
}

/** MultiNEAT's "conditions for cancelling the CPPN query", for source j -> target i. */
export function isCandidate(flags: ConnectionFlags, j: number, i: number): boolean {
  const tj = typeOf(j);
  const ti = typeOf(i);
  if (ti === 0) return false;
  if (tj === 0) return ti === 2 ? flags.inputHidden : flags.inputOutput;
  if (tj === 2 && ti === 2) return i === j ? flags.loopedHidden : flags.hiddenHidden;
  if (tj === 2) return flags.hiddenOutput;
  if (ti === 2) return flags.outputHidden;
  return i === j ? flags.loopedOutput : flags.outputOutput;
}

const COORDS = neuronCoords();

/**
 * Decode a CPPN (genome or already compiled, e.g. to reuse it) into the substrate controller.
 * Allocates nothing per query; the link buffers are sized for the worst case once. The queries
 * of one target run as one CompiledCppn batch, which gives the same bits as one by one.
 */
export function decode(cppn: CppnGenome | CompiledCppn, settings: SubstrateSettings, stats?: DecodeStats): SubstrateNetwork {
  const net = cppn instanceof CompiledCppn ? cppn : new CompiledCppn(cppn);
  if (net.inputCount < 7) throw new RangeError(`the CPPN needs 7 inputs (x1,y1,z1,x2,y2,z2,bias), it has ${net.inputCount}`);
  if (net.outputCount < 2) throw new RangeError(`the CPPN needs 2 outputs (link, weight), it has ${net.outputCount}`);
  if (!Number.isFinite(settings.maxWeight) || settings.maxWeight <= 0) throw new RangeError(`maxWeight must be > 0, got ${settings.maxWeight}`);
  const flags = settings.links;
  const maxLinks = (NEURON_COUNT - SLOT_COUNT) * NEURON_COUNT;
  const sources = new Int32Array(maxLinks);
  const targets = new Int32Array(maxLinks);
  const weights = new Float64Array(maxLinks);
  // One CPPN batch per target: its candidate sources, in ascending order (MultiNEAT's).
  const B = NEURON_COUNT;
  const nIn = net.inputCount;
  const batchIn = new Float64Array(nIn * B); // unused inputs between the coordinates and the bias stay 0
  const batchOut = new Float64Array(net.outputCount * B);
  const batchSource = new Int32Array(B);
  let n = 0;
  let queries = 0;
  let minMargin = Infinity;
  for (let i = OUTPUT_OFFSET; i < NEURON_COUNT; i++) {
    let count = 0;
    for (let j = 0; j < NEURON_COUNT; j++) if (isCandidate(flags, j, i)) batchSource[count++] = j;
    if (count === 0) continue;
    for (let q = 0; q < count; q++) {
      const j = batchSource[q];
      for (let d = 0; d < 3; d++) {
        batchIn[d * count + q] = COORDS[j * 3 + d];
        batchIn[(3 + d) * count + q] = COORDS[i * 3 + d];
      }
      batchIn[(nIn - 1) * count + q] = 1;
    }
    net.queryBatch(batchIn, count, batchOut);
    queries += count;
    for (let q = 0; q < count; q++) {
      const link = batchOut[q];
      const margin = Math.abs(link);
      if (margin < minMargin) minMargin = margin;
      if (link > 0) {
        const j = batchSource[q];
        const w = batchOut[count + q] * settings.maxWeight;
        // A CPPN can only produce a non-finite weight through overflowing activations; such a
        // controller is not viable, and saying so here beats a NaN spreading through the physics.
        if (!Number.isFinite(w)) throw new RangeError(`CPPN gave a non-finite weight for link ${j} -> ${i}`);
        sources[n] = j;
        targets[n] = i;
        weights[n] = w;
        n++;
      }
    }
  }
  if (stats) {
    stats.queries = queries;
    stats.links = n;
    stats.minMargin = minMargin;
  }
  return new SubstrateNetwork(
    { sources: sources.subarray(0, n), targets: targets.subarray(0, n), weights: weights.subarray(0, n) },
    { hiddenActivation: settings.hiddenActivation, outputActivation: settings.outputActivation, passes: settings.passesPerTick },
  );
}

/**
 * The decoded controller: a flat, allocation-free network evaluated exactly like MultiNEAT's
 * NeuralNetwork in the original's control loop, once per control tick:
 *   Flush() (every activation 0), Input(56 values), `passes` x Activate(), Output().
 * Activate() is synchronous: each link's signal uses the activations of the previous pass, the
 * signals are summed per target in link order, then every non-input neuron gets y = f(sum)
 * (slope 1, no shift, no bias). No state survives a tick; feedback goes through the inputs.
 *
 * Neuron numbering is MultiNEAT's: [0..55 inputs][56..111 outputs][112..167 hidden].
 *
 * Speed (this runs 60 times per simulated second for every genome):
 * - A pass that changes no activation (to the bit) is a fixed point, and the tick stops there.
 * - Inputs never change during a tick, so each target's input-link partial sum is computed once
 *   per tick instead of once per pass. After the Flush only the inputs are non-zero, so pass 1 is
 *   f(that partial sum), and the last pass computes only the outputs.
 * - Each block of weights (input -> non-input, non-input -> non-input) is stored sparse (CSR by
 *   target) or, when at least DENSE_FRACTION of it is linked, as a dense matrix walked eight
 *   targets at a time: independent sums hide the floating-point add latency, which a JIT
 *   cannot do for a single chain without reordering it.
 * - Both forms add each target's terms in ascending source order, starting from 0 with the
 *   inputs, which is the order the decoder emits links and MultiNEAT sums them; a dense zero
 *   adds a*0 = +-0, which leaves a finite sum unchanged. So the results are MultiNEAT's to the
 *   bit (up to the sign of a zero), not merely close. Dense blocks are only used when every
 *   activation is bounded (a*0 would be NaN for an infinite a) and the links are unique.
 * - Where the engine has WebAssembly SIMD, a dense block runs in dense-kernel.ts's wasm function
 *   (the same operations in the same order, two targets per instruction: the same bits, ~4x as
 *   fast); its matrix and the working arrays then live in that thread's kernel arena.
 */
import { ACTIVATION_CODE, activate } from '../genome/activations.js';
import type { ActivationName } from '../genome/genome-types.js';
import { NEURON_COUNT, SLOT_COUNT, SUBSTRATE_PASSES } from './substrate.js';
import { bitsDiffer, exp, tanh } from '../../core/det-math.js';
import { SLOT_PARTS, kernelArena, type DenseKernel, type KernelArena } from './dense-kernel.js';

export type Link = [source: number, target: number, weight: number];

export interface SubstrateNetworkOptions {
  hiddenActivation: ActivationName;
  outputActivation: ActivationName;
  /** @default 8 */
  passes?: number;
  /** Run dense blocks in the wasm SIMD kernel where the engine has it (same bits; false: the JS loop). @default true */
  kernel?: boolean;
}

/** Links as parallel arrays, in the order MultiNEAT would hold them. */
export interface LinkArrays {
  sources: Int32Array;
  targets: Int32Array;
  weights: Float64Array;
}

const NON_INPUT = NEURON_COUNT - SLOT_COUNT; // 112: outputs then hidden
/** Linked fraction of a block above which its dense form is faster (measured on the walker). */
export const DENSE_FRACTION = 0.3;
/** Activations with a bounded range: a dense zero weight can never meet an infinite activation. */
const BOUNDED: ReadonlySet<ActivationName> = new Set<ActivationName>([
  'signed_sigmoid', 'unsigned_sigmoid', 'tanh', 'tanh_cubic', 'signed_step', 'unsigned_step',
  'signed_gauss', 'unsigned_gauss', 'signed_sine', 'unsigned_sine',
]);

/**
 * Weights from `width` sources into the 112 non-input neurons: CSR by target, or dense
 * row-major [target * width + source] when `dense`.
 */
interface Block {
  width: number;
  dense: boolean;
  start: Int32Array;
  src: Int32Array;
  w: Float64Array;
  matrix: Float64Array;
  /** Byte offset of the block's interleaved matrix in the kernel arena (dense-kernel.ts), or -1: the JS loops. */
  kernel: number;
}

function buildBlock(width: number, offset: number, links: { s: number; t: number; w: number }[], denseAllowed: boolean): Block {
  const dense = denseAllowed && links.length >= DENSE_FRACTION * width * NON_INPUT;
  const start = new Int32Array(NON_INPUT + 1);
  for (const l of links) start[l.t + 1]++;
  for (let t = 0; t < NON_INPUT; t++) start[t + 1] += start[t];
  const src = new Int32Array(dense ? 0 : links.length);
  const w = new Float64Array(dense ? 0 : links.length);
  const matrix = new Float64Array(dense ? width * NON_INPUT : 0);
  const fill = start.slice(0, NON_INPUT);
  for (const l of links) {
    if (dense) matrix[l.t * width + l.s - offset] = l.w;
    else { src[fill[l.t]] = l.s - offset; w[fill[l.t]++] = l.w; }
  }
  return { width, dense, start, src, w, matrix, kernel: -1 };
}

/** The dense block moved into the arena at byte offset `at`, interleaved by eight targets (dense-kernel.ts). */
function intoArena(b: Block, heap: Float64Array, at: number): Block {
  const n = b.width;
  const base = at / 8;
  for (let t = 0; t < NON_INPUT; t++) for (let j = 0; j < n; j++) heap[base + ((t >> 3) * n + j) * 8 + (t & 7)] = b.matrix[t * n + j];
  return { ...b, matrix: new Float64Array(0), kernel: at };
}

/** sums[t] = init[t] + sum over the block's links of act[source] * w, for t in [from, to). */
function accumulate(b: Block, act: Float64Array, init: Float64Array, sums: Float64Array, from: number, to: number, kernel: DenseKernel | null): void {
  if (b.kernel >= 0) kernel!(b.kernel, b.width, act.byteOffset, init.byteOffset, sums.byteOffset, from, to); // all in the arena
  else if (b.dense) accumulateDense(b.matrix, b.width, act, init, sums, from, to);
  else accumulateSparse(b.start, b.src, b.w, act, init, sums, from, to);
}

function accumulateSparse(
  start: Int32Array, src: Int32Array, w: Float64Array, act: Float64Array, init: Float64Array, sums: Float64Array, from: number, to: number,
): void {
  for (let t = from; t < to; t++) {
    let s = init[t];
    for (let k = start[t], e = start[t + 1]; k < e; k++) s += act[src[k]] * w[k];
    sums[t] = s;
  }
}

// Kept apart from the sparse loop so that each stays small and monomorphic for the JIT. Eight
// targets at a time (56 and 112 are multiples of 8): eight independent sums, one load of act[j].
function accumulateDense(m: Float64Array, n: number, act: Float64Array, init: Float64Array, sums: Float64Array, from: number, to: number): void {
  for (let t = from; t < to; t += 8) {
    let s0 = init[t], s1 = init[t + 1], s2 = init[t + 2], s3 = init[t + 3];
    let s4 = init[t + 4], s5 = init[t + 5], s6 = init[t + 6], s7 = init[t + 7];
    const r0 = t * n, r1 = r0 + n, r2 = r1 + n, r3 = r2 + n, r4 = r3 + n, r5 = r4 + n, r6 = r5 + n, r7 = r6 + n;
    for (let j = 0; j < n; j++) {
      const a = act[j];
      s0 += a * m[r0 + j]; s1 += a * m[r1 + j]; s2 += a * m[r2 + j]; s3 += a * m[r3 + j];
      s4 += a * m[r4 + j]; s5 += a * m[r5 + j]; s6 += a * m[r6 + j]; s7 += a * m[r7 + j];
    }
    sums[t] = s0; sums[t + 1] = s1; sums[t + 2] = s2; sums[t + 3] = s3;
    sums[t + 4] = s4; sums[t + 5] = s5; sums[t + 6] = s6; sums[t + 7] = s7;
  }
}

export class SubstrateNetwork {
  readonly inputCount = SLOT_COUNT;
  readonly outputCount = SLOT_COUNT;
  readonly neuronCount = NEURON_COUNT;
  readonly passes: number;
  readonly hiddenActivation: ActivationName;
  readonly outputActivation: ActivationName;
  private readonly raw: LinkArrays;
  private readonly hiddenCode: number;
  private readonly outputCode: number;
  private readonly input: Block; // inputs -> outputs and hidden
  private readonly recurrent: Block; // outputs and hidden (index = neuron - 56) -> the same
  // Re-usable working arrays: a tick allocates nothing. With a dense block in the kernel, all but
  // `next` are views into this network's arena slot (re-made when the arena's memory grew).
  private inp = new Float64Array(SLOT_COUNT);
  private zeros = new Float64Array(NON_INPUT);
  private base = new Float64Array(NON_INPUT);
  private sums = new Float64Array(NON_INPUT);
  private act = new Float64Array(NON_INPUT);
  private readonly next = new Float64Array(NON_INPUT);
  private readonly arena: KernelArena | null;
  private readonly slot: number = -1;
  private buffer: ArrayBufferLike | null = null;

  constructor(links: LinkArrays, options: SubstrateNetworkOptions) {
    const { sources, targets, weights } = links;
    const n = sources.length;
    if (targets.length !== n || weights.length !== n) throw new RangeError('link arrays differ in length');
    this.passes = options.passes ?? SUBSTRATE_PASSES;
    if (!Number.isInteger(this.passes) || this.passes < 0) throw new RangeError(`passes must be an integer >= 0, got ${this.passes}`);
    this.hiddenActivation = options.hiddenActivation;
    this.outputActivation = options.outputActivation;
    this.hiddenCode = codeOf(options.hiddenActivation);
    this.outputCode = codeOf(options.outputActivation);
    this.raw = { sources: sources.slice(), targets: targets.slice(), weights: weights.slice() };

    const fromInputs: { s: number; t: number; w: number }[] = [];
    const fromOthers: { s: number; t: number; w: number }[] = [];
    const seen = new Set<number>();
    for (let k = 0; k < n; k++) {
      const s = sources[k];
      const t = targets[k];
      if (!(Number.isInteger(s) && s >= 0 && s < NEURON_COUNT)) throw new RangeError(`link ${k}: source ${s} is not a neuron`);
      if (!(Number.isInteger(t) && t >= SLOT_COUNT && t < NEURON_COUNT)) throw new RangeError(`link ${k}: target ${t} is not a hidden or output neuron`);
      if (!Number.isFinite(weights[k])) throw new RangeError(`link ${k}: weight ${weights[k]} is not finite`);
      seen.add(s * NEURON_COUNT + t);
      (s < SLOT_COUNT ? fromInputs : fromOthers).push({ s, t: t - SLOT_COUNT, w: weights[k] });
    }
    // Ascending source within each target: the decoder's (and MultiNEAT's) summation order.
    const bySource = (a: { s: number }, b: { s: number }): number => a.s - b.s;
    fromInputs.sort(bySource);
    fromOthers.sort(bySource);
    const denseAllowed = seen.size === n && BOUNDED.has(this.hiddenActivation) && BOUNDED.has(this.outputActivation);
    let input = buildBlock(SLOT_COUNT, 0, fromInputs, denseAllowed);
    let recurrent = buildBlock(NON_INPUT, SLOT_COUNT, fromOthers, denseAllowed);
    this.arena = options.kernel !== false && (input.dense || recurrent.dense) ? kernelArena() : null;
    if (this.arena) {
      this.slot = this.arena.alloc(this);
      const heap = new Float64Array(this.arena.memory.buffer);
      if (input.dense) input = intoArena(input, heap, this.slot);
      if (recurrent.dense) recurrent = intoArena(recurrent, heap, this.slot + SLOT_PARTS.inputMatrix);
      this.bindViews();
    }
    this.input = input;
    this.recurrent = recurrent;
  }

  /** The working arrays as views into the arena slot (after the matrices; see dense-kernel.ts SLOT_PARTS). */
  private bindViews(): void {
    const buffer = this.arena!.memory.buffer;
    let at = this.slot + SLOT_PARTS.inputMatrix + SLOT_PARTS.recurrentMatrix;
    const view = (n: number): Float64Array<ArrayBuffer> => { const v = new Float64Array(buffer, at, n); at += n * 8; return v; };
    this.inp = view(SLOT_COUNT);
    this.zeros = view(NON_INPUT);
    this.base = view(NON_INPUT);
    this.sums = view(NON_INPUT);
    this.act = view(NON_INPUT);
    this.buffer = buffer;
  }

  /** Build from [source, target, weight] triples (e.g. a file or a test). */
  static fromLinks(links: readonly Link[], options: SubstrateNetworkOptions): SubstrateNetwork {
    return new SubstrateNetwork({
      sources: Int32Array.from(links, (l) => l[0]),
      targets: Int32Array.from(links, (l) => l[1]),
      weights: Float64Array.from(links, (l) => l[2]),
    }, options);
  }

  get linkCount(): number {
    return this.raw.sources.length;
  }

  /** Which weight blocks are stored dense (for benchmarks and tests). */
  get layout(): { inputDense: boolean; recurrentDense: boolean; kernel: boolean } {
    return { inputDense: this.input.dense, recurrentDense: this.recurrent.dense, kernel: this.arena !== null };
  }

  /** Every link as [source, target, weight], MultiNEAT numbering, in the order given. */
  links(): Link[] {
    const { sources, targets, weights } = this.raw;
    return Array.from(sources, (s, k) => [s, targets[k], weights[k]] as Link);
  }

  /** A copy of the link arrays. */
  linkArrays(): LinkArrays {
    return { sources: this.raw.sources.slice(), targets: this.raw.targets.slice(), weights: this.raw.weights.slice() };
  }

  /** One control tick: Flush, set the 56 inputs, `passes` synchronous passes, write the 56 outputs. */
  tick(inputs: ArrayLike<number>, outputs: Float64Array | number[]): void {
    if (inputs.length < SLOT_COUNT || outputs.length < SLOT_COUNT) throw new RangeError('tick needs 56 inputs and room for 56 outputs');
    if (this.arena && this.arena.memory.buffer !== this.buffer) this.bindViews();
    const { inp, base, sums, act } = this;
    const kernel = this.arena ? this.arena.dense : null;
    const P = this.passes;
    if (P === 0) {
      for (let o = 0; o < SLOT_COUNT; o++) outputs[o] = 0;
      return;
    }
    for (let i = 0; i < SLOT_COUNT; i++) inp[i] = inputs[i];
    accumulate(this.input, inp, this.zeros, base, 0, NON_INPUT, kernel);
    // Pass 1: every non-input activation is 0 after the Flush, so only the input sums count.
    this.squash(base, P === 1);
    for (let p = 2; p <= P; p++) {
      const last = p === P;
      accumulate(this.recurrent, act, base, sums, 0, last ? SLOT_COUNT : NON_INPUT, kernel);
      // A pass that changes nothing is a fixed point: every later pass would repeat it exactly.
      if (!this.squash(sums, last)) break;
    }
    for (let o = 0; o < SLOT_COUNT; o++) outputs[o] = act[o];
  }

  /** act = f(sums) for the outputs, and the hidden neurons unless `outputsOnly`; false if nothing changed. */
  private squash(sums: Float64Array, outputsOnly: boolean): boolean {
    const { act, next } = this;
    applyLayer(this.outputCode, sums, next, 0, SLOT_COUNT);
    const n = outputsOnly ? SLOT_COUNT : NON_INPUT;
    if (!outputsOnly) applyLayer(this.hiddenCode, sums, next, SLOT_COUNT, NON_INPUT);
    let changed = false;
    for (let t = 0; t < n; t++) {
      const y = next[t];
      const old = act[t];
      if (bitsDiffer(y, old)) changed = true;
      act[t] = y;
    }
    return changed;
  }
}

/** One activation over a layer; the two substrate activations are inlined, the rest dispatch. */
function applyLayer(code: number, sums: Float64Array, out: Float64Array, from: number, to: number): void {
  if (code === 0) for (let t = from; t < to; t++) out[t] = (1 / (1 + exp(-sums[t])) - 0.5) * 2;
  else if (code === 2) for (let t = from; t < to; t++) out[t] = tanh(sums[t]);
  else for (let t = from; t < to; t++) out[t] = activate(code, sums[t], 1, 0);
}

function codeOf(name: ActivationName): number {
  const code = ACTIVATION_CODE[name];
  if (code === undefined) throw new RangeError(`unknown substrate activation ${String(name)}`);
  return code;
}

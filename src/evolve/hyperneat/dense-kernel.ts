/**
 * The substrate network's dense matrix-vector step (substrate-network.ts accumulateDense) as a tiny
 * WebAssembly SIMD function, assembled here byte by byte (no toolchain needed): about 4x the JS loop
 * on this machine, which makes the network tick, the largest cost of an evaluation after Bullet
 * (`arachne bench --profile`), several times cheaper.
 *
 * Same bits as the JS loop. Each f64x2 lane holds one target's sum, which starts from init[t] and
 * adds act[j] * w[t][j] for j = 0, 1, ... in ascending source order: the same IEEE binary64
 * multiplications and additions in the same order (wasm has no fused multiply-add in SIMD128 and
 * rounds every operation as JS does). Only a NaN's payload may differ, and a NaN never reaches a
 * score (ControlLoop turns a non-finite output into 0; dense blocks only hold finite weights).
 *
 *   dense(m, n, act, init, sums, from, to)   byte offsets into the arena's memory
 *     for t in [from, to) step 8:  sums[t..t+7] = init[t..t+7] + sum_j act[j] * W[t..t+7][j]
 *   with W interleaved by blocks of eight targets: W[t][j] at m + ((t >> 3) * n + j) * 64 + (t & 7) * 8,
 *   so the eight weights of source j are one 64-byte run (four v128 loads).
 *
 * The arena. Every dense network of a thread lives in one WebAssembly.Memory, in a fixed-size slot
 * (both matrices and the working arrays the kernel reads and writes), because V8 reserves address
 * space per Memory and a few hundred live ones (a worker holds 64 cached networks, plus the dropped
 * ones until the collector gets to them) can exhaust it. A slot is freed when its network is
 * garbage-collected (FinalizationRegistry; measured: 3,000 decodes through a 64-entry cache level
 * off at a 32 MB arena): when that happens varies,
 * but only which slot a network gets depends on it, never a value. Growing the memory replaces its
 * buffer, so networks re-make their views when the buffer changed (as SpiderWorld does for Bullet's).
 */
const leb = (v: number): number[] => { const out: number[] = []; do { let b = v & 0x7f; v >>>= 7; if (v) b |= 0x80; out.push(b); } while (v); return out; };
const sleb = (v: number): number[] => { const out: number[] = []; for (;;) { const b = v & 0x7f; v >>= 7; if ((v === 0 && !(b & 0x40)) || (v === -1 && (b & 0x40))) { out.push(b); return out; } out.push(b | 0x80); } };
const name = (s: string): number[] => [...leb(s.length), ...[...s].map((c) => c.charCodeAt(0))];
const section = (id: number, body: number[]): number[] => [id, ...leb(body.length), ...body];

/** The module's bytes: imports memory e.m, exports dense. */
function kernelBytes(): Uint8Array<ArrayBuffer> {
  // Locals: params 0..6 (m, n, act, init, sums, from, to: i32), then t, j, p (i32), a, s0..s3 (v128).
  const M = 0, N = 1, ACT = 2, INIT = 3, SUMS = 4, FROM = 5, TO = 6, T = 7, J = 8, P = 9, A = 10, S = 11;
  const get = (i: number): number[] => [0x20, i];
  const set = (i: number): number[] => [0x21, i];
  const i32 = (v: number): number[] => [0x41, ...sleb(v)];
  const at8 = (base: number, index: number): number[] => [...get(base), ...get(index), ...i32(3), 0x74 /* shl */, 0x6a /* add */]; // base + index * 8
  const simd = (op: number, ...rest: number[]): number[] => [0xfd, ...leb(op), ...rest];
  const mem = (offset: number): number[] => [3, ...leb(offset)]; // align 8 (a hint), offset
  const V128_LOAD = 0x00, V128_STORE = 0x0b, F64X2_SPLAT = 0x14, F64X2_ADD = 0xf0, F64X2_MUL = 0xf2;
  const BLOCK = [0x02, 0x40], LOOP = [0x03, 0x40], END = 0x0b, BR = 0x0c, BR_IF = 0x0d, I32_GE_S = 0x4e, I32_ADD = 0x6a, I32_MUL = 0x6c, I32_SHL = 0x74, F64_LOAD = 0x2b;
  const lanes = [0, 1, 2, 3];
  const body = [
    ...get(FROM), ...set(T),
    ...BLOCK, ...LOOP,
    ...get(T), ...get(TO), I32_GE_S, BR_IF, 1,
    ...lanes.flatMap((k) => [...at8(INIT, T), ...simd(V128_LOAD, ...mem(16 * k)), ...set(S + k)]),
    ...get(M), ...get(T), ...get(N), I32_MUL, ...i32(3), I32_SHL, I32_ADD, ...set(P), // p = m + t * n * 8: block t / 8's weights
    ...i32(0), ...set(J),
    ...BLOCK, ...LOOP,
    ...get(J), ...get(N), I32_GE_S, BR_IF, 1,
    ...at8(ACT, J), F64_LOAD, ...mem(0), ...simd(F64X2_SPLAT), ...set(A),
    ...lanes.flatMap((k) => [...get(S + k), ...get(A), ...get(P), ...simd(V128_LOAD, ...mem(16 * k)), ...simd(F64X2_MUL), ...simd(F64X2_ADD), ...set(S + k)]),
    ...get(P), ...i32(64), I32_ADD, ...set(P),
    ...get(J), ...i32(1), I32_ADD, ...set(J),
    BR, 0, END, END,
    ...lanes.flatMap((k) => [...at8(SUMS, T), ...get(S + k), ...simd(V128_STORE, ...mem(16 * k))]),
    ...get(T), ...i32(8), I32_ADD, ...set(T),
    BR, 0, END, END,
    END,
  ];
  const func = [2, 3, 0x7f, 5, 0x7b, ...body]; // locals: 3 x i32, 5 x v128
  return new Uint8Array([
    0x00, 0x61, 0x73, 0x6d, 1, 0, 0, 0,
    ...section(1, [1, 0x60, 7, ...new Array<number>(7).fill(0x7f), 0]),
    ...section(2, [1, ...name('e'), ...name('m'), 0x02, 0x00, 1]),
    ...section(3, [1, 0]),
    ...section(7, [1, ...name('dense'), 0x00, 0]),
    ...section(10, [1, ...leb(func.length), ...func]),
    ...section(0, [...name('name'), 1, ...leb(1 + 1 + name('dense').length), 1, 0, ...name('dense')]), // names it in profiles
  ]);
}

/** Byte sizes of a slot's parts, in this order (all multiples of 16). */
export const SLOT_PARTS = { inputMatrix: 56 * 112 * 8, recurrentMatrix: 112 * 112 * 8, inp: 56 * 8, zeros: 112 * 8, base: 112 * 8, sums: 112 * 8, act: 112 * 8 } as const;
const SLOT_BYTES = Object.values(SLOT_PARTS).reduce((a, b) => a + b, 0);
const PAGE = 65536;
/** Slots added beyond the one asked for when the memory grows. */
const GROW_SLOTS = 16;

export type DenseKernel = (m: number, n: number, act: number, init: number, sums: number, from: number, to: number) => void;

export class KernelArena {
  readonly memory = new WebAssembly.Memory({ initial: 1 });
  readonly dense: DenseKernel;
  private used = 0;
  private readonly free: number[] = [];
  private readonly registry = new FinalizationRegistry<number>((slot) => this.free.push(slot));

  constructor(module: WebAssembly.Module) {
    this.dense = new WebAssembly.Instance(module, { e: { m: this.memory } }).exports.dense as DenseKernel;
  }

  /** A zeroed slot's byte offset, freed when `owner` is collected. */
  alloc(owner: object): number {
    let slot = this.free.pop();
    if (slot === undefined) {
      slot = this.used;
      this.used += SLOT_BYTES;
      const short = this.used - this.memory.buffer.byteLength;
      if (short > 0) this.memory.grow(Math.ceil((short + GROW_SLOTS * SLOT_BYTES) / PAGE)); // a few slots ahead: rare regrowths, little overshoot
    }
    new Uint8Array(this.memory.buffer, slot, SLOT_BYTES).fill(0);
    this.registry.register(owner, slot);
    return slot;
  }
}

let arena: KernelArena | null | undefined;
let enabled = true;

/** Turns the kernel off (true: back on) for networks made from now on: benchmarks compare both; results are the same bits. */
export function useDenseKernel(on: boolean): void {
  enabled = on;
}

/** This thread's arena, or null where the engine has no wasm SIMD or the kernel is off (then the JS loop runs). */
export function kernelArena(): KernelArena | null {
  if (!enabled) return null;
  if (arena === undefined) {
    const bytes = kernelBytes();
    arena = typeof WebAssembly === 'object' && WebAssembly.validate(bytes) ? new KernelArena(new WebAssembly.Module(bytes)) : null;
  }
  return arena;
}

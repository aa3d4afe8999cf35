/**
 * src/core/rng.ts against reference vectors computed outside it: tests/core/rng-reference.py
 * reimplements xoshiro128** from its published algorithm (Blackman & Vigna, xoshiro128starstar.c),
 * the documented seeding, the 53-bit double and deriveSeed with Python integers; its output is
 * pinned here. The [1, 2, 3, 4] sequence is also the one published for the C reference (e.g. the
 * test of Rust's rand_xoshiro), so the generator itself is checked against the algorithm's authors,
 * and every recorded seed, checkpoint and champion depends on the rest staying as pinned.
 */
import { describe, expect, it } from 'vitest';
import { Rng, deriveSeed } from '../../src/core/rng.js';

const u32s = (r: Rng, n: number): number[] => Array.from({ length: n }, () => r.nextU32());

describe('xoshiro128**', () => {
  it('from state [1, 2, 3, 4]: the reference C code\'s first ten outputs, and its state after them', () => {
    const r = Rng.fromState([1, 2, 3, 4]);
    expect(u32s(r, 10)).toEqual([11520, 0, 5927040, 70819200, 2031721883, 1637235492, 1287239034, 3734860849, 3729100597, 4258142804]);
    expect(r.state()).toEqual([939045227, 1864939416, 1451579149, 2199351389]);
  });

  it('fromState continues a stream exactly, and rejects what is not four uint32 words', () => {
    const a = new Rng(5);
    u32s(a, 3);
    const b = Rng.fromState(a.state());
    expect(u32s(b, 8)).toEqual(u32s(a, 8));
    expect(() => Rng.fromState([1, 2, 3])).toThrow(RangeError);
    expect(() => Rng.fromState([1, 2, 3, 2 ** 32])).toThrow(RangeError);
    expect(() => Rng.fromState([1, 2, 3, -1])).toThrow(RangeError);
    expect(() => Rng.fromState([1, 2, 3, 0.5])).toThrow(RangeError);
  });
});

describe('seeding (golden-ratio counter through fmix32)', () => {
  const cases: [number, number[], number[]][] = [
    [0, [2462723854, 1020716019, 454327756, 1275600319], [3809008728, 1133695204, 53579671, 2891528803, 139681546, 2203266335]],
    [1, [2527132011, 314344336, 2535364964, 2041432039], [2442144158, 3238099751, 3819917871, 2104621829, 2021136066, 4223536128]],
    [42, [939911724, 3948730756, 321366731, 3317318717], [2837322924, 544945897, 479756282, 3500138142, 339756180, 113173290]],
    [0xffffffff, [920564995, 4230986166, 697614773, 1778835764], [835879718, 1921286648, 2356205009, 1885780724, 980451116, 1053911718]],
    [123456789, [1573771921, 319883699, 2742014374, 1324369493], [4284103975, 1001954530, 2701803082, 2658065534, 3104308804, 4033197306]],
  ];
  it.each(cases)('seed %i: the reference state and first outputs', (seed, state, outputs) => {
    const r = new Rng(seed);
    expect(r.state()).toEqual(state);
    expect(u32s(r, 6)).toEqual(outputs);
  });

  it('takes the seed as a uint32 (-1 is 0xffffffff, 2^32 is 0)', () => {
    expect(new Rng(-1).state()).toEqual(new Rng(0xffffffff).state());
    expect(new Rng(2 ** 32).state()).toEqual(new Rng(0).state());
  });
});

describe('derived draws', () => {
  it('next(): 53-bit doubles, as the reference computes them', () => {
    const r = new Rng(7);
    expect(Array.from({ length: 5 }, () => r.next())).toEqual([
      0.2338277214186818, 0.44891458133395923, 0.5656696667785289, 0.5132114466788618, 0.8445334376731711]);
  });

  it('int(n) = floor(next() * n); uniform(lo, hi) = lo + (hi - lo) * next()', () => {
    const r = new Rng(7);
    expect(Array.from({ length: 12 }, () => r.int(10))).toEqual([2, 4, 5, 5, 8, 5, 3, 2, 6, 2, 1, 9]);
    const u = new Rng(7);
    expect([u.uniform(-2, 3), u.uniform(-2, 3), u.uniform(-2, 3)]).toEqual([-0.8308613929065909, 0.24457290666979592, 0.8283483338926447]);
    expect(() => r.int(0)).toThrow(RangeError);
    expect(() => r.int(2.5)).toThrow(RangeError);
  });
});

describe('deriveSeed (FNV-1a over little-endian uint32 parts, then fmix32)', () => {
  it.each([
    [[], 2872998923], [[0], 1234692987], [[1], 1647799542], [[1, 2, 3], 765788207], [[7, 12, 3], 4293242756],
    [[1, 2], 541715573], [[2, 1], 1955956435], [[0, 0], 3138444313],
  ] as [number[], number][])('deriveSeed(%j) = %i', (parts, want) => {
    expect(deriveSeed(...parts)).toBe(want);
  });

  it('truncates each part and takes it modulo 2^32, like the reference', () => {
    expect(deriveSeed(-1)).toBe(650290018);
    expect(deriveSeed(0xffffffff)).toBe(650290018);
    expect(deriveSeed(2 ** 32 + 5)).toBe(3672982400);
    expect(deriveSeed(5)).toBe(3672982400);
    expect(deriveSeed(3.9)).toBe(3026542774);
    expect(deriveSeed(-3.9)).toBe(3616112766);
    expect(deriveSeed(-3)).toBe(3616112766);
  });
});

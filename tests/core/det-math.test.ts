/**
 * src/core/det-math.ts: accuracy against an independent source, the IEEE special values, Node's own
 * bits where the portable functions are meant to equal them, the rule switch, and that the pure
 * cores call nothing else.
 *
 * Accuracy: tests/core/fixtures/det-math-reference.json holds ~3,000 arguments with the correctly
 * rounded results, from mpmath at 256 bits (tests/core/det-math-reference.py, seeded; Python's own
 * math module, glibc, agrees with it on all but tanh's and one log's last bit). Every portable
 * result must be within 1 ulp of it.
 */
import { readFileSync, readdirSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import * as dm from '../../src/core/det-math.js';
import { ACTIVATIONS, activate, activateRange, ACTIVATION_CODE } from '../../src/evolve/genome/activations.js';
import { eulerAngles } from '../../src/sim/sensors.js';
import { ulpDistance } from '../fixtures/multineat-dump.js';

const { hypot2, hypot3, mathRule, portableExp, portableTanh, withMath } = dm;

type Row = number[];
const REF = JSON.parse(readFileSync(new URL('./fixtures/det-math-reference.json', import.meta.url), 'utf8')) as { source: string; cases: Record<string, Row[]> };

const PORTABLE: Record<string, (...a: number[]) => number> = {
  exp: (x) => withMath('portable', () => dm.exp(x)),
  log: (x) => withMath('portable', () => dm.log(x)),
  sin: (x) => withMath('portable', () => dm.sin(x)),
  cos: (x) => withMath('portable', () => dm.cos(x)),
  tanh: (x) => withMath('portable', () => dm.tanh(x)),
  asin: (x) => withMath('portable', () => dm.asin(x)),
  atan2: (y, x) => withMath('portable', () => dm.atan2(y, x)),
  hypot2: (x, y) => hypot2(x, y),
  hypot3: (x, y, z) => hypot3(x, y, z),
};

/** xorshift32 in [0, 1): the same arguments on every run. */
function uniform(seed: number): () => number {
  let s = seed >>> 0;
  return () => { s ^= s << 13; s >>>= 0; s ^= s >>> 17; s ^= s << 5; s >>>= 0; return s / 4294967296; };
}

describe('det-math against correctly rounded references (mpmath)', () => {
  it('the table covers every function', () => {
    expect(REF.source).toMatch(/^mpmath/);
    expect(Object.keys(REF.cases).sort()).toEqual(Object.keys(PORTABLE).sort());
  });
  for (const name of Object.keys(PORTABLE)) {
    it(`${name}: within 1 ulp of the correctly rounded value on every reference argument`, () => {
      const rows = REF.cases[name];
      expect(rows.length).toBeGreaterThan(100);
      let exact = 0;
      for (const row of rows) {
        const args = row.slice(0, -1);
        const want = row[row.length - 1];
        const got = PORTABLE[name](...args);
        const d = ulpDistance(got, want);
        expect(d, `${name}(${args.join(', ')}) = ${got}, want ${want}`).toBeLessThanOrEqual(1);
        if (d === 0) exact++;
      }
      // Mostly correctly rounded, not merely within 1 ulp. Measured, portable (Node 20's Math): exp 91 %
      // (91), log 95 (95), sin 97 (97), cos 97 (97), tanh 79 (79), asin 88 (91), atan2 76 (83), hypot 66 (66).
      expect(exact).toBeGreaterThan(0.6 * rows.length);
    });
  }
});

describe('special values, as ECMAScript specifies them for Math', () => {
  const specials = [NaN, Infinity, -Infinity, 0, -0, 5e-324, -5e-324, 1, -1, 1e308, -1e308];
  for (const name of ['exp', 'log', 'sin', 'cos', 'tanh', 'asin'] as const) {
    it(`${name}: NaN, +-Infinity, +-0, the extremes`, () => {
      for (const x of specials) {
        const want = (Math[name] as (x: number) => number)(x);
        const got = PORTABLE[name](x);
        // Exact where the spec fixes the result (NaN, infinities, signed zeros, +-1); else 1 ulp.
        if (!Number.isFinite(want) || want === 0 || Math.abs(want) === 1) expect(Object.is(got, want), `${name}(${x})`).toBe(true);
        else expect(ulpDistance(got, want), `${name}(${x})`).toBeLessThanOrEqual(1);
      }
    });
  }
  it('atan2 and hypot', () => {
    for (const y of specials) for (const x of specials) {
      const want = Math.atan2(y, x);
      const got = PORTABLE.atan2(y, x);
      if (Number.isNaN(want) || want === 0) expect(Object.is(got, want), `atan2(${y}, ${x})`).toBe(true);
      else expect(ulpDistance(got, want), `atan2(${y}, ${x})`).toBeLessThanOrEqual(1);
      expect(Object.is(hypot2(y, x), Math.hypot(y, x)), `hypot(${y}, ${x})`).toBe(true);
      for (const z of [NaN, Infinity, 0, 1]) expect(Object.is(hypot3(y, x, z), Math.hypot(y, x, z)), `hypot(${y}, ${x}, ${z})`).toBe(true);
    }
  });
});

// Node 20's V8 computes exp, tanh and hypot with msun's code (src/base/ieee754.cc) and its own
// hypot builtin; the portable ones are meant to give exactly those bits, so that for them the new
// rule changes nothing in Node. Another Node's V8 may round otherwise: then this says nothing.
describe.runIf(process.versions.node.startsWith('20.'))("the portable exp, tanh and hypot are Node 20's to the bit", () => {
  const ranges = (name: string, f: (x: number) => number, g: (x: number) => number, spans: [number, number][]) => {
    it(name, () => {
      const u = uniform(0x5eed);
      let differ = 0;
      let n = 0;
      for (const [lo, hi] of spans) {
        for (let i = 0; i < 100_000; i++) {
          const x = lo + (hi - lo) * u();
          n++;
          if (!Object.is(f(x), g(x))) differ++;
        }
      }
      // Random bit patterns: every exponent, subnormals, huge values.
      const buf = new Float64Array(1);
      const words = new Uint32Array(buf.buffer);
      for (let i = 0; i < 100_000; i++) {
        words[0] = Math.floor(u() * 2 ** 32); words[1] = Math.floor(u() * 2 ** 32);
        n++;
        if (!Object.is(f(buf[0]), g(buf[0]))) differ++;
      }
      expect(differ, `of ${n}`).toBe(0);
    });
  };
  ranges('exp', portableExp, Math.exp, [[-50, 50], [-0.5, 0.5], [-1e-8, 1e-8], [700, 709.8], [-746, -700], [0.34, 0.35]]);
  ranges('tanh', portableTanh, Math.tanh, [[-25, 25], [-1.1, 1.1], [-1e-8, 1e-8], [21.9, 22.1]]);
  ranges('hypot of two', (x) => hypot2(x, 0.75 * x + 1), (x) => Math.hypot(x, 0.75 * x + 1), [[-10, 10], [-1e-300, 1e-300], [1e300, 1.7e308]]);
  ranges('hypot of three', (x) => hypot3(x, 1 - x, x * x), (x) => Math.hypot(x, 1 - x, x * x), [[-10, 10], [-1e-160, 1e-160]]);
  it('and the edges: exp(1) = e, exp at the under- and overflow thresholds', () => {
    for (const x of [1, -1, 709.782712893384, 709.7827128933841, -745.1332191019411, -745.1332191019412, 2 ** -28, -(2 ** -28), Math.LN2 / 2]) {
      expect(Object.is(portableExp(x), Math.exp(x)), `exp(${x})`).toBe(true);
    }
  });
});

describe('the math rule', () => {
  it("is 'portable' outside withMath; withMath switches every function and restores the rule, also after a throw", () => {
    expect(mathRule()).toBe('portable');
    expect(dm.MATH_RULE).toBe('portable');
    expect(dm.MATH_RULE_WHEN_ABSENT).toBe('native');
    // 0.3: an argument where stdlib's Cephes asin and V8's fdlibm asin differ in the last bit.
    const x = 0.3;
    const portable = dm.asin(x);
    withMath('native', () => {
      expect(mathRule()).toBe('native');
      expect(dm.exp).toBe(Math.exp);
      expect(dm.asin(x)).toBe(Math.asin(x));
      withMath('portable', () => expect(dm.asin(x)).toBe(portable));
      expect(mathRule()).toBe('native');
    });
    expect(() => withMath('native', () => { throw new Error('boom'); })).toThrow('boom');
    expect(mathRule()).toBe('portable');
    expect(dm.exp).toBe(portableExp);
    expect(() => withMath('fast' as dm.MathRule, () => 0)).toThrow(/unknown math rule fast/);
    expect(dm.isMathRule('native') && dm.isMathRule('portable') && !dm.isMathRule('x')).toBe(true);
  });

  it('the activations and the sensors compute with it', () => {
    // Arguments where the two rules differ, found by search, so the test shows the routing (exp, log
    // and tanh give Node's bits under both rules: the grep below covers them).
    const u = uniform(7);
    const differs = (f: (v: number) => number, g: (v: number) => number): number => {
      for (let i = 0; i < 100_000; i++) { const v = -3 + 6 * u(); if (!Object.is(f(v), g(v))) return v; }
      throw new Error('no differing argument found');
    };
    const s = differs((v) => withMath('portable', () => dm.sin(v)), Math.sin);
    for (const rule of ['native', 'portable'] as const) {
      withMath(rule, () => {
        const sin = rule === 'native' ? Math.sin : dm.sin;
        expect(ACTIVATIONS.signed_sine(s, 1, 0)).toBe(sin(s));
        expect(activate(ACTIVATION_CODE.signed_sine, s, 1, 0)).toBe(sin(s));
        const out = new Float64Array(1);
        activateRange(ACTIVATION_CODE.signed_sine, Float64Array.of(s), 0, 1, 1, 0, out);
        expect(out[0]).toBe(sin(s));
      });
    }
    // eulerAngles: heading and bank are atan2s, attitude an asin.
    const q = [0.1, 0.3, 0.05, Math.sqrt(1 - 0.01 - 0.09 - 0.0025)];
    const [x, y, z, w] = q;
    const want = (atan2: (a: number, b: number) => number, asin: (a: number) => number) => [
      asin(2 * (x * y + z * w)),
      atan2(2 * x * w - 2 * y * z, -x * x + y * y - z * z + w * w),
      atan2(2 * y * w - 2 * x * z, x * x - y * y - z * z + w * w),
    ];
    const native = [0, 0, 0];
    const portable = [0, 0, 0];
    withMath('native', () => eulerAngles(x, y, z, w, native));
    withMath('portable', () => eulerAngles(x, y, z, w, portable));
    expect(native).toEqual(want(Math.atan2, Math.asin));
    expect(portable).toEqual(want((a, b) => withMath('portable', () => dm.atan2(a, b)), (a) => withMath('portable', () => dm.asin(a))));
  });
});

describe('the pure cores call no transcendental Math function but through det-math', () => {
  const TRANSCENDENTAL = /\bMath\.(exp|expm1|log|log1p|log2|log10|sin|cos|tan|sinh|cosh|tanh|asin|acos|atan|atan2|asinh|acosh|atanh|pow|cbrt|hypot)\b/;
  // `**` is pow too; `x ** 2` is exempt: every engine computes it as x * x (scripts/math-compare.ts
  // checks it for Node and Chromium: 0 of 1e6 differ), and squares are common in the physics.
  const POWER = /\*\*(?!\s*2\b)/;
  const files = (dir: string): string[] => readdirSync(dir).flatMap((f) => {
    const p = join(dir, f);
    return statSync(p).isDirectory() ? files(p) : p.endsWith('.ts') ? [p] : [];
  });
  it('src/sim, src/evolve and src/core (det-math.ts itself aside)', () => {
    const offenders: string[] = [];
    const all = [...files('src/sim'), ...files('src/evolve'), ...files('src/core')].filter((f) => !f.endsWith('det-math.ts'));
    expect(all.length).toBeGreaterThan(30);
    for (const f of all) {
      readFileSync(f, 'utf8').split('\n').forEach((line, i) => {
        // Comments may name Math functions (and xoshiro128**).
        const code = line.replace(/\/\/.*$/, '').replace(/\/\*.*?\*\//g, '');
        if (/^\s*(\*|\/\*)/.test(code)) return;
        if (TRANSCENDENTAL.test(code) || POWER.test(code)) offenders.push(`${f}:${i + 1}: ${line.trim()}`);
      });
    }
    expect(offenders).toEqual([]);
  });
});

describe('bitsDiffer (the settling loops\' "changed" test)', () => {
  it('tells doubles apart by value and by the sign of zero, and never calls NaN settled', () => {
    const { bitsDiffer } = dm;
    // Independent expectation: two doubles are the same bits iff their 8 bytes are equal (NaN
    // payloads aside, which the loops never produce from one another).
    const same = (a: number, b: number): boolean => {
      const x = new Float64Array([a, b]);
      const u = new BigUint64Array(x.buffer);
      return u[0] === u[1] && !Number.isNaN(a);
    };
    const values = [0, -0, 1, -1, 1e-300, 5e-324, -5e-324, 0.1 + 0.2, 0.3, Infinity, -Infinity, NaN];
    for (const a of values) for (const b of values) expect(bitsDiffer(a, b), `${a} vs ${b}`).toBe(!same(a, b));
  });
});

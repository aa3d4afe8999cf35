/**
 * Transcendental math for the pure cores (src/sim, src/evolve): the same bits in every JavaScript
 * engine. `Math.exp`, `sin`, `cos`, `log`, `tanh`, `atan2`, `asin`, ... are not required to be
 * correctly rounded, and engines differ in the last bit: Chromium 156 and Node 20 disagree for
 * 3-18 % of arguments (`npx tsx scripts/math-compare.ts`), which a training run amplifies.
 *
 * The 'portable' rule computes them in plain JavaScript from operations IEEE 754 defines exactly
 * (+ - * /, sqrt, truncation, integer and bit operations), which every engine rounds identically:
 * - log, sin, cos, atan2, asin: stdlib-js's ports of FreeBSD msun (fdlibm) and Cephes
 *   (@stdlib/math-base-special-*, exact versions pinned in package.json, no install scripts;
 *   atan2 with one sign fix, portableAtan2);
 * - tanh: msun's method on stdlib's expm1 (portableTanh);
 * - exp: stdlib's (msun's) algorithm with a cheaper exact last step (portableExp);
 * - hypot2 / hypot3: V8's own Math.hypot algorithm, plain IEEE arithmetic (see hypot2).
 * Node 20's V8 computes exp, tanh and hypot with msun's code too, so for them 'portable' gives
 * Node's bits exactly; sin and cos differ from Node in ~1 % of arguments (msun's newer cosine
 * kernel), atan2 and asin in ~10-25 % (Cephes). All are within 1 ulp of the true value on the
 * reference table in tests/core/det-math.test.ts.
 *
 * The 'native' rule is the engine's own Math: what every genome file measured before the rule
 * existed (in Node, so it reproduces such a file's recorded fitness in Node only). Files record
 * the rule (`fitness.math`, absent: 'native'); new evaluations use 'portable' (MATH_RULE).
 *
 * The rule is chosen per evaluation with `withMath(rule, fn)`: everything inside `fn` is
 * synchronous, so the module-level choice cannot leak into another evaluation. Outside any
 * `withMath` the rule is 'portable'. The functions are live bindings: import them by name
 * (`import { exp } from '../core/det-math.js'`) and call them; never keep one in a variable
 * that outlives a `withMath`.
 *
 * Math.sqrt, abs, floor, ceil, round, trunc, min, max, fround and imul are exact and stay.
 */
import stdLn from '@stdlib/math-base-special-ln';
import stdSin from '@stdlib/math-base-special-sin';
import stdCos from '@stdlib/math-base-special-cos';
import stdExpm1 from '@stdlib/math-base-special-expm1';
import stdAtan2 from '@stdlib/math-base-special-atan2';
import stdAsin from '@stdlib/math-base-special-asin';

export const MATH_RULES = ['native', 'portable'] as const;
export type MathRule = (typeof MATH_RULES)[number];
/** The rule every new evaluation uses (and new genome files record). */
export const MATH_RULE: MathRule = 'portable';
/** The rule of a genome file that records none: its fitness was measured with Node's Math. */
export const MATH_RULE_WHEN_ABSENT: MathRule = 'native';

export function isMathRule(s: unknown): s is MathRule {
  return s === 'native' || s === 'portable';
}

type Unary = (x: number) => number;
type Binary = (y: number, x: number) => number;

interface MathSet { exp: Unary; log: Unary; sin: Unary; cos: Unary; tanh: Unary; atan2: Binary; asin: Unary }

// exp: the algorithm (and constants) of stdlib's exp, FreeBSD msun's e_exp.c: k = round(x / ln 2),
// r = x - k ln 2 in two parts, a degree-5 minimax polynomial, then y * 2^k. The last step differs
// from stdlib's code: it scales with its ldexp (word surgery through typed arrays; stdlib's exp took
// 1.5x the time of V8's Math.exp, this one 1.1x) and flushes the smallest subnormal results to 0, where msun rounds; here y is multiplied
// by an exact power of two from a table, one rounding of the same exact product (below 2^-1022 in
// two steps, the first exact), as msun does. With msun's (and V8's) exp(1) = e, the result is Node
// 20's Math.exp to the bit (tests/core/det-math.test.ts: millions of arguments, and the edges).
// exp dominates the CPPN decode and the sigmoid substrate.
const LN2_HI = 6.93147180369123816490e-01;
const LN2_LO = 1.90821492927058770002e-10;
const LOG2_E = 1.44269504088896338700e+00;
const EXP_OVERFLOW = 7.09782712893383973096e+02;
const EXP_UNDERFLOW = -7.45133219101941108420e+02;
const EXP_NEAR_ZERO = 3.725290298461914e-9; // 2^-28
const P1 = 0.16666666666666602;
const P2 = -0.0027777777777015593;
const P3 = 0.00006613756321437934;
const P4 = -0.0000016533902205465252;
const P5 = 4.1381367970572385e-8;
/** POW2[k + 1022] = 2^k for k in [-1022, 1023], each exact (built by doubling and halving 1). */
const POW2 = new Float64Array(2046);
POW2[1022] = 1;
for (let k = 1; k <= 1023; k++) POW2[1022 + k] = POW2[1021 + k] * 2;
for (let k = 1; k <= 1022; k++) POW2[1022 - k] = POW2[1023 - k] / 2;
const TWO_M1000 = POW2[22]; // 2^-1000

export function portableExp(x: number): number {
  if (x !== x || x === Infinity) return x;
  if (x === -Infinity) return 0;
  if (x > EXP_OVERFLOW) return Infinity;
  if (x < EXP_UNDERFLOW) return 0;
  if (x > -EXP_NEAR_ZERO && x < EXP_NEAR_ZERO) return 1 + x;
  if (x === 1) return Math.E; // the one argument where msun's method misses the correctly rounded e (V8 special-cases it too)
  const k = Math.trunc(x < 0 ? LOG2_E * x - 0.5 : LOG2_E * x + 0.5);
  const hi = x - k * LN2_HI;
  const lo = k * LN2_LO;
  const r = hi - lo;
  const t = r * r;
  const c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
  const y = 1 - (lo - (r * c) / (2 - c) - hi);
  if (k === 0) return y;
  if (k >= -1022) return k <= 1023 ? y * POW2[k + 1022] : y * 2 * POW2[2045];
  return y * POW2[k + 2022] * TWO_M1000;
}

/**
 * tanh by FreeBSD msun's method (s_tanh.c) on stdlib's port of its expm1: 1 - 2/(expm1(2|x|) + 2)
 * for |x| >= 1, -t/(t + 2) with t = expm1(-2|x|) below, x itself under 2^-28, +-1 from 22 on:
 * within 1 ulp, and Node 20's Math.tanh to the bit (tests/core/det-math.test.ts). stdlib's own tanh
 * (a Cephes rational approximation, up to 3 ulp off) moved one of the original walker's decoded
 * weights 448 ulp off MultiNEAT's (a difference near the link expression threshold).
 */
export function portableTanh(x: number): number {
  const ax = Math.abs(x);
  if (ax !== ax) return x;
  let z: number;
  if (ax < 22) {
    if (ax < 3.725290298461914e-9) return x; // 2^-28: tanh(x) rounds to x
    if (ax >= 1) {
      const t = stdExpm1(2 * ax);
      z = 1 - 2 / (t + 2);
    } else {
      const t = stdExpm1(-2 * ax);
      z = -t / (t + 2);
    }
  } else {
    z = 1;
  }
  return x >= 0 ? z : -z;
}

/**
 * stdlib's atan2, with its one sign slip put right: for y < 0 and x < 0 with y / x underflowing
 * to 0 (e.g. atan2(-1e-300, -1e300)) it returns +pi; atan2 of a negative y is never positive, and
 * the right value is -pi. No other result changes.
 */
export function portableAtan2(y: number, x: number): number {
  const r = stdAtan2(y, x);
  return y < 0 && r > 0 ? -r : r;
}

const PORTABLE: MathSet = { exp: portableExp, log: stdLn, sin: stdSin, cos: stdCos, tanh: portableTanh, atan2: portableAtan2, asin: stdAsin };
const NATIVE: MathSet = { exp: Math.exp, log: Math.log, sin: Math.sin, cos: Math.cos, tanh: Math.tanh, atan2: Math.atan2, asin: Math.asin };

let current: MathRule = 'portable';
export let exp: Unary = PORTABLE.exp;
/** Natural logarithm. */
export let log: Unary = PORTABLE.log;
export let sin: Unary = PORTABLE.sin;
export let cos: Unary = PORTABLE.cos;
export let tanh: Unary = PORTABLE.tanh;
export let atan2: Binary = PORTABLE.atan2;
export let asin: Unary = PORTABLE.asin;

function use(rule: MathRule): void {
  const set = rule === 'native' ? NATIVE : PORTABLE;
  current = rule;
  exp = set.exp; log = set.log; sin = set.sin; cos = set.cos; tanh = set.tanh; atan2 = set.atan2; asin = set.asin;
}

/** The rule in force. */
export function mathRule(): MathRule {
  return current;
}

/** Runs `fn` (synchronous) with `rule`'s functions, restoring the previous rule afterwards. */
export function withMath<T>(rule: MathRule, fn: () => T): T {
  if (!isMathRule(rule)) throw new RangeError(`unknown math rule ${String(rule)} (known: ${MATH_RULES.join(', ')})`);
  const previous = current;
  use(rule);
  try {
    return fn();
  } finally {
    use(previous);
  }
}

/**
 * sqrt(x^2 + y^2) as V8's Math.hypot computes it: scale by the largest magnitude, a compensated
 * (Kahan) sum of the squares in argument order, sqrt, scale back; Infinity before NaN. Plain IEEE
 * arithmetic, so the same bits in every engine, and Node's Math.hypot's exactly (tested), which
 * other engines' Math.hypot need not be. The same under both rules.
 */
export function hypot2(x: number, y: number): number {
  const a = Math.abs(x);
  const b = Math.abs(y);
  if (a === Infinity || b === Infinity) return Infinity;
  if (a !== a || b !== b) return NaN;
  const max = a > b ? a : b;
  if (max === 0) return 0;
  const na = a / max;
  const nb = b / max;
  // Compensated (Kahan) sum of the squares, in argument order.
  let sum = 0;
  let c = 0;
  let s = na * na - c;
  let p = sum + s;
  c = (p - sum) - s; sum = p;
  s = nb * nb - c;
  p = sum + s;
  sum = p;
  return Math.sqrt(sum) * max;
}

/** sqrt(x^2 + y^2 + z^2) as V8's Math.hypot computes it (see hypot2). */
export function hypot3(x: number, y: number, z: number): number {
  const a = Math.abs(x);
  const b = Math.abs(y);
  const d = Math.abs(z);
  if (a === Infinity || b === Infinity || d === Infinity) return Infinity;
  if (a !== a || b !== b || d !== d) return NaN;
  let max = a > b ? a : b;
  if (d > max) max = d;
  if (max === 0) return 0;
  const na = a / max;
  const nb = b / max;
  const nd = d / max;
  let sum = 0;
  let c = 0;
  let s = na * na - c;
  let p = sum + s;
  c = (p - sum) - s; sum = p;
  s = nb * nb - c;
  p = sum + s;
  c = (p - sum) - s; sum = p;
  s = nd * nd - c;
  p = sum + s;
  sum = p;
  return Math.sqrt(sum) * max;
}

/**
 * True when a and b differ as doubles would show it: by value, or +0 against -0 (1/0 = +-Infinity).
 * The settling loops (cppn.ts, substrate-network.ts) stop at the pass that changes no activation
 * this way, so a run that stops early equals a run of all the passes, to the bit. NaN differs from
 * everything, itself included, so a NaN never counts as settled.
 */
export function bitsDiffer(a: number, b: number): boolean {
  return a !== b || (a === 0 && 1 / a !== 1 / b);
}

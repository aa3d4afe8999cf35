/**
 * Transcendental math for the pure cores (src/sim, src/evolve): the same bits in every JavaScript
 * engine. `Math.exp`, `sin`, `cos`, `log`, `tanh`, `atan2`, `asin`, ... are not required to be
 * correctly rounded, and engines differ in the last bit: Chromium 156 and Node 20 disagree for
 * 3-18 % of arguments (scripts/math-compare.ts), which a training run from scratch amplifies.
 *
 * The 'portable' rule computes them with stdlib-js's ports of FreeBSD msun / fdlibm and Cephes
 * (@stdlib/math-base-special-*, exact versions pinned in package.json; tanh from their expm1, see
 * portableTanh), which use only IEEE-754
 * operations that every engine rounds identically (+ - * /, sqrt, integer and bit operations), so
 * Node, Chromium and any other engine agree to the bit. Their accuracy is within a few ulp.
 *
 * The 'native' rule is the engine's own Math: what every genome file measured before the rule
 * existed (in Node, so it reproduces such a file's recorded fitness in Node). Files record the
 * rule (`fitness.math`, absent: 'native'); new evaluations use 'portable' (MATH_RULE).
 *
 * The rule is chosen per evaluation with `withMath(rule, fn)`: everything inside `fn` is
 * synchronous, so the module-level choice cannot leak into another evaluation. Outside any
 * `withMath` the rule is 'portable'. The functions are live bindings: import them by name
 * (`import { exp } from '../core/det-math.js'`) and call them; never copy one into a variable
 * that outlives a `withMath`.
 *
 * hypot is the same under both rules: V8's Math.hypot is itself plain IEEE arithmetic (scale by
 * the largest magnitude, compensated sum of squares, sqrt), and `hypot2` / `hypot3` compute it
 * with the same operations in the same order, so they equal Node's Math.hypot bit for bit
 * (tests/core/det-math.test.ts) in every engine, while other engines' Math.hypot need not.
 *
 * Math.sqrt, abs, floor, ceil, round, trunc, min, max, fround and imul are exact and stay.
 */
import stdExp from '@stdlib/math-base-special-exp';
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

/**
 * tanh by FreeBSD msun's method (s_tanh.c) on stdlib's port of its expm1: 1 - 2/(expm1(2|x|) + 2)
 * for |x| >= 1, -t/(t + 2) with t = expm1(-2|x|) below, x itself under 2^-28, +-1 from 22 on. stdlib's own tanh
 * (a Cephes rational approximation, up to 3 ulp off) moved one of the original walker's decoded
 * weights 448 ulp off MultiNEAT's (a difference near the expression threshold); this one is
 * within 1 ulp (tests/core/det-math.test.ts).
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

const PORTABLE: MathSet = { exp: stdExp, log: stdLn, sin: stdSin, cos: stdCos, tanh: portableTanh, atan2: stdAtan2, asin: stdAsin };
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

/** sqrt(x^2 + y^2) as V8's Math.hypot computes it (see the header): the same bits everywhere. */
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

/** sqrt(x^2 + y^2 + z^2) as V8's Math.hypot computes it (see the header): the same bits everywhere. */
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

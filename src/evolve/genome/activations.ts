/**
 * The CPPN activation set, with MultiNEAT's formulas (NeuralNetwork.cpp at the
 * original's commit). A is the slope/frequency, B the shift.
 *
 * The expressions copy MultiNEAT's operation order (e.g. signed sigmoid as
 * (1/(1+e) - 0.5) * 2, tanh-cubic as x*x*x*A) so that results agree to the
 * last bit where the math libraries do. As in that MultiNEAT version, tanh and
 * tanh-cubic ignore B, unsigned step fires at x > 0.5 + B, and relu/softplus
 * take no parameters.
 *
 * Each function is a named constant: neataptic stores a node's squash by the
 * function's `name`, and a minifier would erase inferred names, so names are
 * set explicitly and never depend on the bundler.
 */
import type { ActivationName } from './genome-types.js';
import { exp, log, sin, tanh } from '../../core/det-math.js';

export type ActivationFn = (x: number, a: number, b: number) => number;

export const ACTIVATIONS: Readonly<Record<ActivationName, ActivationFn>> = {
  signed_sigmoid: (x, a, b) => (1 / (1 + exp(-a * x - b)) - 0.5) * 2,
  unsigned_sigmoid: (x, a, b) => 1 / (1 + exp(-a * x - b)),
  tanh: (x, a) => tanh(x * a),
  tanh_cubic: (x, a) => tanh(x * x * x * a),
  signed_step: (x, _a, b) => (x > b ? 1 : -1),
  unsigned_step: (x, _a, b) => (x > 0.5 + b ? 1 : 0),
  signed_gauss: (x, a, b) => (exp(-a * x * x + b) - 0.5) * 2,
  unsigned_gauss: (x, a, b) => exp(-a * x * x + b),
  abs: (x, _a, b) => Math.abs(x + b),
  signed_sine: (x, a, b) => sin(x * a + b),
  unsigned_sine: (x, a, b) => (sin(x * a + b) + 1) / 2,
  linear: (x, _a, b) => x + b,
  relu: (x) => (x > 0 ? x : 0),
  softplus: (x) => log(1 + exp(x)),
};

export const ACTIVATION_NAMES = Object.keys(ACTIVATIONS) as ActivationName[];

/** MultiNEAT's enum order (the .genome files store these integers). */
export const MULTINEAT_ACTIVATION_ORDER: readonly ActivationName[] = [
  'signed_sigmoid', 'unsigned_sigmoid', 'tanh', 'tanh_cubic', 'signed_step', 'unsigned_step',
  'signed_gauss', 'unsigned_gauss', 'abs', 'signed_sine', 'unsigned_sine', 'linear', 'relu', 'softplus',
];

/** Integer code per activation, used by the compiled evaluators' switch. */
export const ACTIVATION_CODE: Readonly<Record<ActivationName, number>> = Object.fromEntries(
  MULTINEAT_ACTIVATION_ORDER.map((n, i) => [n, i]),
) as Record<ActivationName, number>;

export function isActivationName(s: unknown): s is ActivationName {
  return typeof s === 'string' && Object.prototype.hasOwnProperty.call(ACTIVATIONS, s);
}

/** Apply activation `code` (see ACTIVATION_CODE); a switch keeps the hot loop monomorphic. */
export function activate(code: number, x: number, a: number, b: number): number {
  switch (code) {
    case 0: return (1 / (1 + exp(-a * x - b)) - 0.5) * 2;
    case 1: return 1 / (1 + exp(-a * x - b));
    case 2: return tanh(x * a);
    case 3: return tanh(x * x * x * a);
    case 4: return x > b ? 1 : -1;
    case 5: return x > 0.5 + b ? 1 : 0;
    case 6: return (exp(-a * x * x + b) - 0.5) * 2;
    case 7: return exp(-a * x * x + b);
    case 8: return Math.abs(x + b);
    case 9: return sin(x * a + b);
    case 10: return (sin(x * a + b) + 1) / 2;
    case 11: return x + b;
    case 12: return x > 0 ? x : 0;
    case 13: return log(1 + exp(x));
    default: throw new RangeError(`unknown activation code ${code}`);
  }
}

/**
 * out[k] = f(x[from + k]) for k in 0..to-from-1: `activate` over a range, with the dispatch
 * hoisted out of the loop (the CPPN batch evaluator spends most of its time here). Same
 * expressions as `activate`, so the same bits.
 */
export function activateRange(code: number, x: Float64Array, from: number, to: number, a: number, b: number, out: Float64Array): void {
  let k = 0;
  switch (code) {
    case 0: for (let i = from; i < to; i++) out[k++] = (1 / (1 + exp(-a * x[i] - b)) - 0.5) * 2; return;
    case 2: for (let i = from; i < to; i++) out[k++] = tanh(x[i] * a); return;
    case 3: for (let i = from; i < to; i++) { const v = x[i]; out[k++] = tanh(v * v * v * a); } return;
    case 6: for (let i = from; i < to; i++) { const v = x[i]; out[k++] = (exp(-a * v * v + b) - 0.5) * 2; } return;
    case 8: for (let i = from; i < to; i++) out[k++] = Math.abs(x[i] + b); return;
    case 9: for (let i = from; i < to; i++) out[k++] = sin(x[i] * a + b); return;
    case 11: for (let i = from; i < to; i++) out[k++] = x[i] + b; return;
    default: for (let i = from; i < to; i++) out[k++] = activate(code, x[i], a, b);
  }
}

/**
 * NEAT's own benchmarks (Stanley & Miikkulainen 2002, "Evolving Neural Networks through
 * Augmenting Topologies", sections 4.1 and 4.2), as pure functions: XOR and double-pole balancing
 * with velocities. `arachne bench --neat` (bench/neat-bench.ts) runs them over many seeds.
 *
 * The genomes are CppnGenomes evaluated by CompiledCppn (MultiNEAT semantics: flush, then up to 8
 * synchronous passes), with one activation, the paper's steepened sigmoid 1 / (1 + e^(-4.9 x))
 * (unsigned_sigmoid with slope A = 4.9 everywhere). Recurrence is off: every new link is
 * feed-forward, so a query is one feed-forward activation (all benchmark networks are far
 * shallower than 8 layers).
 *
 * Evaluations are counted as the paper counts them (NEAT's C++ xor_test: pop_size * generations
 * before the solution + the solver's place in its generation), except that a genome that is the same
 * network as one already evaluated is not evaluated again (Population.repeats()): it costs nothing.
 * `genomes` counts every genome up to the solver, repeats included, as the paper's count does.
 */
import { cos, sin } from '../../core/det-math.js';
import { Rng } from '../../core/rng.js';
import { ACTIVATION_NAMES } from '../genome/activations.js';
import { CompiledCppn } from '../genome/cppn.js';
import type { ActivationName, CppnGenome } from '../genome/genome-types.js';
import { type NeatParams, makeNeatParams } from './params.js';
import { Population } from './population.js';

/** The paper's steepened sigmoid: unsigned_sigmoid with A = 4.9. */
const SIGMOID_SLOPE = 4.9;

const only = (name: ActivationName): Record<ActivationName, number> =>
  Object.fromEntries(ACTIVATION_NAMES.map((n) => [n, n === name ? 1 : 0])) as Record<ActivationName, number>;

/**
 * The paper's parameters (section 4.1, and NEAT 1.2's p2nv.ne where the paper is silent), mapped
 * onto NeatParams. What does not map: mutations here are one per baby by roulette (NEAT: add-node,
 * else add-link, else weights with p 0.9; the roulette weights 0.03 / 0.05 / 0.9 give nearly the same
 * mix). Initial weights are uniform in +-maxWeight and new links in +-2.5 (NEAT's code: +-1; variant
 * `code` below has that and NEAT's code's other details, variant `text` the paper's text read literally;
 * neither changes the figures beyond run-to-run noise).
 */
export const NEAT_PAPER_OVERRIDES: Partial<NeatParams> = {
  populationSize: 150,
  // Speciation: delta = c1 E + c2 D + c3 W, c1 = c2 = 1, c3 = 0.4, threshold 3.0, fixed.
  dynamicCompatibility: false,
  compatThreshold: 3.0,
  excessCoeff: 1, disjointCoeff: 1, weightDiffCoeff: 0.4,
  activationADiffCoeff: 0, activationBDiffCoeff: 0, activationFunctionDiffCoeff: 0,
  // A species that has not improved in 15 generations does not reproduce; no age boost or penalty.
  speciesMaxStagnation: 15, youngAgeFitnessBoost: 1, oldAgePenalty: 1,
  // The best 20% of a species breed, picked uniformly; the champion of a species of more than five is copied.
  survivalRate: 0.2, tournamentSize: 0, rouletteWheelSelection: false, eliteFraction: 0, championMinSpeciesSize: 5,
  // 25% of offspring by mutation alone; crossover babies mutated with p 0.8 (NEAT's mate_only_prob 0.2).
  crossoverRate: 0.75, overallMutationRate: 0.8, interspeciesCrossoverRate: 0.001, multipointCrossoverRate: 0.6,
  // Structural mutation: add node 0.03, add link 0.05; weights 0.9 (power 2.5, capped at +-8).
  mutateAddNeuronProb: 0.03, mutateAddLinkProb: 0.05, mutateRemLinkProb: 0, mutateRemSimpleNeuronProb: 0,
  mutateNeuronActivationTypeProb: 0, mutateActivationAProb: 0, mutateActivationBProb: 0,
  mutateWeightsProb: 0.9, mutateWeightsSevereProb: 0.5, weightMutationRate: 1,
  weightMutationMaxPower: 2.5, weightReplacementMaxPower: 2.5, maxWeight: 8,
  linkTries: 20, recurrentProb: 0, recurrentLoopProb: 0, mutateAddLinkFromBiasProb: 0,
  // The steepened sigmoid everywhere.
  activationProbs: only('unsigned_sigmoid'), seedOutputActivation: 'unsigned_sigmoid', seedHiddenActivation: 'unsigned_sigmoid',
  minActivationA: SIGMOID_SLOPE, maxActivationA: SIGMOID_SLOPE, activationAMutationMaxPower: 0,
  minActivationB: 0, maxActivationB: 0, activationBMutationMaxPower: 0,
  // NEAT starts from the minimal genome with random weights, unmutated.
  mutateInitialPopulation: false, innovationsForever: false,
};

/**
 * Variant `code`: NEAT 1.2.1's C++ (the authors' release) where it is more specific than the
 * paper or differs from the MultiNEAT-derived defaults: seed weights U(-1, 1) (Population::spawn)
 * and new links U(-1, 1) (mutate_add_link); on population stagnation the two chosen species' offspring
 * are copies of their champions, mostly weight-mutated (super_champ_offspring); babies are speciated
 * against each species' champion just evaluated, oldest species first (Species::first()); the best
 * species is not exempt from the 15-generation stagnation rule.
 */
export const NEAT_CODE_OVERRIDES: Partial<NeatParams> = {
  initialWeightRange: 1, newLinkWeightRange: 1, stagnationChampionClones: true, speciateByChampion: true, stagnationSparesBest: false,
};

/**
 * Variant `text`: the paper's text read literally where the default follows MultiNEAT: each
 * weight of a weight mutation is perturbed with p 0.9 and replaced with p 0.1 (instead of the
 * severe/non-severe scheme, which replaces 10% of the weights on average too), and a stagnant
 * species does not reproduce even when it holds the best fitness.
 */
export const NEAT_TEXT_OVERRIDES: Partial<NeatParams> = { weightReplacementRate: 0.1, stagnationSparesBest: false };

export type BenchVariant = 'default' | 'code' | 'text';
export const BENCH_VARIANTS: Record<BenchVariant, Partial<NeatParams>> = { default: {}, code: NEAT_CODE_OVERRIDES, text: NEAT_TEXT_OVERRIDES };

/** The benchmark parameters of `task` under `variant` (default: the table below, NEAT_PAPER_OVERRIDES). */
export function benchParams(task: BenchTask, variant: BenchVariant = 'default'): NeatParams {
  return makeNeatParams(BENCH_VARIANTS[variant], BENCH_TASKS[task].params);
}

/** XOR: inputs x, y and the bias; one output. */
export const XOR_BENCH_PARAMS: Readonly<NeatParams> = makeNeatParams({ ...NEAT_PAPER_OVERRIDES, cppnInputs: 3, cppnOutputs: 1 });

/** Double pole: six state inputs and the bias; one output (the force). */
export const POLE_BENCH_PARAMS: Readonly<NeatParams> = makeNeatParams({ ...NEAT_PAPER_OVERRIDES, cppnInputs: 7, cppnOutputs: 1 });

export interface TaskResult {
  fitness: number;
  solved: boolean;
}

const XOR_CASES = [[0, 0, 0], [0, 1, 1], [1, 0, 1], [1, 1, 0]] as const;

/**
 * The paper's XOR fitness: (4 - sum |out - target|)^2; solved when every output is on the right
 * side of 0.5 (NEAT's xor_evaluate).
 */
export function evaluateXor(g: CppnGenome): TaskResult {
  const cppn = new CompiledCppn(g);
  const out = [0];
  let err = 0;
  let solved = true;
  for (const [x, y, target] of XOR_CASES) {
    cppn.query([x, y, 1], out);
    err += Math.abs(out[0] - target);
    if ((out[0] >= 0.5 ? 1 : 0) !== target) solved = false;
  }
  return { fitness: (4 - err) ** 2, solved };
}

/**
 * Double-pole balancing (Wieland 1991; the constants of Gomez's simulator that NEAT used): a 1 kg
 * cart on a +-2.4 m track carrying two poles hinged side by side, 1 m / 0.1 kg and 0.1 m / 0.01 kg
 * (half-lengths 0.5 and 0.05 m), cart friction 5e-4, pivot friction 2e-6, g = 9.8 m/s^2; force
 * +-10 N; explicit Euler steps of 0.01 s; failure when the cart leaves the track or either pole
 * passes 36 degrees. The long pole starts at 0.07 rad (4.0 degrees; NEAT's experiment code,
 * CartPole::init, whose comment still says "one_degree"), everything else at rest. NEAT's code
 * integrates with two Runge-Kutta steps of 0.01 s per network activation and leaves the cart
 * friction out; here it is Wieland's equations with one Euler step of 0.01 s per activation.
 */
export const DOUBLE_POLE = {
  gravity: -9.8,
  cartMass: 1.0,
  poleMass: [0.1, 0.01],
  halfLength: [0.5, 0.05],
  cartFriction: 0.0005,
  poleFriction: 0.000002,
  forceMag: 10,
  dt: 0.01,
  trackLimit: 2.4,
  failureAngle: (36 * Math.PI) / 180,
  startAngle: 0.07,
  /** Steps that count as success (1,000 s simulated). */
  maxSteps: 100_000,
} as const;

/** State [x, x', theta1, theta1', theta2, theta2'] (m, m/s, rad, rad/s). */
export type PoleState = Float64Array;

export function doublePoleStart(): PoleState {
  return Float64Array.of(0, 0, DOUBLE_POLE.startAngle, 0, 0, 0);
}

/** Wieland's equations: [x'', theta1'', theta2''] for force `force` (N) in state `s`. */
export function doublePoleAccelerations(s: PoleState, force: number): [number, number, number] {
  const { gravity: g, cartMass, poleMass, halfLength, cartFriction, poleFriction } = DOUBLE_POLE;
  const dx = s[1];
  let fSum = 0;
  let mSum = 0;
  const tmp: number[] = [0, 0];
  for (let i = 0; i < 2; i++) {
    const th = s[2 + 2 * i];
    const w = s[3 + 2 * i];
    const m = poleMass[i];
    const l = halfLength[i];
    const c = cos(th);
    const sn = sin(th);
    tmp[i] = (poleFriction * w) / (m * l);
    fSum += m * l * w * w * sn + 0.75 * m * c * (tmp[i] + g * sn);
    mSum += m * (1 - 0.75 * c * c);
  }
  const sgn = dx > 0 ? 1 : dx < 0 ? -1 : 0;
  const ddx = (force - cartFriction * sgn + fSum) / (cartMass + mSum);
  const dd = [0, 1].map((i) => {
    const th = s[2 + 2 * i];
    return (-0.75 * (ddx * cos(th) + g * sin(th) + tmp[i])) / halfLength[i];
  });
  return [ddx, dd[0], dd[1]];
}

/** One explicit Euler step of DOUBLE_POLE.dt, in place. */
export function doublePoleStep(s: PoleState, force: number): void {
  const [ddx, dd1, dd2] = doublePoleAccelerations(s, force);
  const dt = DOUBLE_POLE.dt;
  s[0] += dt * s[1];
  s[1] += dt * ddx;
  s[2] += dt * s[3];
  s[3] += dt * dd1;
  s[4] += dt * s[5];
  s[5] += dt * dd2;
}

export function doublePoleFailed(s: PoleState): boolean {
  const a = DOUBLE_POLE.failureAngle;
  return Math.abs(s[0]) > DOUBLE_POLE.trackLimit || Math.abs(s[2]) > a || Math.abs(s[4]) > a;
}

/**
 * The network's inputs, scaled as in NEAT's experiment: x / 4.8, x' / 2, theta / 0.52 (30 degrees),
 * theta' / 2, and the bias input 0.5.
 */
export function doublePoleInputs(s: PoleState, out: number[]): void {
  out[0] = s[0] / 4.8;
  out[1] = s[1] / 2;
  out[2] = s[2] / 0.52;
  out[3] = s[3] / 2;
  out[4] = s[4] / 0.52;
  out[5] = s[5] / 2;
  out[6] = 0.5;
}

/** Fitness = steps balanced (at most maxSteps); solved = balanced for all of them. Output o in [0, 1] pushes (2 o - 1) * 10 N. */
export function evaluateDoublePole(g: CppnGenome, maxSteps: number = DOUBLE_POLE.maxSteps): TaskResult {
  const cppn = new CompiledCppn(g);
  const s = doublePoleStart();
  const input = new Array<number>(7).fill(0);
  const out = [0];
  let steps = 0;
  while (steps < maxSteps) {
    doublePoleInputs(s, input);
    cppn.query(input, out);
    doublePoleStep(s, (2 * out[0] - 1) * DOUBLE_POLE.forceMag);
    if (doublePoleFailed(s)) break;
    steps++;
  }
  return { fitness: steps, solved: steps >= maxSteps };
}

export type BenchTask = 'xor' | 'pole';

export const BENCH_TASKS: Record<BenchTask, { params: Readonly<NeatParams>; evaluate: (g: CppnGenome) => TaskResult }> = {
  xor: { params: XOR_BENCH_PARAMS, evaluate: evaluateXor },
  pole: { params: POLE_BENCH_PARAMS, evaluate: evaluateDoublePole },
};

export interface RunResult {
  seed: number;
  solved: boolean;
  /** Generation (0 = initial) of the first solution, or the generations run. */
  generations: number;
  /** Genomes actually evaluated up to and including the first solution (all of them on a failure). */
  evaluations: number;
  /** Genomes bred up to and including the first solution, repeats included. */
  genomes: number;
  /** Hidden nodes and enabled links of the first solution (null on a failure). */
  hidden: number | null;
  enabledLinks: number | null;
}

/**
 * One run: population from `new Rng(seed)`, up to `maxGenerations` generations, stopping at the
 * first genome that solves the task. Exact copies of evaluated genomes reuse their scores.
 */
export function runBenchmark(
  evaluate: (g: CppnGenome) => TaskResult, params: Readonly<NeatParams>, seed: number, maxGenerations: number,
): RunResult {
  const pop = Population.create(params, new Rng(seed));
  let evaluations = 0;
  let genomes = 0;
  for (let gen = 0; gen < maxGenerations; gen++) {
    const gs = pop.ask();
    const repeats = pop.repeats();
    const scores: (number | undefined)[] = [];
    for (let i = 0; i < gs.length; i++) {
      genomes++;
      // A repeat was scored before (or is the same network as an earlier genome of this generation): no evaluation, no new solution.
      if (repeats[i] !== null) { scores.push(undefined); continue; }
      evaluations++;
      const r = evaluate(gs[i]);
      if (r.solved) {
        const g = gs[i];
        return {
          seed, solved: true, generations: gen, evaluations, genomes,
          hidden: g.nodes.filter((n) => n.kind === 'hidden').length, enabledLinks: g.connections.filter((c) => c.enabled).length,
        };
      }
      scores.push(r.fitness);
    }
    pop.tell(pop.fillRepeats(scores));
  }
  return { seed, solved: false, generations: maxGenerations, evaluations, genomes, hidden: null, enabledLinks: null };
}

export interface BenchSummary {
  runs: number;
  failures: number;
  /** Over all runs (a failure counts with the evaluations it spent), as the paper's worst case does. */
  evaluations: { mean: number; median: number; worst: number };
  /** Over solved runs. */
  solvedEvaluationsMean: number | null;
  genomesMean: number;
  generationsMean: number;
  hiddenMean: number | null;
  enabledLinksMean: number | null;
}

export function summarize(results: readonly RunResult[]): BenchSummary {
  const evals = results.map((r) => r.evaluations).sort((a, b) => a - b);
  const solved = results.filter((r) => r.solved);
  const mean = (xs: number[]): number => xs.reduce((a, b) => a + b, 0) / xs.length;
  const n = evals.length;
  const median = n % 2 ? evals[(n - 1) / 2] : (evals[n / 2 - 1] + evals[n / 2]) / 2;
  return {
    runs: n,
    failures: n - solved.length,
    evaluations: { mean: mean(evals), median, worst: evals[n - 1] },
    solvedEvaluationsMean: solved.length ? mean(solved.map((r) => r.evaluations)) : null,
    genomesMean: mean(results.map((r) => r.genomes)),
    generationsMean: mean(results.map((r) => r.generations)),
    hiddenMean: solved.length ? mean(solved.map((r) => r.hidden!)) : null,
    enabledLinksMean: solved.length ? mean(solved.map((r) => r.enabledLinks!)) : null,
  };
}

/**
 * NEAT 1.2.1 (the authors' C++ release, github.com/andnovar/NEAT = Kenneth Stanley's code), run
 * here with its own parameter file test.ne (the paper's parameters) and start genomes, srand seeds
 * 1-6 (XOR, 100 runs each) and 1-3 (double pole with velocities, `pole2_test(100, 1)`), compiled
 * with -O2 and NNode::depth's loop cut-off lowered from 100 to 30 (looped networks otherwise took
 * hours). A failure counts as 15,000 evaluations (100 generations of 150) here, as in `summarize`;
 * its evaluations count every genome, repeats included (compare `genomes bred`).
 */
export const NEAT_121_FIGURES: Record<BenchTask, { evaluations: number; median: number; worst: number; failures: number; hidden: number | null; runs: number }> = {
  xor: { evaluations: 6083, median: 5130, worst: 15000, failures: 24, hidden: 2.77, runs: 600 },
  pole: { evaluations: 3809, median: 3190, worst: 13838, failures: 0, hidden: null, runs: 300 },
};

/** The paper's figures (Stanley & Miikkulainen 2002): XOR over 100 runs, double pole with velocities. */
export const PAPER_FIGURES: Record<BenchTask, { evaluations: number; worst: number | null; failures: number; hidden: number | null; runs: number }> = {
  xor: { evaluations: 4755, worst: 13459, failures: 0, hidden: 2.35, runs: 100 },
  pole: { evaluations: 3600, worst: null, failures: 0, hidden: null, runs: 120 },
};

/**
 * NEAT hyper-parameters: one table, MultiNEAT's names in camelCase ("Treshold" spelt right).
 *
 * Each field is written once, in PARAM_SPECS (meaning in the comment, default, kind and range);
 * the NeatParams type, the defaults and the validator are all derived from that table, so a new
 * field cannot be documented in one place and forgotten in another.
 *
 * Defaults are the original project's `Experiment::getDefaultParameters()` (original-implementation
 * §5), not MultiNEAT's library defaults. Where a saved champion population differs (training-time
 * values such as ActivationAMutationMaxPower 0.0), the code at HEAD is used and the comment says so.
 *
 * MultiNEAT fields left out because they do nothing in this batch, non-leaky CPPN setting:
 * AllowClones (both branches behave alike in Species::Reproduce), time constants and neuron biases
 * (CompiledCppn ignores them, as MultiNEAT's Activate() does), phased search, novelty search,
 * ES-HyperNEAT and LEO fields, and the uninitialised AllowLoops / NeuronTries. Delta coding is
 * NEAT's population-stagnation rule here (populationStagnationGenerations).
 *
 * Added since checkpoint version 1 (NEAT's mechanisms, not MultiNEAT's): disableInheritanceProb,
 * populationStagnationGenerations, populationStagnationSpecies, championMinSpeciesSize; then, off by
 * default (NEAT 1.2.1's code and the paper's literal text, for the benchmarks' variants):
 * initialWeightRange, newLinkWeightRange, stagnationChampionClones, speciateByChampion,
 * weightReplacementRate, stagnationSparesBest. A checkpoint or parameter record written before a key
 * existed lacks it and loads with its default (NEW_PARAM_KEYS), which is the behaviour it was written under.
 */
import { ACTIVATION_NAMES, isActivationName } from '../genome/activations.js';
import type { ActivationName } from '../genome/genome-types.js';

type Spec =
  | { kind: 'int' | 'real'; def: number; min: number; max: number }
  | { kind: 'bool'; def: boolean }
  | { kind: 'activation'; def: ActivationName }
  | { kind: 'probs'; def: Readonly<Record<ActivationName, number>> };

const BIG = 1e9;
const int = (def: number, min: number, max = BIG) => ({ kind: 'int', def, min, max }) as const;
const real = (def: number, min: number, max: number) => ({ kind: 'real', def, min, max }) as const;
const prob = (def: number) => real(def, 0, 1);
const bool = (def: boolean) => ({ kind: 'bool', def }) as const;
const act = (def: ActivationName) => ({ kind: 'activation', def }) as const;

/** The original's default CPPN activation set: SignedSigmoid, SignedGauss, SignedSine, Linear = 1. */
export const DEFAULT_ACTIVATION_PROBS: Readonly<Record<ActivationName, number>> = probsOf(
  ['signed_sigmoid', 'signed_gauss', 'signed_sine', 'linear'],
);

export const PARAM_SPECS = {
  // --- population and speciation ---
  /** Genomes per generation. Default 150. Integer >= 2. */
  populationSize: int(150, 2),
  /** Adapt compatThreshold each generation to hold the species count in [minSpecies, maxSpecies]. Default true. */
  dynamicCompatibility: bool(true),
  /** Lower end of the target species band. Default 10. */
  minSpecies: int(10, 1),
  /** Upper end of the target species band. Default 15. */
  maxSpecies: int(15, 1),
  /** Starting compatibility threshold (distance units; same species iff distance <= threshold). Default 3.0. */
  compatThreshold: real(3.0, 0, BIG),
  /** Step by which the dynamic threshold rises (too many species) or falls (too few). Default 0.3. */
  compatThresholdModifier: real(0.3, 0, BIG),
  /** Floor of the dynamic threshold. Default 0.2. */
  minCompatThreshold: real(0.2, 0, BIG),
  /** Adjust the threshold every this many generations. Default 1. */
  compatThreshChangeIntervalGenerations: int(1, 1),
  /**
   * Speciate each new genome against every species' champion of the generation just evaluated, oldest
   * species first (NEAT: Species::first() of the ranked old members, species in creation order).
   * Default false: against the species' first member of that generation, fittest species first.
   */
  speciateByChampion: bool(false),
  /** Keep innovation numbers across generations (false: the database is flushed after every generation). Default false. */
  innovationsForever: bool(false),
  /** Give every genome of the initial population one mutation, as MultiNEAT's Population constructor does. Default true. */
  mutateInitialPopulation: bool(true),
  // --- species ageing, stagnation ---
  /** Species younger than this (generations) get youngAgeFitnessBoost. Default 5. */
  youngAgeThreshold: int(5, 0),
  /** Fitness multiplier for young species. Default 1.1. Range (0, 100]: the best species must keep a positive share. */
  youngAgeFitnessBoost: real(1.1, 1e-6, 100),
  /** Generations without improvement after which a species gets no offspring (unless it is the best and stagnationSparesBest). Default 15. */
  speciesMaxStagnation: int(15, 0),
  /**
   * The best species is exempt from speciesMaxStagnation (MultiNEAT). Default true. False: it stops
   * reproducing like any other (the NEAT paper's rule has no exemption; NEAT's code cuts its fitness
   * to 1%); if every species is stagnant, all keep their shares.
   */
  stagnationSparesBest: bool(true),
  /** Minimum jump of the best-ever fitness that counts as population progress (for populationStagnationGenerations). Default 0. */
  stagnationDelta: real(0, 0, BIG),
  /**
   * Population-level stagnation (NEAT's rule, its "delta coding"; not in MultiNEAT's defaults):
   * once the best-ever fitness has not risen by stagnationDelta for this many generations, only
   * the populationStagnationSpecies best species (by this generation's best) get offspring, in equal
   * shares, their stagnation counters restart, and so does this count. 0 = off. Default 20 (NEAT
   * 1.2: dropoff_age 15 + 5).
   */
  populationStagnationGenerations: int(20, 0),
  /** How many species reproduce when the population stagnates. Default 2 (the paper's). */
  populationStagnationSpecies: int(2, 1),
  /**
   * When the population stagnates, the chosen species' offspring are all copies of their champion
   * (one unchanged, the others mutated: weights with p 0.8, else a new link), as in NEAT's code
   * (super_champ_offspring). Default false: they breed as usual.
   */
  stagnationChampionClones: bool(false),
  /** Species older than this (generations) get oldAgePenalty. Default 30. */
  oldAgeThreshold: int(30, 0),
  /**
   * Fitness multiplier for old species. Default 1.1 (the original's value: MultiNEAT multiplies,
   * so a "penalty" above 1 actually favours old species; kept for fidelity). Range (0, 100].
   */
  oldAgePenalty: real(1.1, 1e-6, 100),
  /** Every killWorstSpeciesEach generations, the worst species older than killWorstAge gets no offspring. Default false. */
  detectCompetitiveCoevolutionStagnation: bool(false),
  /** Period of the kill-worst-species rule (generations). Default 15. */
  killWorstSpeciesEach: int(15, 1),
  /** Minimum age (generations) of a species the kill-worst-species rule may kill. Default 10. */
  killWorstAge: int(10, 0),
  // --- reproduction ---
  /** Fraction of each species (best first) that may be a parent. Default 0.2. */
  survivalRate: prob(0.2),
  /** Probability that a non-elite baby comes from crossover (otherwise a mutated clone). Default 0.7. */
  crossoverRate: prob(0.7),
  /** Probability that a crossover baby is also mutated (clones always are). Default 0.25. */
  overallMutationRate: prob(0.25),
  /** Probability that the father comes from a random species. Default 0.0001. */
  interspeciesCrossoverRate: prob(0.0001),
  /** Probability that matching genes come from a random parent (else their weights are averaged). Default 0.65. */
  multipointCrossoverRate: prob(0.65),
  /**
   * Probability that a matching gene disabled in either parent is disabled in the crossover baby
   * (else it is enabled). Default 0.75 (the NEAT paper's; MultiNEAT genomes have no disabled links).
   */
  disableInheritanceProb: prob(0.75),
  /** Select parents by fitness-proportional roulette instead of tournament. Default false. */
  rouletteWheelSelection: bool(false),
  /** Extra contestants in a parent tournament among the survivors; 0 = uniform pick (truncation selection). Default 4. */
  tournamentSize: int(4, 0, 1000),
  /** Fraction of each species copied unchanged (besides its champion). MultiNEAT's "Elitism". Default 0.1. */
  eliteFraction: prob(0.1),
  /**
   * A species copies its champion (and elites) unchanged only when it has more than this many
   * members; the best species always does, so the best genome is never lost. Default 0: every
   * species (MultiNEAT). The NEAT paper: 5 ("each species with more than five networks").
   */
  championMinSpeciesSize: int(0, 0),
  // --- structural mutation (one mutation type is drawn by roulette over these weights) ---
  /** Roulette weight of add-neuron (split a link). Default 0.04. */
  mutateAddNeuronProb: prob(0.04),
  /** Allow splitting recurrent links. Default true. */
  splitRecurrent: bool(true),
  /** Allow splitting looped (self) recurrent links when splitRecurrent is false. Default true. */
  splitLoopedRecurrent: bool(true),
  /** Roulette weight of add-link. Default 0.4. */
  mutateAddLinkProb: prob(0.4),
  /** Probability that a non-recurrent new link starts at the bias. Default 0. */
  mutateAddLinkFromBiasProb: prob(0),
  /** Roulette weight of remove-link. Default 0.1. */
  mutateRemLinkProb: prob(0.1),
  /** Roulette weight of remove-simple-neuron (a hidden neuron with one in- and one out-link). Default 0.1. */
  mutateRemSimpleNeuronProb: prob(0.1),
  /** Attempts to find an unconnected neuron pair before add-link gives up. Default 32. */
  linkTries: int(32, 1, 100000),
  /** Probability that a new link is recurrent (backward in splitY). Default 0.5. */
  recurrentProb: prob(0.5),
  /** Probability that a recurrent new link is a self-loop. Default 0.25. */
  recurrentLoopProb: prob(0.25),
  // --- weights ---
  /** Roulette weight of weight mutation. Default 0.8. */
  mutateWeightsProb: prob(0.8),
  /** Probability that a weight mutation is severe (many replacements). Default 0.5. */
  mutateWeightsSevereProb: prob(0.5),
  /** Per-link probability of being touched by a non-severe weight mutation. Default 0.96. */
  weightMutationRate: prob(0.96),
  /**
   * The NEAT paper's weight mutation when > 0: every link is replaced with this probability, else
   * perturbed (the paper: 0.1, "90% ... uniformly perturbed and a 10% chance of being assigned a new
   * random value"). 0 = MultiNEAT's scheme (mutateWeightsSevereProb, weightMutationRate, the genome's
   * tail). Default 0.
   */
  weightReplacementRate: prob(0),
  /** Perturbation amplitude: w += U(-1,1) * this. Default 0.5. */
  weightMutationMaxPower: real(0.5, 0, BIG),
  /** Replacement amplitude: w = U(-1,1) * this (also new links' weights). Default 1.0. */
  weightReplacementMaxPower: real(1.0, 0, BIG),
  /** CPPN weights are clamped to [-maxWeight, maxWeight]; seed weights are uniform in it (unless initialWeightRange is set). Default 3.0. */
  maxWeight: real(3.0, 0, BIG),
  /**
   * Seed weights are uniform in +-this; 0 = +-maxWeight (MultiNEAT Randomize_LinkWeights). Default 0.
   * NEAT: 1.0 (Population::spawn replaces every weight by U(-1, 1)).
   */
  initialWeightRange: real(0, 0, BIG),
  /**
   * A new link's weight is U(-1,1) * this; 0 = weightReplacementMaxPower (MultiNEAT). Default 0.
   * NEAT: 1.0 (Genome::mutate_add_link).
   */
  newLinkWeightRange: real(0, 0, BIG),
  // --- neuron parameters ---
  /** Roulette weight of the slope (A) mutation. Default 0.1. */
  mutateActivationAProb: prob(0.1),
  /** A += U(-1,1) * this for every non-input neuron. Default 0.2 (the saved champions' runs used 0.0). */
  activationAMutationMaxPower: real(0.2, 0, BIG),
  /** Lower bound of A; new hidden neurons draw A uniform in [min, max]; seed outputs get (min+max)/2. Default 1. */
  minActivationA: real(1, -BIG, BIG),
  /** Upper bound of A. Default 6 (so seed outputs start at A = 3.5). */
  maxActivationA: real(6, -BIG, BIG),
  /** Roulette weight of the shift (B) mutation. Default 0. */
  mutateActivationBProb: prob(0),
  /** B += U(-1,1) * this. Default 0. */
  activationBMutationMaxPower: real(0, 0, BIG),
  /** Lower bound of B. Default 0. */
  minActivationB: real(0, -BIG, BIG),
  /** Upper bound of B. Default 0. */
  maxActivationB: real(0, -BIG, BIG),
  /** Roulette weight of changing one non-input neuron's activation function. Default 0.15. */
  mutateNeuronActivationTypeProb: prob(0.15),
  /** Relative weights of the activations a new or mutated neuron may get (MultiNEAT ActivationFunction_*_Prob). */
  activationProbs: { kind: 'probs', def: DEFAULT_ACTIVATION_PROBS },
  // --- compatibility distance coefficients ---
  /** Weight of the disjoint-gene count. Default 1. */
  disjointCoeff: real(1, 0, BIG),
  /** Weight of the excess-gene count. Default 1. */
  excessCoeff: real(1, 0, BIG),
  /** Weight of the mean |weight difference| of matching links. Default 1. */
  weightDiffCoeff: real(1, 0, BIG),
  /** Weight of the mean |A difference| of matching neurons. Default 0. */
  activationADiffCoeff: real(0, 0, BIG),
  /** Weight of the mean |B difference| of matching neurons. Default 0. */
  activationBDiffCoeff: real(0, 0, BIG),
  /** Weight of the fraction of matching neurons whose activation differs. Default 1. */
  activationFunctionDiffCoeff: real(1, 0, BIG),
  // --- seed CPPN: MultiNEAT Genome(0, cppnInputs, 0, cppnOutputs, false, output, hidden, 0) ---
  /** CPPN inputs including the bias (last): x1,y1,z1,x2,y2,z2,bias. Default 7. */
  cppnInputs: int(7, 2, 1000),
  /** CPPN outputs: [0] link expression, [1] weight. Default 2. */
  cppnOutputs: int(2, 1, 1000),
  /** Seed output activation. Default signed_sine. */
  seedOutputActivation: act('signed_sine'),
  /** Seed hidden activation (unused by seed type 0, which has no hidden neurons; kept for fidelity). Default signed_gauss. */
  seedHiddenActivation: act('signed_gauss'),
} satisfies Record<string, Spec>;

type SpecValue<S> = S extends { kind: 'bool' } ? boolean
  : S extends { kind: 'activation' } ? ActivationName
  : S extends { kind: 'probs' } ? Record<ActivationName, number>
  : number;

/** Every NEAT hyper-parameter; see PARAM_SPECS for each field's meaning, default and range. */
export type NeatParams = { [K in keyof typeof PARAM_SPECS]: SpecValue<(typeof PARAM_SPECS)[K]> };

const SPEC_ENTRIES = Object.entries(PARAM_SPECS) as [keyof NeatParams, Spec][];

export const DEFAULT_NEAT_PARAMS: Readonly<NeatParams> = freeze(
  Object.fromEntries(SPEC_ENTRIES.map(([k, s]) => [k, s.kind === 'probs' ? { ...s.def } : s.def])) as NeatParams,
);

/** Parameters added after checkpoint version 1, in the order they were added. */
export const NEW_PARAM_KEYS = [
  'disableInheritanceProb', 'populationStagnationGenerations', 'populationStagnationSpecies', 'championMinSpeciesSize',
  'initialWeightRange', 'newLinkWeightRange', 'stagnationChampionClones', 'speciateByChampion', 'weightReplacementRate', 'stagnationSparesBest',
] as const satisfies readonly (keyof NeatParams)[];
export type NewParamKey = (typeof NEW_PARAM_KEYS)[number];

const isNewKey = (k: string): boolean => (NEW_PARAM_KEYS as readonly string[]).includes(k);

/**
 * Parameters saved before NEW_PARAM_KEYS existed, completed with their defaults (a copy; other keys
 * untouched, so validation still reports anything else that is wrong).
 */
export function withNewParamDefaults(obj: unknown): unknown {
  if (typeof obj !== 'object' || obj === null || Array.isArray(obj)) return obj;
  const o = { ...(obj as Record<string, unknown>) };
  for (const k of NEW_PARAM_KEYS) if (o[k] === undefined) o[k] = DEFAULT_NEAT_PARAMS[k];
  return o;
}

/**
 * `p` without NEW_PARAM_KEYS: the parameter record as written before they existed. The imported
 * MultiNEAT champions record their experiment's preset this way: the original runs had none of
 * these NEAT mechanisms, and the shipped files stay byte-identical.
 */
export function withoutNewParams(p: Readonly<NeatParams>): Omit<NeatParams, NewParamKey> {
  return Object.fromEntries(Object.entries(p).filter(([k]) => !isNewKey(k))) as Omit<NeatParams, NewParamKey>;
}

/** Walking08: the defaults with 8 CPPN activations enabled. */
export const WALKING_PRESET: Readonly<NeatParams> = freeze({
  ...DEFAULT_NEAT_PARAMS,
  activationProbs: probsOf(['signed_sigmoid', 'tanh', 'tanh_cubic', 'signed_step', 'signed_gauss', 'abs', 'signed_sine', 'linear']),
});

/** Standing0304 (same as Standing0102): default activations, these overrides. */
export const STANDING_PRESET: Readonly<NeatParams> = freeze({
  ...DEFAULT_NEAT_PARAMS,
  activationProbs: { ...DEFAULT_ACTIVATION_PROBS },
  survivalRate: 0.25,
  multipointCrossoverRate: 0.75,
  eliteFraction: 0.2,
  mutateAddNeuronProb: 0.03,
  mutateAddLinkProb: 0.2,
  maxWeight: 4.0,
  activationFunctionDiffCoeff: 0.0,
  compatThreshold: 2.0,
});

/** Defaults (or `base`) with `overrides`, validated; throws listing every error. */
export function makeNeatParams(overrides: Partial<NeatParams> = {}, base: Readonly<NeatParams> = DEFAULT_NEAT_PARAMS): NeatParams {
  const merged = { ...base, ...overrides, activationProbs: { ...(overrides.activationProbs ?? base.activationProbs) } };
  const v = validateNeatParams(merged);
  if (!v.ok) throw new RangeError(`invalid NEAT parameters:\n  ${v.errors.join('\n  ')}`);
  return merged;
}

/**
 * Checks a candidate NeatParams; lists ALL problems (unknown/missing keys, types, ranges, cross-field
 * rules). A key of NEW_PARAM_KEYS may be missing: parameters saved before it existed (a training
 * checkpoint's config, a stored browser run) stay valid, and Population fills in its default
 * (withNewParamDefaults) when it is created or loaded.
 */
export function validateNeatParams(obj: unknown): { ok: boolean; errors: string[] } {
  const errors: string[] = [];
  if (typeof obj !== 'object' || obj === null || Array.isArray(obj)) return { ok: false, errors: ['parameters must be an object'] };
  const o = obj as Record<string, unknown>;
  for (const k of Object.keys(o)) if (!(k in PARAM_SPECS)) errors.push(`${k}: unknown parameter`);
  for (const [k, s] of SPEC_ENTRIES) {
    const v = o[k];
    if (v === undefined) { if (!isNewKey(k)) errors.push(`${k}: missing`); continue; }
    if (s.kind === 'bool') { if (typeof v !== 'boolean') errors.push(`${k}: expected boolean, got ${typeof v}`); }
    else if (s.kind === 'activation') { if (!isActivationName(v)) errors.push(`${k}: unknown activation ${JSON.stringify(v)}`); }
    else if (s.kind === 'probs') errors.push(...checkProbs(k, v));
    else if (typeof v !== 'number' || !Number.isFinite(v)) errors.push(`${k}: expected a finite number, got ${JSON.stringify(v)}`);
    else if (s.kind === 'int' && !Number.isInteger(v)) errors.push(`${k}: expected an integer, got ${v}`);
    else if (v < s.min || v > s.max) errors.push(`${k}: ${v} out of range [${s.min}, ${s.max}]`);
  }
  const num = (k: string): number | undefined => (typeof o[k] === 'number' ? (o[k] as number) : undefined);
  const order = (lo: string, hi: string): void => {
    const a = num(lo); const b = num(hi);
    if (a !== undefined && b !== undefined && a > b) errors.push(`${lo} (${a}) must be <= ${hi} (${b})`);
  };
  order('minSpecies', 'maxSpecies');
  order('minActivationA', 'maxActivationA');
  order('minActivationB', 'maxActivationB');
  order('minSpecies', 'populationSize');
  return { ok: errors.length === 0, errors };
}

function checkProbs(key: string, v: unknown): string[] {
  if (typeof v !== 'object' || v === null || Array.isArray(v)) return [`${key}: expected an object of activation weights`];
  const errs: string[] = [];
  const rec = v as Record<string, unknown>;
  for (const name of Object.keys(rec)) if (!isActivationName(name)) errs.push(`${key}.${name}: unknown activation`);
  let total = 0;
  for (const name of ACTIVATION_NAMES) {
    const p = rec[name];
    if (typeof p !== 'number' || !Number.isFinite(p) || p < 0) errs.push(`${key}.${name}: expected a number >= 0, got ${JSON.stringify(p)}`);
    else total += p;
  }
  if (errs.length === 0 && total <= 0) errs.push(`${key}: at least one activation needs a weight > 0`);
  return errs;
}

function probsOf(enabled: readonly ActivationName[]): Record<ActivationName, number> {
  return Object.fromEntries(ACTIVATION_NAMES.map((n) => [n, enabled.includes(n) ? 1 : 0])) as Record<ActivationName, number>;
}

function freeze<T extends NeatParams>(p: T): Readonly<T> {
  Object.freeze(p.activationProbs);
  return Object.freeze(p);
}

import { describe, expect, it } from 'vitest';
import {
  DEFAULT_NEAT_PARAMS, PARAM_SPECS, STANDING_PRESET, WALKING_PRESET, makeNeatParams, validateNeatParams,
} from '../../../src/evolve/neat/index.js';

const enabled = (probs: Record<string, number>): string[] => Object.keys(probs).filter((k) => probs[k] > 0).sort();

describe('NEAT params', () => {
  it('defaults are the original getDefaultParameters() (original-implementation §5)', () => {
    expect(DEFAULT_NEAT_PARAMS).toMatchObject({
      populationSize: 150, dynamicCompatibility: true, minSpecies: 10, maxSpecies: 15, innovationsForever: false,
      youngAgeThreshold: 5, youngAgeFitnessBoost: 1.1, speciesMaxStagnation: 15, stagnationDelta: 0,
      oldAgeThreshold: 30, oldAgePenalty: 1.1, detectCompetitiveCoevolutionStagnation: false,
      killWorstSpeciesEach: 15, killWorstAge: 10, survivalRate: 0.2, crossoverRate: 0.7, overallMutationRate: 0.25,
      interspeciesCrossoverRate: 0.0001, multipointCrossoverRate: 0.65, rouletteWheelSelection: false, tournamentSize: 4,
      eliteFraction: 0.1, mutateAddNeuronProb: 0.04, splitRecurrent: true, splitLoopedRecurrent: true,
      mutateAddLinkProb: 0.4, mutateAddLinkFromBiasProb: 0, mutateRemLinkProb: 0.1, mutateRemSimpleNeuronProb: 0.1,
      linkTries: 32, recurrentProb: 0.5, recurrentLoopProb: 0.25, mutateWeightsProb: 0.8, mutateWeightsSevereProb: 0.5,
      weightMutationRate: 0.96, weightMutationMaxPower: 0.5, weightReplacementMaxPower: 1.0, maxWeight: 3.0,
      mutateActivationAProb: 0.1, mutateActivationBProb: 0, activationAMutationMaxPower: 0.2, activationBMutationMaxPower: 0,
      minActivationA: 1, maxActivationA: 6, minActivationB: 0, maxActivationB: 0, mutateNeuronActivationTypeProb: 0.15,
      disjointCoeff: 1, excessCoeff: 1, weightDiffCoeff: 1, activationADiffCoeff: 0, activationBDiffCoeff: 0,
      activationFunctionDiffCoeff: 1, compatThreshold: 3.0, minCompatThreshold: 0.2, compatThresholdModifier: 0.3,
      compatThreshChangeIntervalGenerations: 1, cppnInputs: 7, cppnOutputs: 2,
      seedOutputActivation: 'signed_sine', seedHiddenActivation: 'signed_gauss',
    });
    expect(enabled(DEFAULT_NEAT_PARAMS.activationProbs)).toEqual(['linear', 'signed_gauss', 'signed_sigmoid', 'signed_sine']);
  });

  it('WALKING_PRESET = defaults + the Walking08 activation set', () => {
    expect({ ...WALKING_PRESET, activationProbs: null }).toEqual({ ...DEFAULT_NEAT_PARAMS, activationProbs: null });
    expect(enabled(WALKING_PRESET.activationProbs)).toEqual(
      ['abs', 'linear', 'signed_gauss', 'signed_sigmoid', 'signed_sine', 'signed_step', 'tanh', 'tanh_cubic']);
  });

  it('STANDING_PRESET = defaults + the Standing0304 overrides', () => {
    const overrides = {
      survivalRate: 0.25, multipointCrossoverRate: 0.75, eliteFraction: 0.2, mutateAddNeuronProb: 0.03,
      mutateAddLinkProb: 0.2, maxWeight: 4.0, activationFunctionDiffCoeff: 0.0, compatThreshold: 2.0,
    };
    expect(STANDING_PRESET).toEqual({ ...DEFAULT_NEAT_PARAMS, ...overrides });
  });

  it('presets validate and are frozen', () => {
    for (const p of [DEFAULT_NEAT_PARAMS, WALKING_PRESET, STANDING_PRESET]) {
      expect(validateNeatParams(p)).toEqual({ ok: true, errors: [] });
      expect(Object.isFrozen(p) && Object.isFrozen(p.activationProbs)).toBe(true);
    }
    expect(Object.keys(PARAM_SPECS).sort()).toEqual(Object.keys(DEFAULT_NEAT_PARAMS).sort());
  });

  it('validateNeatParams lists every error at once', () => {
    const bad = {
      ...DEFAULT_NEAT_PARAMS, populationSize: 1.5, survivalRate: 2, dynamicCompatibility: 'yes', seedOutputActivation: 'sinc',
      minSpecies: 20, maxSpecies: 15, activationProbs: { ...DEFAULT_NEAT_PARAMS.activationProbs, tanh: -1, bogus: 1 },
      typoParam: 3, maxWeight: Number.NaN,
    } as unknown;
    const { ok, errors } = validateNeatParams(bad);
    expect(ok).toBe(false);
    const expected = ['typoParam: unknown', 'populationSize: expected an integer', 'survivalRate: 2 out of range',
      'dynamicCompatibility: expected boolean', 'seedOutputActivation: unknown activation', 'minSpecies (20) must be <= maxSpecies',
      'activationProbs.bogus: unknown', 'activationProbs.tanh: expected a number >= 0', 'maxWeight: expected a finite number'];
    for (const e of expected) expect(errors.some((x) => x.startsWith(e)), `${e} in ${errors.join(' | ')}`).toBe(true);
    const { cppnInputs: _drop, ...missing } = DEFAULT_NEAT_PARAMS;
    expect(validateNeatParams(missing).errors).toEqual(['cppnInputs: missing']);
    expect(validateNeatParams(null).ok).toBe(false);
    expect(validateNeatParams({ ...DEFAULT_NEAT_PARAMS, activationProbs: { ...DEFAULT_NEAT_PARAMS.activationProbs, signed_sigmoid: 0, signed_gauss: 0, signed_sine: 0, linear: 0 } }).errors)
      .toEqual(['activationProbs: at least one activation needs a weight > 0']);
  });

  it('makeNeatParams merges and throws on bad overrides', () => {
    expect(makeNeatParams({ populationSize: 50 }).populationSize).toBe(50);
    expect(() => makeNeatParams({ populationSize: -3, crossoverRate: 7 })).toThrow(/populationSize[\s\S]*crossoverRate/);
  });
});

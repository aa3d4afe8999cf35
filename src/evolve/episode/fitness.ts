/**
 * Fitness is a small value: a primary score (maximised, finite, >= 0) plus
 * named terms for display only. Construction refuses NaN and negatives, so a
 * bad score never reaches selection.
 */
export interface Fitness {
  readonly value: number;
  readonly terms: Readonly<Record<string, number>>;
}

export class FitnessError extends Error {
  override name = 'FitnessError';
}

export function makeFitness(value: number, terms: Record<string, number>): Fitness {
  if (!Number.isFinite(value) || value < 0) throw new FitnessError(`fitness must be finite and >= 0, got ${value}`);
  for (const [k, v] of Object.entries(terms)) {
    if (!Number.isFinite(v)) throw new FitnessError(`fitness term ${k} is not finite (${v})`);
  }
  return Object.freeze({ value, terms: Object.freeze({ ...terms }) });
}

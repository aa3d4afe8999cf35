/**
 * Robust scoring: each genome is scored over K draws (conditions), not one lucky trajectory.
 * A draw is one episode with its own derived seed, so it differs in what the seed decides: the
 * start's noise (sim.restNoise), the disturbances (EpisodeOptions.kicks) and, with a lead-in,
 * the handover time and so the gait's phase. Results are identical for any worker count: every
 * request carries its seed, and the racing decisions depend only on the results.
 *
 * Aggregate. 'lowerHalfMean' (the default) is the mean of the worse half of the draws (of
 * ceil(n / 2) of them): a controller is as good as its bad sessions, and one lucky draw cannot
 * carry it; 'mean' is the plain mean.
 *
 * Racing (successive halving). Draws are run in rungs of 1, 2, 4, ... up to K per genome; after
 * each rung but the last, only the best `keep` fraction (by aggregate so far) go on. A genome
 * stopped at a rung scores min(its aggregate, the lowest final score of those that went on), so
 * nothing stopped early outranks a genome that went further, and the champion is the best by its
 * full K-draw aggregate. With K = 4 and keep 1/2 a generation costs 2 N episodes, not 4 N.
 *
 * Falls. A walk's fitness stops counting at a fall, so a gait that falls at 9 s of 10 scores
 * nearly what it would upright, and selection keeps fast fallers (measured, session 16: seed 3 of
 * the walker_soft recipe crowned champions at a worse-half mean of 7.9 over 4 draws that fell from
 * all 8 of the walker check's starts, late in the episode). With `fallFactor` F a draw in which
 * the candidate fell counts F x its fitness: the ranking among fallers is kept (selection is not
 * blind while every genome falls), and an upright genome beats a faller that went 1/F as far.
 */
export type Aggregate = 'mean' | 'lowerHalfMean';
export const AGGREGATES: readonly Aggregate[] = ['mean', 'lowerHalfMean'];

export interface RobustScoring {
  /** Draws per genome that reaches the last rung (K). */
  draws: number;
  aggregate: Aggregate;
  /** Successive halving of the draws (see the header). */
  racing: boolean;
  /** Fraction of genomes that go on after a rung. @default 0.5 */
  keep: number;
  /** A draw whose candidate fell counts this times its fitness, in (0, 1] (see the header). Absent: 1, as before. */
  fallFactor?: number;
}

export function robustProblems(r: RobustScoring): string[] {
  const p: string[] = [];
  if (!(Number.isInteger(r.draws) && r.draws >= 1 && r.draws <= 64)) p.push(`robust.draws must be a whole number in [1, 64] (got ${r.draws})`);
  if (!AGGREGATES.includes(r.aggregate)) p.push(`robust.aggregate must be one of ${AGGREGATES.join(', ')} (got ${String(r.aggregate)})`);
  if (typeof r.racing !== 'boolean') p.push('robust.racing must be true or false');
  if (!(r.keep > 0 && r.keep <= 1)) p.push(`robust.keep must be in (0, 1] (got ${r.keep})`);
  if (r.fallFactor !== undefined && !(r.fallFactor > 0 && r.fallFactor <= 1)) p.push(`robust.fallFactor must be in (0, 1] (got ${r.fallFactor})`);
  return p;
}

/** A result's fitness as selection sees it: 0 if not finite or negative (a failed evaluation). */
export function usableFitness(fitness: number): number {
  return Number.isFinite(fitness) && fitness >= 0 ? fitness : 0;
}

/** What a draw counts for in the race: its usable fitness, times fallFactor if it fell. */
export function drawScore(fitness: number, fell: boolean, cfg: RobustScoring): number {
  const f = usableFitness(fitness);
  return fell && cfg.fallFactor !== undefined ? f * cfg.fallFactor : f;
}

export function aggregate(values: readonly number[], rule: Aggregate): number {
  if (values.length === 0) return 0;
  if (rule === 'mean') return values.reduce((a, b) => a + b, 0) / values.length;
  const sorted = [...values].sort((a, b) => a - b);
  const n = Math.ceil(sorted.length / 2);
  let s = 0;
  for (let i = 0; i < n; i++) s += sorted[i];
  return s / n;
}

/** Draw counts per rung: 1, 2, 4, ... K (K itself last); without racing, just [K]. */
export function rungs(draws: number, racing: boolean): number[] {
  if (!racing) return [draws];
  const out: number[] = [];
  for (let d = 1; d < draws; d *= 2) out.push(d);
  out.push(draws);
  return out;
}

/** Episodes racing runs for `count` genomes (exact: the cuts keep a fixed number). */
export function raceEpisodes(count: number, cfg: RobustScoring): number {
  const plan = rungs(cfg.draws, cfg.racing);
  let alive = count;
  let total = 0;
  let had = 0;
  for (let r = 0; r < plan.length; r++) {
    total += alive * (plan[r] - had);
    had = plan[r];
    alive = Math.max(1, Math.ceil(alive * cfg.keep));
  }
  return total;
}

/** The outcome of racing one generation: per genome its score and the draws it got. */
export interface RaceOutcome {
  scores: number[];
  /** Per genome, the fitness of each draw it got, in draw order. */
  fitness: number[][];
}

/**
 * Races `count` genomes. `run(pairs)` evaluates (genome, draw) pairs and returns their fitness in
 * the same order; it is called once per rung with every pair of that rung, so an evaluator can run
 * them all in parallel. Ties at a cut go to the lower genome index (deterministic).
 */
export async function race(count: number, cfg: RobustScoring, run: (pairs: [number, number][]) => Promise<number[]>): Promise<RaceOutcome> {
  const fitness: number[][] = Array.from({ length: count }, () => []);
  const scores = new Array<number>(count).fill(0);
  let alive = Array.from({ length: count }, (_, i) => i);
  // Genomes stopped at each rung, to cap once the later rungs are known.
  const stoppedAt: number[][] = [];
  const plan = rungs(cfg.draws, cfg.racing);
  for (let r = 0; r < plan.length; r++) {
    const pairs: [number, number][] = [];
    for (const i of alive) for (let k = fitness[i].length; k < plan[r]; k++) pairs.push([i, k]);
    const got = await run(pairs);
    if (got.length !== pairs.length) throw new Error(`race: expected ${pairs.length} results, got ${got.length}`);
    pairs.forEach(([i], n) => fitness[i].push(got[n]));
    for (const i of alive) scores[i] = aggregate(fitness[i], cfg.aggregate);
    if (r === plan.length - 1) break;
    const ranked = [...alive].sort((a, b) => scores[b] - scores[a] || a - b);
    const n = Math.max(1, Math.ceil(ranked.length * cfg.keep));
    alive = ranked.slice(0, n).sort((a, b) => a - b);
    stoppedAt.push(ranked.slice(n));
  }
  // Cap from the last cut back to the first, so every cap is itself final.
  let floor = Math.min(...alive.map((i) => scores[i]));
  for (let r = stoppedAt.length - 1; r >= 0; r--) {
    for (const i of stoppedAt[r]) scores[i] = Math.min(scores[i], floor);
    if (stoppedAt[r].length) floor = Math.min(floor, ...stoppedAt[r].map((i) => scores[i]));
  }
  return { scores, fitness };
}

/** Index of the draw with the median fitness (the lower median), the one a genome file records. */
export function medianDraw(values: readonly number[]): number {
  const order = values.map((v, i) => [v, i] as const).sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  return order[Math.floor((order.length - 1) / 2)][1];
}

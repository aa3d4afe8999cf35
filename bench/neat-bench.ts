/**
 * `arachne bench --neat [--json] [--task xor|pole|both] [--xor-runs 100] [--pole-runs 120]
 *   [--generations 100] [--variant default|code|text]`: NEAT on its own benchmarks
 * (src/evolve/neat/benchmarks.ts), XOR over seeds 1..100 and double-pole balancing with velocities
 * over seeds 1..120, population 150 and the paper's parameters, next to the paper's figures.
 * --variant code adds NEAT 1.2.1's code details (NEAT_CODE_OVERRIDES), --variant text reads the
 * paper's text literally (NEAT_TEXT_OVERRIDES). Deterministic: the same build prints the same
 * figures (only the seconds vary). With --json, one line at the end: {xor: summary, pole: summary}.
 *
 * Evaluations skip repeats (genomes that are the same network as one already scored: their score is
 * reused); "genomes bred" counts them too, as the paper's count did. A run that fails within
 * --generations counts the evaluations it spent; the mean, median and worst are over all runs.
 */
import { parseArgs } from 'node:util';
import {
  BENCH_TASKS, BENCH_VARIANTS, type BenchSummary, type BenchTask, type BenchVariant, NEAT_121_FIGURES, PAPER_FIGURES, type RunResult, benchParams, runBenchmark, summarize,
} from '../src/evolve/neat/benchmarks.js';

const LABEL: Record<BenchTask, string> = { xor: 'XOR', pole: 'double pole, velocities' };

export async function run(argv: string[]): Promise<number> {
  const { values } = parseArgs({
    args: argv,
    options: {
      json: { type: 'boolean', default: false },
      task: { type: 'string', default: 'both' },
      'xor-runs': { type: 'string', default: '100' },
      'pole-runs': { type: 'string', default: '120' },
      generations: { type: 'string', default: '100' },
      variant: { type: 'string', default: 'default' },
    },
  });
  const int = (name: string, s: string, lo: number, hi: number): number => {
    const n = Number(s);
    if (!Number.isInteger(n) || n < lo || n > hi) throw new Error(`--${name} must be an integer in [${lo}, ${hi}] (got ${s})`);
    return n;
  };
  const task = values.task;
  if (task !== 'xor' && task !== 'pole' && task !== 'both') throw new Error(`--task must be xor, pole or both (got ${task})`);
  const runs: Record<BenchTask, number> = { xor: int('xor-runs', values['xor-runs']!, 1, 10000), pole: int('pole-runs', values['pole-runs']!, 1, 10000) };
  const generations = int('generations', values.generations!, 1, 100000);
  const variant = values.variant as BenchVariant;
  if (!Object.hasOwn(BENCH_VARIANTS, variant)) throw new Error(`--variant must be ${Object.keys(BENCH_VARIANTS).join(', ')} (got ${variant})`);
  const tasks: BenchTask[] = task === 'both' ? ['xor', 'pole'] : [task];
  const out: Record<string, unknown> = { generations, variant };
  const lines: string[] = [];
  for (const t of tasks) {
    const t0 = performance.now(); // benchmarks may read the clock; src/evolve may not
    const results: RunResult[] = [];
    const params = benchParams(t, variant);
    for (let seed = 1; seed <= runs[t]; seed++) {
      results.push(runBenchmark(BENCH_TASKS[t].evaluate, params, seed, generations));
      if (seed % 10 === 0) process.stderr.write(`${t}: ${seed}/${runs[t]} runs\r`);
    }
    const seconds = (performance.now() - t0) / 1000;
    const s = summarize(results);
    out[t] = { ...round(s), seconds: Math.round(seconds * 10) / 10, paper: PAPER_FIGURES[t], neat_1_2_1: NEAT_121_FIGURES[t],
      failed_seeds: results.filter((r) => !r.solved).map((r) => r.seed) };
    lines.push(...table(t, s, seconds, variant));
  }
  process.stderr.write('\n');
  process.stdout.write(lines.join('\n') + '\n');
  if (values.json) process.stdout.write(JSON.stringify(out) + '\n');
  return 0;
}

function table(t: BenchTask, s: BenchSummary, seconds: number, variant: BenchVariant): string[] {
  const p = PAPER_FIGURES[t];
  const n = NEAT_121_FIGURES[t];
  const f = (v: number | null, d = 0): string => (v === null ? '-' : v.toLocaleString('en-US', { maximumFractionDigits: d, minimumFractionDigits: d }));
  const rows = [
    ['', 'Arachne', 'paper', 'NEAT 1.2.1'],
    ['evaluations, mean', f(s.evaluations.mean), f(p.evaluations), f(n.evaluations)],
    ['evaluations, median', f(s.evaluations.median), '-', f(n.median)],
    ['evaluations, worst', f(s.evaluations.worst), f(p.worst), f(n.worst)],
    ['failures', `${s.failures} of ${s.runs}`, `${p.failures} of ${p.runs}`, `${n.failures} of ${n.runs}`],
    ['hidden nodes (solutions)', f(s.hiddenMean, 2), f(p.hidden, 2), f(n.hidden, 2)],
    ['enabled links (solutions)', f(s.enabledLinksMean, 2), t === 'xor' ? '7.48' : '-', t === 'xor' ? '10.82' : '-'],
    ['evaluations, mean of solved runs', f(s.solvedEvaluationsMean), '-', '-'],
    ['genomes bred, mean (repeats included)', f(s.genomesMean), '-', '-'],
    ['generations, mean', f(s.generationsMean, 1), '-', '-'],
  ];
  const w0 = Math.max(...rows.map((r) => r[0].length));
  const w1 = Math.max(...rows.map((r) => r[1].length));
  const label = variant === 'default' ? '' : `, variant ${variant}`;
  return [`${LABEL[t]} (${s.runs} runs${label}, ${seconds.toFixed(1)} s)`,
    ...rows.map((r) => `  ${r[0].padEnd(w0)}  ${r[1].padStart(w1)}  ${r[2].padStart(8)}  ${r[3].padStart(10)}`),
    '  (NEAT 1.2.1: the authors\' C++ code with the paper\'s parameter file, measured; see NEAT_121_FIGURES)', ''];
}

function round(s: BenchSummary): BenchSummary {
  const r = (v: number | null): number | null => (v === null ? null : Math.round(v * 100) / 100);
  return {
    ...s, evaluations: { mean: r(s.evaluations.mean)!, median: s.evaluations.median, worst: s.evaluations.worst },
    solvedEvaluationsMean: r(s.solvedEvaluationsMean), genomesMean: r(s.genomesMean)!, generationsMean: r(s.generationsMean)!,
    hiddenMean: r(s.hiddenMean), enabledLinksMean: r(s.enabledLinksMean),
  };
}

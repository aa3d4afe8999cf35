/**
 * `arachne bench`'s output from its measurements (bench-physics.ts): the figures as one JSON
 * object (--json) and the tables with the targets, both rounded as they have always been.
 */
import { availableParallelism, cpus } from 'node:os';
import { WASM_BUILD_ID } from '../sim/ammo.js';
import { round1, round3, type EngineSeries, type ParallelScaling } from './bench-physics.js';

export interface BenchMeasured {
  ticks: number;
  rounds: number;
  maxWorkers: number;
  engines: EngineSeries;
  nativeSkipped: string | null;
  parallel: ParallelScaling;
  /** The 1-minute load average before the engines were loaded and after the parallel rounds. */
  load: [number, number];
}

/** The figures, as --json prints them. */
export function benchReport(m: BenchMeasured) {
  const { ours: oursS, native: natS, stock: stkS } = m.engines;
  const { total: parallel, perCpu: parallelCpu, cores: parallelCores } = m.parallel;
  const ratioNative = natS ? oursS.best / natS.best : null;
  const ratioStock = stkS ? oursS.best / stkS.best : null;
  const ratioNativeCpu = natS ? oursS.cpuBest / natS.cpuBest : null;
  const ratioStockCpu = stkS ? oursS.cpuBest / stkS.cpuBest : null;
  return {
    ticks: m.ticks,
    rounds: m.rounds,
    ticks_per_s: round1(oursS.best),
    ticks_per_s_median: round1(oursS.median),
    native_ticks_per_s: natS ? round1(natS.best) : null,
    /** Why there is no native row (null: there is). */
    native_skipped: m.nativeSkipped,
    native_ticks_per_s_median: natS ? round1(natS.median) : null,
    stock_ammo_ticks_per_s: stkS ? round1(stkS.best) : null,
    stock_ammo_ticks_per_s_median: stkS ? round1(stkS.median) : null,
    ratio_vs_native: ratioNative === null ? null : round3(ratioNative),
    ratio_vs_stock_ammo: ratioStock === null ? null : round3(ratioStock),
    stock_ammo_vs_native: natS && stkS ? round3(stkS.best / natS.best) : null,
    cpu_ticks_per_s: round1(oursS.cpuBest),
    native_cpu_ticks_per_s: natS ? round1(natS.cpuBest) : null,
    stock_ammo_cpu_ticks_per_s: stkS ? round1(stkS.cpuBest) : null,
    ratio_vs_native_cpu: ratioNativeCpu === null ? null : round3(ratioNativeCpu),
    ratio_vs_stock_ammo_cpu: ratioStockCpu === null ? null : round3(ratioStockCpu),
    parallel,
    /** Per worker, ticks per CPU-second of its own thread (flat = no contention inside the process). */
    parallel_cpu_ticks_per_s: parallelCpu,
    /** CPU time the workers got during the run / wall time: the cores actually obtained from the machine. */
    parallel_cores_obtained: parallelCores,
    parallel_speedup: Object.fromEntries(Object.keys(parallel).map((w) => [w, round3(speedup(parallel, Number(w)) ?? 0)])),
    sternum_height: { ours: round4(oursS.height), native: natS ? round4(natS.height) : null, stock_ammo: stkS ? round4(stkS.height) : null },
    fell: { ours: oursS.fell, native: natS?.fell ?? null, stock_ammo: stkS?.fell ?? null },
    cores: availableParallelism(),
    cpu: cpus()[0]?.model ?? 'unknown',
    load_avg_1min: [round3(m.load[0]), round3(m.load[1])],
    wasm_build: WASM_BUILD_ID,
    node: process.version,
  };
}

/** The engines' table, the workers' table and the lines with the targets. */
export function benchTables(m: BenchMeasured, cpu: string): string {
  const { ours: oursS, native: natS, stock: stkS } = m.engines;
  const { total: parallel, perCpu: parallelCpu, cores: parallelCores } = m.parallel;
  const fmt = (v: number | null | undefined): string => (v === null || v === undefined ? '-' : v.toFixed(0));
  const rows: string[][] = [
    ['engine', 'best ticks/s', 'median', 'x native', 'per CPU-s', 'x native', 'sternum y', 'fell'],
    ['ours (wasm, 1 thread)', fmt(oursS.best), fmt(oursS.median), ratio(oursS.best, natS?.best), fmt(oursS.cpuBest), ratio(oursS.cpuBest, natS?.cpuBest), oursS.height.toFixed(4), String(oursS.fell)],
  ];
  if (natS) rows.push(['native Bullet 3.24 (g++ -O3)', fmt(natS.best), fmt(natS.median), '1.000', fmt(natS.cpuBest), '1.000', natS.height.toFixed(4), String(natS.fell)]);
  if (stkS) rows.push(['stock ammo.js (ammojs-typed)', fmt(stkS.best), fmt(stkS.median), ratio(stkS.best, natS?.best), fmt(stkS.cpuBest), ratio(stkS.cpuBest, natS?.cpuBest), stkS.height.toFixed(4), String(stkS.fell)]);
  return [formatTable(rows), '',
    formatTable([['workers', 'total ticks/s', 'speedup', 'per worker', 'cores obtained', 'per CPU-s per worker'],
      ...Object.entries(parallel).map(([w, v]) => [w, v.toFixed(0), (speedup(parallel, Number(w)) ?? 0).toFixed(2), (v / Number(w)).toFixed(0),
        parallelCores[w] === null ? '-' : parallelCores[w]!.toFixed(2), parallelCpu[w] === null ? '-' : parallelCpu[w]!.toFixed(0)])]),
    '',
    `ours vs native: ${ratio(oursS.best, natS?.best)} wall, ${ratio(oursS.cpuBest, natS?.cpuBest)} per CPU-second (target >= 0.8); ` +
      `ours vs stock ammo: ${ratio(oursS.best, stkS?.best)} wall, ${ratio(oursS.cpuBest, stkS?.cpuBest)} per CPU-second; ` +
      `${m.maxWorkers} workers: ${(speedup(parallel, m.maxWorkers) ?? 0).toFixed(2)} x (target >= 1.8 on 2 cores)`,
    `${m.ticks} timed ticks per round, ${m.rounds} rounds interleaved; ${availableParallelism()} cores (${cpu}); 1-min load ${m.load[0].toFixed(2)} -> ${m.load[1].toFixed(2)}`,
  ].join('\n');
}

/** W workers' total over one worker's (null: either is missing or 0). */
function speedup(parallel: Record<string, number>, w: number): number | null {
  return parallel[String(w)] && parallel['1'] ? parallel[String(w)] / parallel['1'] : null;
}

function ratio(a: number, b: number | undefined): string {
  return b ? (a / b).toFixed(3) : '-';
}

/** Columns padded to their widest cell (the first left-aligned, the rest right), a rule under the header. */
export function formatTable(rows: string[][]): string {
  const widths = rows[0].map((_, c) => Math.max(...rows.map((r) => r[c].length)));
  return rows.map((r, i) => {
    const line = r.map((cell, c) => (c === 0 ? cell.padEnd(widths[c]) : cell.padStart(widths[c]))).join('  ');
    return i === 0 ? `${line}\n${widths.map((w) => '-'.repeat(w)).join('  ')}` : line;
  }).join('\n');
}

const round4 = (v: number): number => Math.round(v * 1e4) / 1e4;

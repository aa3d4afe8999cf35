/**
 * HyperNEAT decode and controller-tick benchmark: `npx tsx bench/evolve-bench.ts [--json]`.
 *
 * Measures, for the original champions (MultiNEAT files in the reference folder):
 * - decode: 18,816 CPPN queries (Flush + 8 passes each) into the substrate network, per genome;
 * - tick: one control tick of the decoded walker (Flush, 56 inputs, 8 passes, 56 outputs);
 * and, in the same run, PyPI MultiNEAT (bench/multineat_bench.py) building and running the same
 * substrate from the same CPPN, with the ratios. PyPI multineat 0.12 is a later MultiNEAT (it
 * runs as many passes per query as the CPPN is deep, 9 for the walker), so its numbers are for
 * timing only. Without python3 + multineat the comparison is skipped and the output says so.
 *
 * Performance floor (not asserted here; the tests assert correctness): a tick must stay far
 * below MultiNEAT's, since it runs 60 times per simulated second for every genome.
 */
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { CompiledCppn } from '../src/evolve/cppn.js';
import { decode, type DecodeStats } from '../src/evolve/decoder.js';
import { parseMultiNeatGenome, parseMultiNeatSubstrate } from '../src/evolve/multineat.js';

const CHAMPIONS = '/work/shared/reference/champions/';
const json = process.argv.includes('--json');

function now(): number {
  return Number(process.hrtime.bigint()) / 1e6; // ms; benchmarks may read the clock, src/ may not
}

function median(xs: number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)];
}

function champion(name: 'Walking' | 'Standing') {
  const genome = parseMultiNeatGenome(readFileSync(`${CHAMPIONS}${name}Champion.genome`, 'utf8')).genome;
  const substrate = parseMultiNeatSubstrate(readFileSync(`${CHAMPIONS}${name}Champion.substrate`, 'utf8'));
  return { genome, substrate };
}

function benchDecode(name: 'Walking' | 'Standing', reps: number) {
  const { genome, substrate } = champion(name);
  const stats: DecodeStats = { queries: 0, links: 0, minMargin: 0 };
  for (let i = 0; i < 3; i++) decode(genome, substrate, stats); // warm-up (JIT)
  const times: number[] = [];
  for (let i = 0; i < reps; i++) {
    const t = now();
    decode(new CompiledCppn(genome), substrate, stats); // compile included: it is part of every decode
    times.push(now() - t);
  }
  return { decodeMs: median(times), queries: stats.queries, links: stats.links, minMargin: stats.minMargin };
}

function benchTick(ticks: number) {
  const { genome, substrate } = champion('Walking');
  const net = decode(genome, substrate);
  // The inputs multineat_bench.py uses: (i % 7) / 7 - 0.4, with a moving oscillator slot.
  const inputs = Float64Array.from({ length: 56 }, (_, i) => (i % 7) / 7 - 0.4);
  const out = new Float64Array(56);
  for (let i = 0; i < 2000; i++) net.tick(inputs, out);
  const rounds: number[] = [];
  for (let r = 0; r < 5; r++) {
    const t = now();
    for (let i = 0; i < ticks; i++) {
      inputs[3] = Math.sin(i / 30);
      net.tick(inputs, out);
    }
    rounds.push(((now() - t) * 1000) / ticks);
  }
  return { tickUs: median(rounds), links: net.linkCount, layout: net.layout };
}

interface MultiNeatResult { buildMs: number; tickUs: number; links: number; depth: number; pythonCallUs: number; loadAttempts: number }

/** multineat 0.12 sometimes builds nothing in a whole process (uninitialised memory): retry a few. */
function benchMultiNeat(name: 'Walking' | 'Standing'): MultiNeatResult | { error: string } {
  let last: MultiNeatResult | { error: string } = { error: 'not run' };
  for (let attempt = 0; attempt < 4; attempt++) {
    last = runMultiNeat(name);
    if (!('error' in last) || !last.error.includes('no links')) return last;
  }
  return last;
}

function runMultiNeat(name: 'Walking' | 'Standing'): MultiNeatResult | { error: string } {
  const script = fileURLToPath(new URL('./multineat_bench.py', import.meta.url));
  const r = spawnSync('python3', [script, `${CHAMPIONS}${name}Champion.genome`, `${CHAMPIONS}${name}Champion.substrate`,
    '--builds', '3', '--ticks', '2000'], { encoding: 'utf8', timeout: 120_000 });
  if (r.error) return { error: `python3 not runnable: ${r.error.message}` };
  if (r.status !== 0) return { error: `multineat_bench.py failed (pip install multineat numpy?): ${(r.stderr || '').trim().split('\n').pop()}` };
  const line = r.stdout.trim().split('\n').pop() ?? '';
  try {
    return JSON.parse(line) as MultiNeatResult;
  } catch {
    return { error: `unexpected output: ${line}` };
  }
}

const walkDecode = benchDecode('Walking', 9);
const standDecode = benchDecode('Standing', 9);
const tick = benchTick(20000);
const mnWalk = benchMultiNeat('Walking');
const mnStand = benchMultiNeat('Standing');
const ratio = (theirs: number, ours: number) => Math.round((theirs / ours) * 100) / 100;

const result = {
  node: process.version,
  arachne: {
    walker: walkDecode,
    stander: standDecode,
    walkerTick: tick,
  },
  multineat: { walker: mnWalk, stander: mnStand },
  speedup: 'error' in mnWalk || 'error' in mnStand ? null : {
    walkerDecode: ratio(mnWalk.buildMs, walkDecode.decodeMs),
    standerDecode: ratio(mnStand.buildMs, standDecode.decodeMs),
    walkerTick: ratio(mnWalk.tickUs, tick.tickUs),
  },
};

if (json) {
  process.stdout.write(`${JSON.stringify(result, null, 2)}\n`);
} else {
  const f = (x: number, d = 1) => x.toFixed(d);
  const lines = [
    `decode walker   ${f(walkDecode.decodeMs)} ms (${walkDecode.queries} queries, ${walkDecode.links} links, min margin ${walkDecode.minMargin.toFixed(5)})`,
    `decode stander  ${f(standDecode.decodeMs)} ms (${standDecode.links} links)`,
    `tick walker     ${f(tick.tickUs)} us (${tick.links} links, dense ${JSON.stringify(tick.layout)})`,
  ];
  if ('error' in mnWalk || 'error' in mnStand) lines.push(`MultiNEAT: not measured (${'error' in mnWalk ? mnWalk.error : ''})`);
  else {
    lines.push(`MultiNEAT 0.12  decode walker ${f(mnWalk.buildMs)} ms (${mnWalk.links} links, CPPN depth ${mnWalk.depth} passes), `
      + `stander ${f(mnStand.buildMs)} ms, tick ${f(mnWalk.tickUs)} us (incl. ~${f(11 * mnWalk.pythonCallUs, 2)} us of Python calls)`);
    lines.push(`speed-up        decode ${result.speedup?.walkerDecode}x / ${result.speedup?.standerDecode}x, tick ${result.speedup?.walkerTick}x`);
  }
  process.stdout.write(`${lines.join('\n')}\n`);
}

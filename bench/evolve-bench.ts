/**
 * HyperNEAT decode and controller-tick benchmark: `npx tsx bench/evolve-bench.ts [--json]`.
 *
 * Measures, for the original champions (MultiNEAT files, copied into tests/fixtures/original/):
 * - decode: 18,816 CPPN queries (Flush + 8 passes each) into the substrate network, per genome;
 * - tick: one control tick of the decoded walker (Flush, 56 inputs, 8 passes, 56 outputs);
 * and, in the same run, PyPI MultiNEAT (bench/multineat_bench.py) building and running the same
 * substrate from the same CPPN, with the ratios, and whether both agree (same links in the same
 * order, weight and output differences). multineat_bench.py makes 0.12 decode with the original's
 * 8 passes (see its docstring). Without python3 + multineat + numpy the comparison is skipped and
 * the output says so.
 *
 * Performance floor (not asserted here; the tests assert correctness): a tick must stay far
 * below MultiNEAT's, since it runs 60 times per simulated second for every genome.
 */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { CompiledCppn } from '../src/evolve/genome/cppn.js';
import { decode, type DecodeStats } from '../src/evolve/hyperneat/decoder.js';
import { parseMultiNeatGenome, parseMultiNeatSubstrate } from '../src/evolve/files/multineat.js';
import type { Link } from '../src/evolve/hyperneat/substrate-network.js';
import { ORIGINAL_DIR as CHAMPIONS } from '../tests/fixtures/original.js';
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

interface MultiNeatResult {
  buildMs: number; tickUs: number; links: number; pythonCallUs: number;
  agreement?: { sameLinks: boolean; maxWeightDiff: number | null; maxOutputDiff: number };
}

function benchMultiNeat(name: 'Walking' | 'Standing'): MultiNeatResult | { error: string } {
  const script = fileURLToPath(new URL('./multineat_bench.py', import.meta.url));
  const dump = join(mkdtempSync(join(tmpdir(), 'arachne-mn-')), 'dump.json');
  const r = spawnSync('python3', [script, `${CHAMPIONS}${name}Champion.genome`, `${CHAMPIONS}${name}Champion.substrate`,
    '--builds', '3', '--ticks', '2000', '--dump', dump], { encoding: 'utf8', timeout: 120_000 });
  if (r.error) return { error: `python3 not runnable: ${r.error.message}` };
  if (r.status !== 0) return { error: `multineat_bench.py failed (pip install multineat numpy?): ${(r.stderr || '').trim().split('\n').pop()}` };
  const line = r.stdout.trim().split('\n').pop() ?? '';
  let result: MultiNeatResult;
  try {
    result = JSON.parse(line) as MultiNeatResult;
  } catch {
    return { error: `unexpected output: ${line}` };
  }
  return { ...result, agreement: compare(name, JSON.parse(readFileSync(dump, 'utf8')) as MultiNeatDump) };
}

interface MultiNeatDump { links: Link[]; inputs: number[]; outputs: number[] }

/** Same links in the same order? Largest weight and output differences for the same inputs. */
function compare(name: 'Walking' | 'Standing', theirs: MultiNeatDump) {
  const { genome, substrate } = champion(name);
  const net = decode(genome, substrate);
  const ours = net.links();
  const sameLinks = ours.length === theirs.links.length && ours.every((l, k) => l[0] === theirs.links[k][0] && l[1] === theirs.links[k][1]);
  const maxWeightDiff = sameLinks ? Math.max(...ours.map((l, k) => Math.abs(l[2] - theirs.links[k][2]))) : null;
  const out = new Float64Array(56);
  net.tick(theirs.inputs, out);
  const maxOutputDiff = Math.max(...theirs.outputs.map((o, k) => Math.abs(o - out[k])));
  return { sameLinks, maxWeightDiff, maxOutputDiff };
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
    lines.push(`MultiNEAT 0.12  decode walker ${f(mnWalk.buildMs)} ms (${mnWalk.links} links), stander ${f(mnStand.buildMs)} ms `
      + `(${mnStand.links} links), tick ${f(mnWalk.tickUs)} us (incl. ~${f(11 * mnWalk.pythonCallUs, 2)} us of Python calls)`);
    for (const [n, r] of [['walker', mnWalk], ['stander', mnStand]] as const) {
      const a = r.agreement;
      if (a) lines.push(`agreement ${n.padEnd(7)} same links ${a.sameLinks}, max |dw| ${a.maxWeightDiff?.toExponential(2)}, max |d output| ${a.maxOutputDiff.toExponential(2)}`);
    }
    lines.push(`speed-up        decode ${result.speedup?.walkerDecode}x / ${result.speedup?.standerDecode}x, tick ${result.speedup?.walkerTick}x`);
  }
  process.stdout.write(`${lines.join('\n')}\n`);
}

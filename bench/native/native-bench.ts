/**
 * The native Bullet 3.24 reference for `arachne bench`: writes the scene as
 * JSON from the project's model (src/sim/model.ts, the chosen mass preset and
 * SimParams), builds bench/native/spider_bench.cpp against Debian's
 * libbullet-dev (g++ -O3, flags from `pkg-config bullet`, no -march) into a
 * cache directory keyed by the source hash, runs it, parses its JSON line. Without g++,
 * pkg-config or libbullet-dev, buildNative() says which one is missing.
 */
import { execFileSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createSpiderModel } from '../../src/sim/model.js';
import { defaultSimParams, type SimParams } from '../../src/sim/params.js';
import { restPoseActions } from '../../src/sim/rest-pose.js';

const SOURCE = fileURLToPath(new URL('./spider_bench.cpp', import.meta.url));
const IO_HEADER = fileURLToPath(new URL('../../wasm/arachne_io.h', import.meta.url));

export interface NativeResult {
  ticks: number;
  reps: number;
  /** Median over reps. */
  ticks_per_s: number;
  best_ticks_per_s: number;
  rates: number[];
  /** Ticks per CPU-second of the process, per rep. */
  cpu_rates: number[];
  sternum_after_prep: number;
  sternum_height: number;
  fell: boolean;
  hash: string;
  bt_scalar_bytes: number;
}

/** The scene as plain JSON: every number spider_bench.cpp needs, in the model's order. */
export function sceneJson(params: SimParams = defaultSimParams()): string {
  const m = createSpiderModel(params.massPreset);
  return JSON.stringify({
    params,
    bodies: m.bodies.map((b) => ({ name: b.name, mass: b.mass, shape: b.shape, origin: b.origin, basisRows: b.basisRows, group: b.group, mask: b.mask })),
    hinges: m.hinges.map((h, i) => ({ ...h, a: m.hingeBodies[i][0], b: m.hingeBodies[i][1] })),
    actuated: m.actuated,
    held: m.held,
    jointMid: Array.from(m.jointMid),
    jointHalf: Array.from(m.jointHalf),
    restRad: Array.from(m.restRad),
    vital: m.vital,
    sternum: m.sternum,
    actions: Array.from(restPoseActions(m)),
  });
}

/** The compile command (also printed by the benchmark). */
export function nativeCompileArgs(out: string): string[] {
  const pc = (flag: string): string[] => execFileSync('pkg-config', [flag, 'bullet'], { encoding: 'utf8' }).trim().split(/\s+/).filter(Boolean);
  const libs = pc('--libs').filter((l) => l !== '-lBulletSoftBody');
  return ['-O3', '-std=c++17', ...pc('--cflags'), SOURCE, '-o', out, ...libs];
}

/** What this machine lacks to build the harness (null: nothing). */
export function nativeMissing(): string | null {
  const runs = (cmd: string, args: string[]): boolean => {
    try {
      execFileSync(cmd, args, { stdio: 'ignore' });
      return true;
    } catch {
      return false;
    }
  };
  if (!runs('g++', ['--version'])) return 'g++ is not installed';
  if (!runs('pkg-config', ['--version'])) return 'pkg-config is not installed';
  if (!runs('pkg-config', ['--exists', 'bullet'])) return "pkg-config finds no package 'bullet' (Debian's libbullet-dev, Bullet 3.24, is not installed)";
  return null;
}

/** Builds the harness once per source version; returns the executable's path. */
export function buildNative(): string {
  const key = createHash('sha256').update(readFileSync(SOURCE)).update(readFileSync(IO_HEADER)).digest('hex').slice(0, 16);
  const dir = join(tmpdir(), 'arachne-bench');
  mkdirSync(dir, { recursive: true });
  const exe = join(dir, `spider_bench-${key}`);
  if (!existsSync(exe)) {
    const missing = nativeMissing();
    if (missing) throw new Error(`cannot build the native harness: ${missing}`);
    try {
      execFileSync('g++', nativeCompileArgs(exe + '.tmp'), { stdio: ['ignore', 'inherit', 'pipe'] });
    } catch (err) {
      const stderr = (err as { stderr?: Buffer }).stderr?.toString() ?? '';
      throw new Error(`building the native harness failed (needs g++, pkg-config and libbullet-dev): ${(err as Error).message}\n${stderr}`);
    }
    execFileSync('mv', [exe + '.tmp', exe]);
  }
  return exe;
}

export function runNative(ticks: number, reps: number, params: SimParams = defaultSimParams()): NativeResult {
  const exe = buildNative();
  const dir = join(tmpdir(), 'arachne-bench');
  const modelPath = join(dir, `model-${process.pid}.json`);
  writeFileSync(modelPath, sceneJson(params));
  const out = execFileSync(exe, [modelPath, String(ticks), String(reps)], { encoding: 'utf8' });
  const line = out.trim().split('\n').pop() ?? '';
  return JSON.parse(line) as NativeResult;
}

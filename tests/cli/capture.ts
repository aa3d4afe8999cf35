/** Runs a CLI subcommand in-process with its output captured (stdout returned, stderr dropped); it must exit 0. */
import { expect } from 'vitest';

export async function captured(fn: () => Promise<number>): Promise<string> {
  const o = process.stdout.write.bind(process.stdout);
  const e = process.stderr.write.bind(process.stderr);
  let out = '';
  process.stdout.write = ((c: string | Uint8Array) => { out += String(c); return true; }) as typeof process.stdout.write;
  process.stderr.write = (() => true) as typeof process.stderr.write;
  try { expect(await fn()).toBe(0); } finally { process.stdout.write = o; process.stderr.write = e; }
  return out;
}

/** Runs a CLI subcommand in-process with its output dropped; returns its exit code. */
export async function silently(fn: () => Promise<number>): Promise<number> {
  const o = process.stdout.write.bind(process.stdout);
  const e = process.stderr.write.bind(process.stderr);
  process.stdout.write = (() => true) as typeof process.stdout.write;
  process.stderr.write = (() => true) as typeof process.stderr.write;
  try { return await fn(); } finally { process.stdout.write = o; process.stderr.write = e; }
}

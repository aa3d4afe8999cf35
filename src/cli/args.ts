import { STRING_SIM_KEYS } from '../sim/params.js';

/** Argument parsing the subcommands share (values are validated here, with the flag named). */

/** `--sim key=value,key=value`: physics overrides for `train`, `replay` and `rank` (validated by the caller with validateSimParams). */
export function simOverridesArg(text: string): Record<string, number | string> {
  const out: Record<string, number | string> = {};
  for (const part of text.split(',')) {
    const m = /^\s*([A-Za-z]+)\s*=\s*(\S+)\s*$/.exec(part);
    if (!m) throw new Error(`--sim: expected key=value[,key=value...], got ${JSON.stringify(part)}`);
    out[m[1]] = STRING_SIM_KEYS.has(m[1]) ? m[2] : Number(m[2]);
  }
  return out;
}

export function intArg(name: string, s: string | undefined, lo: number, hi: number): number {
  const n = Number(s);
  if (!Number.isInteger(n) || n < lo || n > hi) throw new Error(`--${name} must be an integer in [${lo}, ${hi}] (got ${s})`);
  return n;
}

export function numArg(name: string, s: string | undefined, lo: number, hi: number): number {
  const n = Number(s);
  if (!Number.isFinite(n) || n < lo || n > hi) throw new Error(`--${name} must be a number in [${lo}, ${hi}] (got ${s})`);
  return n;
}

/**
 * `--help` / `-h` among a command's arguments (before any `--`): prints the command's help text to
 * stdout and returns true, so the command returns 0 at once. Checked before the options are parsed,
 * so a missing or unknown option never hides the help.
 */
export function printHelp(argv: readonly string[], help: string): boolean {
  const end = argv.indexOf('--');
  const args = end < 0 ? argv : argv.slice(0, end);
  if (!args.includes('--help') && !args.includes('-h')) return false;
  process.stdout.write(help.endsWith('\n') ? help : help + '\n');
  return true;
}

/** `--sim key=value,key=value`: physics overrides for `train` and `replay` (validated by the caller with validateSimParams). */
export function simOverridesArg(text: string): Record<string, number | string> {
  const out: Record<string, number | string> = {};
  for (const part of text.split(',')) {
    const m = /^\s*([A-Za-z]+)\s*=\s*(\S+)\s*$/.exec(part);
    if (!m) throw new Error(`--sim: expected key=value[,key=value...], got ${JSON.stringify(part)}`);
    out[m[1]] = m[1] === 'massPreset' ? m[2] : Number(m[2]);
  }
  return out;
}

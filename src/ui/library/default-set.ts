/**
 * The page's default controllers: public/genomes/default-set.json, the controller set that
 * `arachne drive` runs by default too (one source of truth). Its paths must be files the shipped
 * index lists; one that is not is reported and left out, the others still load.
 */
import { parseControllerSet, setEntries } from '../../evolve/controller-set.js';
import type { Slot } from '../controllers.js';
import type { GenomeLibrary } from './store.js';

export interface DefaultSet {
  /** Library entry ids by slot. */
  slots: Partial<Record<Slot, string>>;
  physics: 'training' | 'file';
  warnings: string[];
}

export async function loadDefaultSet(library: GenomeLibrary, base = './genomes/'): Promise<DefaultSet> {
  const res = await fetch(`${base}default-set.json`);
  if (!res.ok) throw new Error(`${base}default-set.json: HTTP ${res.status}`);
  const set = parseControllerSet(await res.text());
  const out: DefaultSet = { slots: {}, physics: set.physics, warnings: [] };
  for (const { slot, path } of setEntries(set)) {
    const id = `shipped:${path}`; // the id GenomeLibrary gives a shipped file
    if (library.get(id)) out.slots[slot] = id;
    else out.warnings.push(`default-set.json: ${path} (${slot}) is not among the shipped genomes`);
  }
  return out;
}

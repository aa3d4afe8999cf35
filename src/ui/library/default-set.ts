/**
 * The page's controller sets: public/genomes/default-set.json (the default, and `arachne drive`'s
 * default too: one source of truth) and the other shipped sets in SHIPPED_SETS, e.g. the paper's
 * own champions. Their paths must be files the shipped index lists; one that is not is reported
 * and left out, the others still load.
 */
import { parseControllerSet, restSlots, setEntries } from '../../evolve/drive/controller-set.js';
import type { Slot } from '../controllers.js';
import type { Transition } from '../../evolve/drive/transitions.js';
import type { Steering } from '../../evolve/drive/steering.js';
import type { GenomeLibrary } from './store.js';

export interface DefaultSet {
  /** Library entry ids by slot. */
  slots: Partial<Record<Slot, string>>;
  physics: 'training' | 'file';
  /** The set's bridged switches (none: every switch direct). */
  transitions: Transition[];
  /** The set's steered turns (none: the turn keys run their slots' files). */
  steering: Steering[];
  /** The slots whose key holds the built-in rest pose (`"stand": "rest"`). */
  rest: Slot[];
  warnings: string[];
}

/** The shipped controller sets the page offers, by label; the first is the default. */
export const SHIPPED_SETS: readonly { label: string; file: string }[] = [
  { label: 'Arachne controllers', file: 'default-set.json' },
  { label: 'Left turner, D steers', file: 'left-turner-set.json' },
  { label: 'Turners from a stand', file: 'turners-set.json' },
  { label: "The paper's champions", file: 'paper-set.json' },
];

export async function loadDefaultSet(library: GenomeLibrary, base = './genomes/', file = SHIPPED_SETS[0].file): Promise<DefaultSet> {
  const res = await fetch(`${base}${file}`);
  if (!res.ok) throw new Error(`${base}${file}: HTTP ${res.status}`);
  const set = parseControllerSet(await res.text());
  const out: DefaultSet = { slots: {}, physics: set.physics, transitions: set.transitions, steering: set.steering, rest: restSlots(set), warnings: [] };
  for (const { slot, path } of setEntries(set)) {
    const id = `shipped:${path}`; // the id GenomeLibrary gives a shipped file
    if (library.get(id)) out.slots[slot] = id;
    else out.warnings.push(`${file}: ${path} (${slot}) is not among the shipped genomes`);
  }
  return out;
}

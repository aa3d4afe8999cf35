/**
 * The genome library: shipped genomes (public/genomes/index.json, fetched on
 * demand) and saved ones (IndexedDB through idb-keyval), plus genomes opened
 * from a share link or produced by training in this session. Every file is
 * validated when it enters, and again when it is read back from IndexedDB
 * (storage can be edited by hand or written by an older version).
 */
import { createStore, del, entries as idbEntries, set } from 'idb-keyval';
import { parseGenomeFile, validateGenomeFile, type GenomeFile } from '../../evolve/files/genome-file.js';

export type EntrySource = 'shipped' | 'saved' | 'shared' | 'trained';

export interface LibraryEntry {
  id: string;
  name: string;
  task: string;
  source: EntrySource;
  description: string;
  fitness: number;
}

interface ShippedIndex {
  genomes: { file: string; name: string; task: string; description?: string }[];
}

interface SavedRecord { id: string; name: string; savedAt: string; file: unknown }

const store = createStore('arachne-genomes', 'genomes');

export class GenomeLibrary {
  private readonly list: LibraryEntry[] = [];
  private readonly files = new Map<string, GenomeFile>();
  private readonly shippedUrls = new Map<string, string>();
  private readonly listeners = new Set<() => void>();
  /** Problems met while loading (a shipped file missing, a corrupt saved record): shown, never fatal. */
  readonly warnings: string[] = [];

  get entries(): readonly LibraryEntry[] { return this.list; }

  onChange(fn: () => void): void { this.listeners.add(fn); }

  async init(base = './genomes/'): Promise<void> {
    try {
      const res = await fetch(`${base}index.json`);
      if (!res.ok) throw new Error(`HTTP ${res.status}`);
      const index = (await res.json()) as ShippedIndex;
      for (const g of index.genomes ?? []) {
        const id = `shipped:${g.file}`;
        this.shippedUrls.set(id, base + g.file);
        this.list.push({ id, name: g.name, task: g.task, source: 'shipped', description: g.description ?? '', fitness: NaN });
      }
    } catch (err) {
      this.warnings.push(`shipped genomes unavailable (${(err as Error).message})`);
    }
    try {
      for (const [, rec] of await idbEntries<string, SavedRecord>(store)) {
        try {
          this.remember({ id: rec.id, name: rec.name, source: 'saved', description: `saved ${rec.savedAt}` }, validateGenomeFile(rec.file));
        } catch (err) {
          this.warnings.push(`saved genome "${rec?.name}" skipped: ${(err as Error).message}`);
        }
      }
    } catch (err) {
      this.warnings.push(`saved genomes unavailable: ${(err as Error).message}`);
    }
    this.changed();
  }

  get(id: string): LibraryEntry | undefined { return this.list.find((e) => e.id === id); }

  /** The entry's genome file (fetched and validated on first use for shipped entries). */
  async file(id: string): Promise<GenomeFile> {
    const cached = this.files.get(id);
    if (cached) return cached;
    const url = this.shippedUrls.get(id);
    if (!url) throw new Error(`no genome ${id} in the library`);
    const res = await fetch(url);
    if (!res.ok) throw new Error(`could not fetch ${url}: HTTP ${res.status}`);
    const file = parseGenomeFile(await res.text());
    this.files.set(id, file);
    const e = this.get(id);
    if (e) e.fitness = file.fitness.value;
    return file;
  }

  /** Saves an already validated file in IndexedDB. Nothing is listed unless the write succeeded. */
  async save(name: string, file: GenomeFile): Promise<LibraryEntry> {
    const id = `saved:${Date.now().toString(36)}${Math.random().toString(36).slice(2, 7)}`;
    const savedAt = new Date().toISOString();
    await set(id, { id, name, savedAt, file } satisfies SavedRecord, store);
    const entry = this.remember({ id, name, source: 'saved', description: `saved ${savedAt}` }, file);
    this.changed();
    return entry;
  }

  /** Lists a file for this session only (share links, fresh champions) until the user saves it. */
  addSession(name: string, source: 'shared' | 'trained', file: GenomeFile): LibraryEntry {
    const id = `${source}:${Date.now().toString(36)}${Math.random().toString(36).slice(2, 7)}`;
    const entry = this.remember({ id, name, source, description: source === 'shared' ? 'opened from a share link' : 'trained in this session' }, file);
    this.changed();
    return entry;
  }

  async remove(id: string): Promise<void> {
    const e = this.get(id);
    if (!e || e.source === 'shipped') return;
    if (e.source === 'saved') await del(id, store);
    this.list.splice(this.list.indexOf(e), 1);
    this.files.delete(id);
    this.changed();
  }

  private remember(meta: Omit<LibraryEntry, 'task' | 'fitness'>, file: GenomeFile): LibraryEntry {
    const entry: LibraryEntry = { ...meta, task: file.task, fitness: file.fitness.value };
    this.files.set(entry.id, file);
    this.list.push(entry);
    return entry;
  }

  private changed(): void {
    for (const fn of this.listeners) fn();
  }
}

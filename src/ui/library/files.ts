/**
 * Genome files in and out of the page: download as JSON, pick a file, or drop
 * one anywhere on the page. Incoming text is parsed and validated before the
 * library sees it; a bad file raises a readable error and changes nothing.
 */
import { parseGenomeFile, serializeGenomeFile, type GenomeFile } from '../../evolve/files/genome-file.js';
import { GENOME_LIMITS } from '../../evolve/files/genome-schema.js';

export function downloadGenome(file: GenomeFile, name: string): void {
  const blob = new Blob([serializeGenomeFile(file)], { type: 'application/json' });
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = `${name.replace(/[^\w.-]+/g, '-').replace(/^-+|-+$/g, '') || 'genome'}.json`;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
}

/** Reads and validates a user's file. Size is checked before reading, so a huge file costs nothing. */
export async function readGenomeFile(f: File): Promise<GenomeFile> {
  if (f.size > GENOME_LIMITS.textChars * 4) throw new Error(`${f.name}: ${f.size} bytes is far larger than any genome file`);
  const text = await f.text();
  try {
    return parseGenomeFile(text);
  } catch (err) {
    throw new Error(`${f.name} is not a usable genome file: ${(err as Error).message}`);
  }
}

/** Calls `onFiles` with the files dropped on the window; shows the drop hint while dragging. */
export function acceptDrops(hint: HTMLElement, onFiles: (files: File[]) => void): void {
  let depth = 0;
  const hasFiles = (e: DragEvent): boolean => !!e.dataTransfer && [...e.dataTransfer.types].includes('Files');
  window.addEventListener('dragenter', (e) => { if (hasFiles(e)) { depth++; hint.hidden = false; } });
  window.addEventListener('dragleave', () => { depth = Math.max(0, depth - 1); if (depth === 0) hint.hidden = true; });
  window.addEventListener('dragover', (e) => { if (hasFiles(e)) e.preventDefault(); });
  window.addEventListener('drop', (e) => {
    if (!hasFiles(e)) return;
    e.preventDefault();
    depth = 0;
    hint.hidden = true;
    onFiles([...(e.dataTransfer?.files ?? [])]);
  });
}

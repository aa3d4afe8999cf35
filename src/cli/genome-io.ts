/** Reading and writing genome files on disk, for the CLI. */
import { readFileSync, writeFileSync, renameSync } from 'node:fs';
import { parseGenomeFile, serializeGenomeFile, type GenomeFile } from '../evolve/files/genome-file.js';

export function readGenomeFile(path: string): GenomeFile {
  let text: string;
  try {
    text = readFileSync(path, 'utf8');
  } catch (err) {
    throw new Error(`cannot read ${path}: ${(err as Error).message}`);
  }
  return parseGenomeFile(text);
}

/** Write-then-rename, so a crash mid-write never leaves a truncated file behind. */
export function writeFileAtomic(path: string, text: string): void {
  const tmp = `${path}.tmp`;
  writeFileSync(tmp, text);
  renameSync(tmp, path);
}

export function writeGenomeFile(path: string, file: GenomeFile): void {
  writeFileAtomic(path, serializeGenomeFile(file));
}

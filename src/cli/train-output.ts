/**
 * What `arachne train` writes after every generation: DIR/checkpoint.json (the whole population),
 * DIR/stats.json and DIR/stats.csv (per-generation statistics with the timing of each) and
 * DIR/champion.json (the best genome so far, a genome file).
 */
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { GenerationRecord, Trainer } from '../evolve/train/trainer.js';
import { championFile } from '../evolve/train/champion-file.js';
import { writeFileAtomic, writeGenomeFile } from './genome-io.js';

/** A generation's record with how long it took. */
export interface TimedRecord extends GenerationRecord {
  seconds: number;
  evalsPerSecond: number;
  /** Control ticks simulated per second (EvalResult.ticks; preparation and lead-ins included). */
  ticksPerSecond: number;
}

const CSV_COLUMNS: (keyof TimedRecord)[] = ['generation', 'best', 'mean', 'species', 'compatThreshold', 'bestEver', 'failures', 'meanNodes', 'meanConnections', 'seconds', 'evalsPerSecond', 'ticksPerSecond'];

export const checkpointPath = (out: string): string => join(out, 'checkpoint.json');
const statsPath = (out: string): string => join(out, 'stats.json');

/** A resumed run's earlier timed records: the first `generations` of DIR/stats.json (none without it). */
export function readTimedRecords(out: string, generations: number): TimedRecord[] {
  if (!existsSync(statsPath(out))) return [];
  return (JSON.parse(readFileSync(statsPath(out), 'utf8')) as TimedRecord[]).slice(0, generations);
}

export function writeOutputs(out: string, trainer: Trainer, timed: TimedRecord[]): void {
  writeFileAtomic(checkpointPath(out), JSON.stringify(trainer.toCheckpoint()));
  writeFileAtomic(statsPath(out), JSON.stringify(timed, null, 1));
  const rows = timed.map((r) => CSV_COLUMNS.map((c) => String(r[c] ?? '')).join(',')); // rows from before a column: empty
  writeFileAtomic(join(out, 'stats.csv'), [CSV_COLUMNS.join(','), ...rows].join('\n') + '\n');
  if (trainer.champion) writeGenomeFile(join(out, 'champion.json'), championFile(trainer.config, trainer.champion, new Date().toISOString()));
}

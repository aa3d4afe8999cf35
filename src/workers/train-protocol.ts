/**
 * Messages between the page and its training worker (version 1). The page
 * only sends commands and draws what comes back; NEAT breeding, checkpointing
 * and the evaluation pool all live in the worker, off the main thread.
 */
import type { GenerationRecord, TrainConfig, TrainerCheckpoint } from '../evolve/trainer.js';
import type { GenomeFile } from '../evolve/genome-file.js';

export type RunState = 'idle' | 'running' | 'pausing' | 'paused' | 'stopped' | 'done' | 'failed';

export interface Progress {
  generation: number;
  generations: number;
  evaluated: number;
  populationSize: number;
  /** Seconds left in this generation and in the run (NaN until measurable). */
  generationEta: number;
  runEta: number;
  evalsPerSecond: number;
}

export type ToTrainWorker =
  | { v: 1; type: 'start'; config: TrainConfig; workers: number; wasmModule: WebAssembly.Module }
  | { v: 1; type: 'resume'; checkpoint: TrainerCheckpoint; workers: number; wasmModule: WebAssembly.Module }
  | { v: 1; type: 'pause' }
  | { v: 1; type: 'continue' };

export type FromTrainWorker =
  | { v: 1; type: 'state'; state: RunState; message?: string }
  | { v: 1; type: 'progress'; progress: Progress }
  | { v: 1; type: 'generation'; record: GenerationRecord; champion: GenomeFile | null; championFitness: number; generations: number; task: string };

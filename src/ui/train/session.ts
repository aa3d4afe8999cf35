/**
 * One training run in the page: the lead's Trainer (NEAT ask/tell, cheap) on
 * the main thread, every evaluation in the worker pool. After each generation
 * the checkpoint goes to IndexedDB, so a reload can resume exactly there.
 *
 * Pause takes effect at the end of the running generation (a half-evaluated
 * generation cannot be checkpointed); stop is immediate: the workers are
 * terminated and the run can later resume from the last checkpoint.
 */
import { Trainer, defaultTrainConfig, type GenerationRecord, type TrainConfig } from '../../evolve/trainer.js';
import type { TaskName } from '../../evolve/tasks.js';
import type { WorkerPool } from '../../workers/pool.js';
import { createBrowserPool } from './pool.js';
import { clearRun, saveRun, type SavedRun } from './checkpoints.js';

export type RunState = 'idle' | 'running' | 'pausing' | 'paused' | 'stopped' | 'done' | 'failed';

export interface TrainSettings {
  task: TaskName;
  populationSize: number;
  generations: number;
  /** Control-phase seconds per evaluation. */
  seconds: number;
  seed: number;
  workers: number;
  /** Joint motor gain (1/s), the physics parameter that matters most. */
  motorGain: number;
  /** Body masses: the paper's or the original code's. */
  massPreset: 'paper' | 'original';
}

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

export interface SessionEvents {
  state(s: RunState, message?: string): void;
  progress(p: Progress): void;
  generation(r: GenerationRecord, trainer: Trainer): void;
}

export class TrainingSession {
  state: RunState = 'idle';
  trainer: Trainer | null = null;
  workers = 1;
  private pool: WorkerPool | null = null;
  private abort: (() => void) | null = null;
  private resumeWaiter: (() => void) | null = null;
  private genSeconds: number[] = [];
  private saveWarned = false;

  constructor(private readonly events: SessionEvents) {}

  static config(s: TrainSettings): TrainConfig {
    return defaultTrainConfig(s.task, { populationSize: s.populationSize, generations: s.generations, seconds: s.seconds, seed: s.seed, sim: { motorGain: s.motorGain, massPreset: s.massPreset } });
  }

  get busy(): boolean { return this.state === 'running' || this.state === 'pausing' || this.state === 'paused'; }

  async start(settings: TrainSettings): Promise<void> {
    if (this.busy) throw new Error('a training run is already going; stop it first');
    this.trainer = Trainer.create(TrainingSession.config(settings));
    this.workers = settings.workers;
    this.genSeconds = [];
    await clearRun().catch(() => {});
    return this.run();
  }

  async resumeSaved(saved: SavedRun): Promise<void> {
    if (this.busy) throw new Error('a training run is already going; stop it first');
    this.trainer = Trainer.fromCheckpoint(saved.checkpoint);
    this.workers = saved.workers;
    this.genSeconds = [];
    for (const r of this.trainer.records) this.events.generation(r, this.trainer);
    return this.run();
  }

  pause(): void {
    if (this.state === 'running') this.setState('pausing');
  }

  resume(): void {
    if (this.state === 'pausing') this.setState('running');
    else if (this.state === 'paused') { this.setState('running'); this.resumeWaiter?.(); }
  }

  stop(): void {
    if (!this.busy) return;
    this.setState('stopped');
    this.resumeWaiter?.();
    this.abort?.();
  }

  private async run(): Promise<void> {
    const trainer = this.trainer!;
    this.setState('running');
    try {
      this.pool = await createBrowserPool(this.workers);
      const stopped = new Promise<'stopped'>((ok) => { this.abort = () => ok('stopped'); });
      while (!trainer.done && this.busy) {
        const t0 = performance.now();
        const total = trainer.config.neat.populationSize;
        this.report(trainer, 0, total, t0);
        const gen = trainer.runGeneration(this.pool, (_r, done) => this.report(trainer, done, total, t0));
        const record = await Promise.race([gen, stopped]);
        if (record === 'stopped') break;
        this.genSeconds.push((performance.now() - t0) / 1000);
        await this.checkpoint(trainer);
        this.events.generation(record, trainer);
        if (this.state === 'pausing') {
          this.setState('paused');
          await new Promise<void>((ok) => { this.resumeWaiter = ok; });
          this.resumeWaiter = null;
        }
      }
      if (trainer.done) this.setState('done');
    } catch (err) {
      this.setState('failed', err instanceof Error ? err.message : String(err));
    } finally {
      await this.pool?.close();
      this.pool = null;
      this.abort = null;
    }
  }

  /** Saves the checkpoint; without IndexedDB (e.g. private browsing) training goes on, unsaved, with one warning. */
  private async checkpoint(trainer: Trainer): Promise<void> {
    try {
      await saveRun({ checkpoint: trainer.toCheckpoint(), workers: this.workers, savedAt: new Date().toISOString() });
    } catch (err) {
      if (!this.saveWarned) this.events.state(this.state, `checkpoints cannot be saved (${err instanceof Error ? err.message : String(err)}); a reload will lose this run`);
      this.saveWarned = true;
    }
  }

  private report(trainer: Trainer, done: number, total: number, t0: number): void {
    const elapsed = (performance.now() - t0) / 1000;
    const rate = done > 0 ? done / elapsed : NaN;
    const perGen = this.genSeconds.length ? this.genSeconds.slice(-5).reduce((a, b) => a + b, 0) / Math.min(5, this.genSeconds.length) : total / rate;
    const generationEta = done > 0 ? (total - done) / rate : perGen;
    const remainingGens = trainer.config.generations - trainer.generation - 1;
    this.events.progress({
      generation: trainer.generation, generations: trainer.config.generations, evaluated: done, populationSize: total,
      generationEta, runEta: generationEta + Math.max(0, remainingGens) * perGen, evalsPerSecond: rate,
    });
  }

  private setState(s: RunState, message?: string): void {
    this.state = s;
    this.events.state(s, message);
  }
}

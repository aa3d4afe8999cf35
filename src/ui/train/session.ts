/**
 * One training run in the page, as a thin proxy: the Trainer, its pool of
 * evaluation workers and the IndexedDB checkpoints all live in a training
 * worker (src/workers/train-worker.ts), so NEAT breeding and checkpoint
 * serialisation never block the main thread. This class only relays commands
 * and the worker's reports.
 *
 * Pause takes effect at the end of the running generation (a half-evaluated
 * generation cannot be checkpointed); stop is immediate: the worker is
 * terminated and the run can later resume from the last checkpoint.
 */
import { defaultTrainConfig, type GenerationRecord, type TrainConfig } from '../../evolve/train/trainer.js';
import type { TaskName } from '../../evolve/episode/tasks.js';
import type { IoScheme } from '../../evolve/episode/controller-kinds.js';
import type { GenomeFile } from '../../evolve/files/genome-file.js';
import { clearRun, type SavedRecipeRun, type SavedRun } from '../../workers/train-store.js';
import { parseFromTrainWorker, type Progress, type RecipeProgress, type RunState, type ToTrainWorker } from '../../workers/train-protocol.js';
import { parseRecipe, type Recipe } from '../../evolve/train/recipe.js';
import type { StageChampion } from '../../evolve/train/recipe-loop.js';
import { ammoModule } from '../wasm.js';

export type { Progress, RecipeProgress, RunState } from '../../workers/train-protocol.js';
export type { StageChampion } from '../../evolve/train/recipe-loop.js';

/** A recipe run's settings: the recipe (shipped or a file), the seed, workers and an optional population override. */
export interface RecipeSettings {
  recipe: Recipe;
  seed: number;
  workers: number;
  /** Replaces the recipe's population (quick tries); the run records it. */
  population?: number;
  /** The lead files the recipe names (paths under public/, recipe-leads.ts), as fetched, by path. */
  leads?: Record<string, unknown>;
}

export interface TrainSettings {
  task: TaskName;
  populationSize: number;
  generations: number;
  /** Control-phase seconds per evaluation. */
  seconds: number;
  /** End an evaluation once the spider stood still this many whole seconds (0: never); makes long walking episodes cheap. */
  stallSeconds?: number;
  seed: number;
  workers: number;
  /** Joint motor gain (1/s), the physics parameter that matters most. */
  motorGain: number;
  /** Body masses: the paper's or the original code's. */
  massPreset: 'paper' | 'original';
  /** The controllers' IO scheme (controller-kinds.ts); absent: the original's. Not in the tab's settings: for tests and the console. */
  io?: IoScheme;
}

export interface GenerationReport {
  record: GenerationRecord;
  /** A genome file when this generation brought a new champion, else null. */
  champion: GenomeFile | null;
  generations: number;
  task: string;
}

export interface SessionEvents {
  state(s: RunState, message?: string): void;
  progress(p: Progress): void;
  generation(r: GenerationReport): void;
  /** A recipe run's stage progress. */
  recipeProgress?(p: RecipeProgress): void;
  /** A recipe stage ended (`final`: the last one, whose champion is the recipe's result). */
  stageEnd?(result: StageChampion, stages: number, final: boolean): void;
}

export class TrainingSession {
  state: RunState = 'idle';
  workers = 1;
  /** Every generation's record in this run (a resumed run's earlier ones included). */
  readonly records: GenerationRecord[] = [];
  generations = 0;
  /** The kind of run going (or last gone): a plain task run or a recipe run. */
  mode: 'task' | 'recipe' = 'task';
  private worker: Worker | null = null;

  constructor(private readonly events: SessionEvents) {}

  static config(s: TrainSettings): TrainConfig {
    return defaultTrainConfig(s.task, {
      populationSize: s.populationSize, generations: s.generations, seconds: s.seconds, seed: s.seed,
      ...(s.stallSeconds ? { stallSeconds: s.stallSeconds } : {}),
      ...(s.io ? { io: s.io } : {}),
      sim: { motorGain: s.motorGain, massPreset: s.massPreset },
    });
  }

  get busy(): boolean { return this.state === 'running' || this.state === 'pausing' || this.state === 'paused'; }

  async start(settings: TrainSettings): Promise<void> {
    if (this.busy) throw new Error('a training run is already going; stop it first');
    const config = TrainingSession.config(settings); // validates the settings here, with a clear error
    await clearRun().catch(() => {});
    this.workers = settings.workers;
    this.generations = config.generations;
    this.mode = 'task';
    await this.launch({ v: 1, type: 'start', config, workers: settings.workers, wasmModule: await ammoModule() });
  }

  async resumeSaved(saved: SavedRun): Promise<void> {
    if (this.busy) throw new Error('a training run is already going; stop it first');
    this.workers = saved.workers;
    this.generations = saved.checkpoint.config.generations;
    this.mode = 'task';
    await this.launch({ v: 1, type: 'resume', checkpoint: saved.checkpoint, workers: saved.workers, wasmModule: await ammoModule() });
  }

  /** Starts a recipe run from NEAT's minimal seed (the worker runs it as `arachne train --recipe` does). */
  async startRecipe(settings: RecipeSettings): Promise<void> {
    if (this.busy) throw new Error('a training run is already going; stop it first');
    const recipe = parseRecipe(settings.recipe);
    if (settings.population !== undefined) parseRecipe({ ...recipe, population: settings.population }); // a clear error here
    await clearRun().catch(() => {});
    this.workers = settings.workers;
    this.generations = 0;
    this.mode = 'recipe';
    await this.launch({
      v: 1, type: 'start-recipe', recipe, seed: settings.seed, ...(settings.population !== undefined ? { population: settings.population } : {}),
      ...(settings.leads ? { leads: settings.leads } : {}),
      workers: settings.workers, wasmModule: await ammoModule(),
    });
  }

  async resumeSavedRecipe(saved: SavedRecipeRun): Promise<void> {
    if (this.busy) throw new Error('a training run is already going; stop it first');
    this.workers = saved.workers;
    this.generations = 0;
    this.mode = 'recipe';
    await this.launch({
      v: 1, type: 'resume-recipe', checkpoint: saved.checkpoint, stageChampions: saved.stageChampions,
      ...(saved.populationOverride ? { populationOverride: saved.populationOverride } : {}), workers: saved.workers, wasmModule: await ammoModule(),
    });
  }

  pause(): void {
    if (this.state === 'running') this.send({ v: 1, type: 'pause' });
  }

  resume(): void {
    if (this.state === 'pausing' || this.state === 'paused') this.send({ v: 1, type: 'continue' });
  }

  stop(): void {
    if (!this.busy) return;
    this.worker?.terminate();
    this.worker = null;
    this.setState('stopped');
  }

  private async launch(msg: ToTrainWorker): Promise<void> {
    this.records.length = 0;
    this.worker?.terminate();
    const w = new Worker(new URL('../../workers/train-worker.ts', import.meta.url), { type: 'module', name: 'arachne-train' });
    this.worker = w;
    w.addEventListener('message', (e: MessageEvent<unknown>) => { if (this.worker === w) this.handle(e.data); });
    w.addEventListener('error', (e) => {
      e.preventDefault();
      if (this.worker !== w) return;
      this.worker = null;
      this.setState('failed', `training worker failed: ${e.message || 'could not load'}`);
    });
    this.setState('running');
    w.postMessage(msg);
  }

  private handle(raw: unknown): void {
    let m;
    try {
      m = parseFromTrainWorker(raw);
    } catch (err) {
      // A report the page cannot trust: stop the run (its last checkpoint stays for a resume).
      this.worker?.terminate();
      this.worker = null;
      this.setState('failed', err instanceof Error ? err.message : String(err));
      return;
    }
    switch (m.type) {
      case 'state':
        this.setState(m.state, m.message);
        if (m.state === 'done' || m.state === 'failed') { this.worker?.terminate(); this.worker = null; }
        break;
      case 'progress':
        this.events.progress(m.progress);
        break;
      case 'generation':
        this.records.push(m.record);
        this.generations = m.generations;
        this.events.generation({ record: m.record, champion: m.champion, generations: m.generations, task: m.task });
        break;
      case 'recipe-progress':
        this.events.recipeProgress?.(m.progress);
        break;
      case 'stage-end':
        this.events.stageEnd?.(m.result, m.stages, m.final);
        break;
    }
  }

  private send(m: ToTrainWorker): void {
    this.worker?.postMessage(m);
  }

  private setState(s: RunState, message?: string): void {
    this.state = s;
    this.events.state(s, message);
  }
}

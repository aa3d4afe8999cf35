/**
 * The Train tab and lil-gui folder: settings, start / pause / resume / stop,
 * progress bars for the generation and the run with ETAs, the charts, the offer
 * to resume a run saved before a reload, and the champion playing live.
 *
 * Two modes. "recipe" (the default, walker selected): a training recipe (public/recipes/*.json or
 * an uploaded one) run from NEAT's minimal seed through its stages, as `arachne train --recipe`
 * does; the tab shows the stage ("stage 2 of 4: sustain"), its generations, budget and best with
 * the ETA of its budget, adds each stage's champion to the library, and at the end offers "Drive
 * it". "task": one task with the settings of the lil-gui Train folder.
 */
import type GUI from 'lil-gui';
import type { Controller } from 'lil-gui';
import { TASKS, takesOverFrom, type TaskName } from '../../evolve/episode/tasks.js';
import { slotForTask } from '../controllers.js';
import { TrainingCharts } from './charts.js';
import { TrainingSession, type GenerationReport, type Progress, type RecipeProgress, type RunState, type StageChampion, type TrainSettings } from './session.js';
import { defaultWorkerCount } from './pool.js';
import { clearRun, loadRun, type SavedRecord } from '../../workers/train-store.js';
import { RecipeForm } from './recipe-form.js';
import type { GenomeFile } from '../../evolve/files/genome-file.js';
import { ProgressBar, formatDuration } from './progress.js';
import { errorText, toast } from '../toast.js';

export interface ChampionSink {
  /** A new best genome: list it and, if wanted, drive it live. */
  champion(file: GenomeFile, task: TaskName): void;
  /** Keeps a genome in the library for this session (a recipe stage's champion); returns its entry id. */
  keep(file: GenomeFile, name: string): string;
  /** Drives a library entry in its task's slot and makes it the active controller. */
  /**
   * Drive a recipe's result: each entry's genome in its task's slot (a tandem recipe trains
   * several), `active` the one running first.
   */
  drive(entries: readonly { id: string; task: string }[], active: string): Promise<void>;
}

export type TrainMode = 'recipe' | 'task';

/** A recipe stage's champion as the tab lists it. */
export interface StageEntry { stage: number; name: string; id: string; task: string; best: number; generations: number }

export class TrainPanel {
  readonly session: TrainingSession;
  readonly charts: TrainingCharts;
  readonly settings: TrainSettings = { task: 'walk', populationSize: 150, generations: 300, seconds: 10, stallSeconds: 0, seed: 1, workers: defaultWorkerCount(), motorGain: 16, massPreset: 'paper' };
  readonly recipeForm = new RecipeForm();
  mode: TrainMode = 'recipe';
  /** The recipe run's stage champions in this page, and the final one (the recipe's result) once it is there. */
  readonly stages: StageEntry[] = [];
  result: StageEntry | null = null;
  private readonly genBar = new ProgressBar('generation');
  private readonly runBar = new ProgressBar('run');
  private readonly stageBar = new ProgressBar('stage');
  private readonly stateEl = document.createElement('div');
  private readonly stageEl = document.createElement('div');
  private readonly resumeBox = document.createElement('div');
  private readonly resultsEl = document.createElement('ul');
  private readonly driveButton = document.createElement('button');
  private readonly taskNote = document.createElement('div');
  private readonly modeInputs: HTMLInputElement[] = [];
  private readonly buttons: Record<string, Controller> = {};
  private readonly tabButtons: Record<string, HTMLButtonElement> = {};
  private populationOverride: number | undefined;
  private recipeName = '';
  /** Generations completed in this page (the tests read it). */
  generationsDone = 0;

  constructor(root: HTMLElement, gui: GUI, private readonly sink: ChampionSink) {
    this.session = new TrainingSession({
      state: (s, msg) => this.onState(s, msg),
      progress: (p) => this.onProgress(p),
      generation: (g) => this.onGeneration(g),
      recipeProgress: (p) => this.onRecipeProgress(p),
      stageEnd: (r, n, final) => this.onStageEnd(r, n, final),
    });
    this.stateEl.id = 'train-state';
    this.stageEl.id = 'recipe-stage';
    this.resultsEl.id = 'recipe-results';
    this.resultsEl.className = 'library';
    this.resultsEl.style.cssText = 'list-style:none;margin:0;padding:0';
    this.driveButton.className = 'small';
    this.driveButton.textContent = 'Drive it';
    this.driveButton.dataset.action = 'drive-result';
    this.driveButton.hidden = true;
    this.driveButton.addEventListener('click', () => void this.driveResult());
    this.taskNote.className = 'muted';
    this.taskNote.textContent = 'Task, population, generations, episode and physics: the Train folder of the control panel (top right).';
    const left = document.createElement('div');
    left.style.maxWidth = '760px';
    left.append(this.modeRow(), this.recipeForm.el, this.taskNote, this.buttonRow(), this.stateEl, this.stageEl, this.driveButton, this.genBar.el, this.stageBar.el,
      this.runBar.el, this.resultsEl, this.resumeBox);
    const chartsHost = document.createElement('div');
    chartsHost.className = 'cols';
    const cols = document.createElement('div');
    cols.className = 'cols';
    cols.append(left, chartsHost);
    root.append(cols);
    this.charts = new TrainingCharts(chartsHost);

    const f = gui.addFolder('Train');
    const s = this.settings;
    // The lead-in tasks need a lead controller, which only the CLI can give them (train --lead).
    f.add(s, 'task', TASKS.filter((t) => takesOverFrom(t) === null)).name('task');
    f.add(s, 'populationSize', 2, 1000, 1).name('population');
    f.add(s, 'generations', 1, 10000, 1).name('generations');
    f.add(s, 'seconds', 0.5, 60, 0.5).name('episode (s)');
    f.add(s, 'stallSeconds', 0, 30, 1).name('stall stop (s, 0 off)');
    f.add(s, 'workers', 1, Math.max(1, navigator.hardwareConcurrency || 2), 1).name('workers');
    f.add(s, 'seed', 0, 0xffffffff, 1).name('seed');
    f.add(s, 'motorGain', 0.5, 64, 0.5).name('motor gain (1/s)');
    f.add(s, 'massPreset', ['paper', 'original']).name('masses');
    const actions = {
      start: () => void this.start(),
      pause: () => this.session.pause(),
      resume: () => this.session.resume(),
      stop: () => this.session.stop(),
    };
    for (const k of ['start', 'pause', 'resume', 'stop'] as const) this.buttons[k] = f.add(actions, k).name(k);
    this.setMode('recipe');
    this.onState('idle');
    void this.recipeForm.init();
    void this.offerResume();
  }

  /** A plain task run with the lil-gui settings (and `overrides`). */
  async start(overrides: Partial<TrainSettings> = {}): Promise<void> {
    Object.assign(this.settings, overrides);
    this.charts.clear();
    this.clearRecipe();
    try {
      await this.session.start({ ...this.settings });
    } catch (err) {
      toast(errorText(err), 'error');
    }
  }

  /** A recipe run with the tab's recipe settings. */
  async startRecipe(): Promise<void> {
    try {
      const settings = await this.recipeForm.settings();
      this.charts.clear();
      this.clearRecipe();
      this.populationOverride = settings.population !== undefined && settings.population !== settings.recipe.population ? settings.population : undefined;
      this.recipeName = settings.recipe.name;
      this.stageEl.textContent = `stage 1 of ${settings.recipe.stages.length}: ${settings.recipe.stages[0].name} (starting)`;
      await this.session.startRecipe(settings);
    } catch (err) {
      toast(errorText(err), 'error');
    }
  }

  setMode(mode: TrainMode): void {
    this.mode = mode;
    for (const i of this.modeInputs) i.checked = i.value === mode;
    this.recipeForm.el.hidden = mode !== 'recipe';
    this.taskNote.hidden = mode !== 'task';
    this.showBars(mode);
  }

  /** The stage line, e.g. "stage 2 of 4: sustain · generation 3 of at most 150 · best 12.30" (the tests read it). */
  get stageText(): string { return this.stageEl.textContent ?? ''; }

  private showBars(mode: TrainMode): void {
    this.stageBar.el.hidden = mode !== 'recipe';
    this.stageEl.hidden = mode !== 'recipe';
    this.runBar.el.hidden = mode !== 'task';
  }

  private modeRow(): HTMLElement {
    const row = document.createElement('div');
    row.className = 'cols';
    row.id = 'train-mode';
    row.append('mode');
    for (const [value, text] of [['recipe', 'recipe (from scratch, in stages)'], ['task', 'one task']] as const) {
      const l = document.createElement('label');
      const i = document.createElement('input');
      i.type = 'radio';
      i.name = 'train-mode';
      i.value = value;
      i.addEventListener('change', () => { if (i.checked) this.setMode(value); });
      this.modeInputs.push(i);
      l.append(i, ` ${text}`);
      row.append(l);
    }
    return row;
  }

  private buttonRow(): HTMLElement {
    const row = document.createElement('div');
    row.className = 'cols';
    const actions: Record<string, () => void> = {
      start: () => void (this.mode === 'recipe' ? this.startRecipe() : this.start()),
      pause: () => this.session.pause(),
      resume: () => this.session.resume(),
      stop: () => this.session.stop(),
    };
    for (const [k, fn] of Object.entries(actions)) {
      const b = document.createElement('button');
      b.className = 'small';
      b.textContent = k[0].toUpperCase() + k.slice(1);
      b.dataset.action = `train-${k}`;
      b.addEventListener('click', fn);
      this.tabButtons[k] = b;
      row.append(b);
    }
    return row;
  }

  private clearRecipe(): void {
    this.stages.length = 0;
    this.result = null;
    this.resultsEl.replaceChildren();
    this.driveButton.hidden = true;
    this.stageEl.textContent = '';
    this.stageBar.set(0, 'stage: not started', NaN);
  }

  /**
   * The recipe's result for the drive controllers: the final stage's champion and, for a recipe of
   * several populations (tandem), each other population's last stage champion, one per slot.
   */
  resultSet(): StageEntry[] {
    const r = this.result;
    if (!r) return [];
    const slot = (task: string): string => slotForTask(task) ?? task;
    const bySlot = new Map<string, StageEntry>();
    for (const e of this.stages) bySlot.set(slot(e.task), e);
    bySlot.set(slot(r.task), r);
    return [...bySlot.values()];
  }

  private async driveResult(): Promise<void> {
    const r = this.result;
    if (!r) return;
    const set = this.resultSet();
    try {
      await this.sink.drive(set, r.task);
      toast(set.length > 1
        ? `Driving the recipe's ${set.map((e) => e.task).join(' and ')} controllers (running: ${r.task})`
        : `Driving the ${r.task} controller the recipe trained (stage ${r.stage + 1}: ${r.name})`);
    } catch (err) {
      toast(`The result could not be driven: ${errorText(err)}`, 'error');
    }
  }

  private async offerResume(): Promise<void> {
    let saved;
    try {
      saved = await loadRun();
    } catch (err) {
      // A record that is not a valid run: say why, and let it be discarded.
      this.resumeBox.innerHTML = '';
      const msg = document.createElement('p');
      msg.textContent = `A saved training run cannot be resumed (${errorText(err)}).`;
      const discard = document.createElement('button');
      discard.className = 'small';
      discard.textContent = 'Discard';
      discard.addEventListener('click', () => { void clearRun(); this.resumeBox.innerHTML = ''; });
      this.resumeBox.append(msg, discard);
      return;
    }
    if (!saved) return;
    const text = resumeText(saved);
    if (!text) return;
    this.resumeBox.innerHTML = '';
    const msg = document.createElement('p');
    msg.textContent = text;
    const resume = document.createElement('button');
    resume.className = 'small';
    resume.textContent = 'Resume it';
    resume.dataset.action = 'resume-saved';
    resume.addEventListener('click', () => {
      this.resumeBox.innerHTML = '';
      this.charts.clear();
      this.clearRecipe();
      if ('kind' in saved) {
        this.setMode('recipe');
        this.populationOverride = saved.populationOverride?.to;
        this.recipeName = saved.checkpoint.recipe.name;
        this.session.resumeSavedRecipe(saved).catch((err) => toast(errorText(err), 'error'));
      } else {
        this.setMode('task');
        this.session.resumeSaved(saved).catch((err) => toast(errorText(err), 'error'));
      }
    });
    const discard = document.createElement('button');
    discard.className = 'small';
    discard.textContent = 'Discard';
    discard.addEventListener('click', () => { void clearRun(); this.resumeBox.innerHTML = ''; });
    this.resumeBox.append(msg, resume, discard);
  }

  private onState(s: RunState, message?: string): void {
    const busy = s === 'running' || s === 'pausing' || s === 'paused';
    this.stateEl.textContent = `Training: ${s}${message ? ` (${message})` : ''}`;
    this.stateEl.dataset.state = s;
    this.buttons.start?.enable(!busy);
    this.buttons.pause?.enable(s === 'running');
    this.buttons.resume?.enable(s === 'paused' || s === 'pausing');
    this.buttons.stop?.enable(busy);
    this.tabButtons.start.disabled = busy;
    this.tabButtons.pause.disabled = s !== 'running';
    this.tabButtons.resume.disabled = !(s === 'paused' || s === 'pausing');
    this.tabButtons.stop.disabled = !busy;
    for (const i of this.modeInputs) i.disabled = busy;
    this.recipeForm.enable(!busy);
    if (busy && this.mode !== this.session.mode) this.setMode(this.session.mode);
    if (s === 'done' && this.session.mode === 'task') {
      const n = this.session.generations;
      this.runBar.set(1, `run: ${n}/${n} generations done`, NaN);
    }
    if (s === 'done' && this.session.mode === 'recipe' && this.result) {
      const r = this.result;
      this.stageEl.textContent = `done: ${this.stages.length} stages; the result is stage ${r.stage + 1} (${r.name})'s champion, best ${r.best.toFixed(2)}`;
      this.stageBar.set(1, 'recipe done', NaN);
    }
    if (s === 'failed') toast(`Training failed: ${message}`, 'error');
  }

  private onProgress(p: Progress): void {
    this.genBar.set(p.evaluated / p.populationSize, `generation ${p.generation}: ${p.evaluated}/${p.populationSize}`, formatDuration(p.generationEta));
    const runDone = (p.generation + p.evaluated / p.populationSize) / p.generations;
    const rate = Number.isFinite(p.evalsPerSecond) ? ` · ${p.evalsPerSecond.toFixed(1)} evals/s` : '';
    this.runBar.set(runDone, `run: ${p.generation}/${p.generations} generations${rate}`, formatDuration(p.runEta));
  }

  private onRecipeProgress(p: RecipeProgress): void {
    const rule = p.advanceFitness !== undefined ? ` (goes on at ${p.advanceFitness} after ${p.minGenerations})` : '';
    this.recipeName = p.recipe;
    const attempt = p.attempt ? `attempt ${p.attempt + 1} (restarted from scratch: a stage missed its mark) · ` : '';
    this.stageEl.textContent = `${attempt}stage ${p.stage + 1} of ${p.stages}: ${p.stageName} · generation ${p.stageGenerations + 1} of at most ${p.stageBudget} · best ${p.stageBest.toFixed(2)}${rule}`;
    this.stageEl.dataset.stage = String(p.stage);
    this.genBar.set(p.episodes / p.episodeTotal, `generation ${p.generation}: ${p.episodes}/${p.episodeTotal} episodes`, formatDuration(p.generationEta));
    const rate = Number.isFinite(p.evalsPerSecond) ? ` · ${p.evalsPerSecond.toFixed(1)} evals/s` : '';
    const pop = this.populationOverride !== undefined ? ` · population ${this.populationOverride} (override)` : '';
    this.stageBar.set((p.stageGenerations + p.episodes / p.episodeTotal) / p.stageBudget, `${p.recipe}, stage budget: ${p.stageGenerations}/${p.stageBudget} generations${rate}${pop}`, formatDuration(p.stageEta));
  }

  private onStageEnd(r: StageChampion, stages: number, final: boolean): void {
    const pop = this.populationOverride !== undefined ? `, population ${this.populationOverride}` : '';
    let id: string;
    try {
      id = this.sink.keep(r.file, `${this.recipeName} recipe, stage ${r.stage + 1}/${stages} ${r.name} (${r.file.task}${pop}, best ${r.best.toFixed(2)})`);
    } catch (err) {
      toast(`The stage champion could not be kept: ${errorText(err)}`, 'error');
      return;
    }
    const entry: StageEntry = { stage: r.stage, name: r.name, id, task: r.file.task, best: r.best, generations: r.generations };
    this.stages.push(entry);
    const li = document.createElement('li');
    li.dataset.stage = String(r.stage);
    li.textContent = `stage ${r.stage + 1} of ${stages} (${r.name}): best ${r.best.toFixed(2)} after ${r.generations} generations; its champion is in the Genomes tab`;
    this.resultsEl.append(li);
    if (final) {
      this.result = entry;
      this.driveButton.hidden = false;
      const set = this.resultSet();
      this.driveButton.textContent = set.length > 1
        ? `Drive it (the recipe's ${set.map((e) => e.task).join(' and ')} controllers)`
        : `Drive it (the recipe's ${entry.task} controller)`;
    }
  }

  private onGeneration(g: GenerationReport): void {
    this.charts.add(g.record);
    this.generationsDone++;
    if (g.champion) {
      try {
        this.sink.champion(g.champion, g.task as TaskName);
      } catch (err) {
        toast(`Champion could not be kept: ${errorText(err)}`, 'error');
      }
    }
  }
}

/** What the resume offer says about a saved run, or null when there is nothing left to run. */
function resumeText(saved: SavedRecord): string | null {
  if ('kind' in saved) {
    const c = saved.checkpoint;
    if (c.done) return null;
    const pop = saved.populationOverride ? `, population ${saved.populationOverride.to} instead of ${saved.populationOverride.from}` : '';
    return `A ${c.recipe.name} recipe run (seed ${c.seed}${pop}) was saved at stage ${c.stage + 1} of ${c.recipe.stages.length} (${c.recipe.stages[c.stage].name}), generation ${c.trainer.records.length} (${saved.savedAt}).`;
  }
  const c = saved.checkpoint;
  const next = c.records.length;
  if (next >= c.config.generations) return null;
  return `A ${c.config.task} run was saved at generation ${next} of ${c.config.generations} (${saved.savedAt}).`;
}

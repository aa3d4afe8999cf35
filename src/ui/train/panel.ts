/**
 * The Train tab and lil-gui folder: settings, start / pause / resume / stop,
 * progress bars for the generation and the run with ETAs, the charts, the offer
 * to resume a run saved before a reload, and the champion playing live.
 */
import type GUI from 'lil-gui';
import type { Controller } from 'lil-gui';
import { TASKS, type TaskName } from '../../evolve/tasks.js';
import { TrainingCharts } from './charts.js';
import { TrainingSession, type GenerationReport, type Progress, type RunState, type TrainSettings } from './session.js';
import { defaultWorkerCount } from './pool.js';
import { clearRun, loadRun } from '../../workers/train-store.js';
import type { GenomeFile } from '../../evolve/genome-file.js';
import { ProgressBar, formatDuration } from './progress.js';
import { errorText, toast } from '../toast.js';

export interface ChampionSink {
  /** A new best genome: list it and, if wanted, drive it live. */
  champion(file: GenomeFile, task: TaskName): void;
}

export class TrainPanel {
  readonly session: TrainingSession;
  readonly charts: TrainingCharts;
  readonly settings: TrainSettings = { task: 'walk', populationSize: 150, generations: 300, seconds: 10, stallSeconds: 0, seed: 1, workers: defaultWorkerCount(), motorGain: 16, massPreset: 'paper' };
  private readonly genBar = new ProgressBar('generation');
  private readonly runBar = new ProgressBar('run');
  private readonly stateEl = document.createElement('div');
  private readonly resumeBox = document.createElement('div');
  private readonly buttons: Record<string, Controller> = {};
  /** Generations completed in this page (the tests read it). */
  generationsDone = 0;

  constructor(root: HTMLElement, gui: GUI, private readonly sink: ChampionSink) {
    this.session = new TrainingSession({
      state: (s, msg) => this.onState(s, msg),
      progress: (p) => this.onProgress(p),
      generation: (g) => this.onGeneration(g),
    });
    this.stateEl.id = 'train-state';
    const left = document.createElement('div');
    left.append(this.stateEl, this.genBar.el, this.runBar.el, this.resumeBox);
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
    f.add(s, 'task', TASKS.filter((t) => !t.includes('_after_'))).name('task');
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
    this.onState('idle');
    void this.offerResume();
  }

  async start(overrides: Partial<TrainSettings> = {}): Promise<void> {
    Object.assign(this.settings, overrides);
    this.charts.clear();
    try {
      await this.session.start({ ...this.settings });
    } catch (err) {
      toast(errorText(err), 'error');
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
    const c = saved.checkpoint;
    const next = c.records.length;
    if (next >= c.config.generations) return;
    this.resumeBox.innerHTML = '';
    const msg = document.createElement('p');
    msg.textContent = `A ${c.config.task} run was saved at generation ${next} of ${c.config.generations} (${saved.savedAt}).`;
    const resume = document.createElement('button');
    resume.className = 'small';
    resume.textContent = 'Resume it';
    resume.dataset.action = 'resume-saved';
    resume.addEventListener('click', () => {
      this.resumeBox.innerHTML = '';
      this.charts.clear();
      this.session.resumeSaved(saved).catch((err) => toast(errorText(err), 'error'));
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
    if (s === 'done') {
      const n = this.session.generations;
      this.runBar.set(1, `run: ${n}/${n} generations done`, NaN);
    }
    if (s === 'failed') toast(`Training failed: ${message}`, 'error');
  }

  private onProgress(p: Progress): void {
    this.genBar.set(p.evaluated / p.populationSize, `generation ${p.generation}: ${p.evaluated}/${p.populationSize}`, formatDuration(p.generationEta));
    const runDone = (p.generation + p.evaluated / p.populationSize) / p.generations;
    const rate = Number.isFinite(p.evalsPerSecond) ? ` · ${p.evalsPerSecond.toFixed(1)} evals/s` : '';
    this.runBar.set(runDone, `run: ${p.generation}/${p.generations} generations${rate}`, formatDuration(p.runEta));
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

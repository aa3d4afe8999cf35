/**
 * The page's training worker: runs the Trainer (NEAT ask/tell) with a pool of
 * nested evaluation workers, writes the checkpoint to IndexedDB after every
 * generation, and reports progress, records and new champions to the page.
 * Stop is the page terminating this worker (its evaluation workers go with
 * it); the last generation's checkpoint stays in IndexedDB for a resume.
 *
 * A recipe run (RecipeRun) goes through recipeStep (src/evolve/train/recipe-loop.ts), the loop the CLI's
 * `train --recipe` has, so the same recipe, seed and population give the same stage champions in
 * the page and in Node; each stage's champion file is reported and kept in the saved record.
 */
import { Trainer } from '../evolve/train/trainer.js';
import { championFile } from '../evolve/train/champion-file.js';
import { RecipeRun } from '../evolve/train/recipe.js';
import { recipeForRun, recipeStep, stageBest, type StageChampion } from '../evolve/train/recipe-loop.js';
import { WorkerPool, type PoolWorker } from './pool.js';
import { PROTOCOL_VERSION } from './protocol.js';
import { saveRun, type SavedRecord } from './train-store.js';
import { parseToTrainWorker, type FromTrainWorker, type PopulationOverride, type RunState, type ToTrainWorker } from './train-protocol.js';

const scope = self as unknown as { postMessage(m: FromTrainWorker): void; onmessage: ((e: MessageEvent<unknown>) => void) | null };
let state: RunState = 'idle';
let resumeWaiter: (() => void) | null = null;
const genSeconds: number[] = [];

function post(m: FromTrainWorker): void { scope.postMessage(m); }
/** Messages stay within what the page accepts (train-protocol: 2000 characters). */
const clip = (s: string): string => (s.length > 1000 ? `${s.slice(0, 999)}…` : s);
function setState(s: RunState, message?: string): void {
  state = s;
  post({ v: 1, type: 'state', state: s, ...(message ? { message: clip(message) } : {}) });
}

function spawnEvalWorker(): PoolWorker {
  const w = new Worker(new URL('./eval-worker.ts', import.meta.url), { type: 'module', name: 'arachne-eval' });
  return {
    postMessage: (m) => w.postMessage(m),
    terminate: () => w.terminate(),
    onMessage: (cb) => w.addEventListener('message', (e) => cb(e.data)),
    onFailure: (cb) => {
      w.addEventListener('error', (e) => { e.preventDefault(); cb(`worker error: ${e.message || 'failed to load'}`); });
      w.addEventListener('messageerror', () => cb('unreadable message from worker'));
    },
  };
}

function report(trainer: Trainer, done: number, t0: number): void {
  const total = trainer.config.neat.populationSize;
  const elapsed = (performance.now() - t0) / 1000;
  const rate = done > 0 ? done / elapsed : NaN;
  const recent = genSeconds.slice(-5);
  const perGen = recent.length ? recent.reduce((a, b) => a + b, 0) / recent.length : total / rate;
  const generationEta = done > 0 ? (total - done) / rate : perGen;
  const remaining = Math.max(0, trainer.config.generations - trainer.generation - 1);
  post({ v: 1, type: 'progress', progress: {
    generation: trainer.generation, generations: trainer.config.generations, evaluated: done, populationSize: total,
    generationEta, runEta: generationEta + remaining * perGen, evalsPerSecond: rate,
  } });
}

function announce(trainer: Trainer, record: Trainer['records'][number], withChampion: boolean): void {
  const champ = trainer.champion;
  post({
    v: 1, type: 'generation', record,
    champion: withChampion && champ ? championFile(trainer.config, champ, new Date().toISOString()) : null,
    championFitness: champ?.fitness ?? 0, generations: trainer.config.generations, task: trainer.config.task,
  });
}

let saveWarned = false;

async function save(record: SavedRecord): Promise<void> {
  try {
    await saveRun(record);
  } catch (err) {
    if (!saveWarned) setState(state, `checkpoints cannot be saved (${err instanceof Error ? err.message : String(err)}); a reload will lose this run`);
    saveWarned = true;
  }
}

/** At a generation's end: if a pause was asked for, wait for continue. */
async function pauseIfAsked(): Promise<void> {
  if (state !== 'pausing') return;
  setState('paused');
  await new Promise<void>((ok) => { resumeWaiter = ok; });
  resumeWaiter = null;
}

async function run(trainer: Trainer, workers: number, wasmModule: WebAssembly.Module): Promise<void> {
  setState('running');
  const pool = new WorkerPool(spawnEvalWorker, workers, { init: { v: PROTOCOL_VERSION, type: 'init', wasmModule } });
  try {
    while (!trainer.done) {
      const t0 = performance.now();
      report(trainer, 0, t0);
      const before = trainer.champion?.fitness ?? -1;
      const record = await trainer.runGeneration(pool, (_r, done) => report(trainer, done, t0));
      genSeconds.push((performance.now() - t0) / 1000);
      await save({ checkpoint: trainer.toCheckpoint(), workers, savedAt: new Date().toISOString() });
      announce(trainer, record, (trainer.champion?.fitness ?? -1) > before);
      await pauseIfAsked();
    }
    setState('done');
  } catch (err) {
    setState('failed', err instanceof Error ? err.message : String(err));
  } finally {
    await pool.close();
  }
}

/** Stage progress: the stage, its generations and budget, its best, and ETAs for the generation and the stage's budget. */
function reportRecipe(r: RecipeRun, done: number, total: number, t0: number): void {
  const stage = r.recipe.stages[r.stage];
  const elapsed = (performance.now() - t0) / 1000;
  const rate = done > 0 ? done / elapsed : NaN;
  const recent = genSeconds.slice(-5);
  const perGen = recent.length ? recent.reduce((a, b) => a + b, 0) / recent.length : total / rate;
  const generationEta = done > 0 ? Math.max(0, total - done) / rate : perGen;
  const remaining = Math.max(0, stage.advance.maxGenerations - r.stageGenerations - 1);
  post({ v: 1, type: 'recipe-progress', progress: {
    recipe: r.recipe.name, stage: r.stage, stages: r.recipe.stages.length, stageName: r.stageName,
    stageGenerations: r.stageGenerations, stageBudget: stage.advance.maxGenerations, stageBest: stageBest(r),
    ...(r.attempt > 0 ? { attempt: r.attempt } : {}),
    ...(stage.advance.fitness !== undefined ? { advanceFitness: stage.advance.fitness } : {}),
    minGenerations: stage.advance.minGenerations ?? 1,
    generation: r.generation, episodes: done, episodeTotal: Math.max(1, total),
    generationEta, stageEta: generationEta + remaining * perGen, evalsPerSecond: rate,
  } });
}

async function runRecipe(r: RecipeRun, stageChampions: StageChampion[], populationOverride: PopulationOverride | undefined, workers: number, wasmModule: WebAssembly.Module): Promise<void> {
  setState('running');
  const pool = new WorkerPool(spawnEvalWorker, workers, { init: { v: PROTOCOL_VERSION, type: 'init', wasmModule } });
  const stages = r.recipe.stages.length;
  const createdAt = (): string => new Date().toISOString();
  try {
    while (!r.done) {
      const t0 = performance.now();
      const trainer = r.current;
      const populationSize = trainer.config.neat.populationSize;
      reportRecipe(r, 0, populationSize * (trainer.config.robust?.draws ?? 1), t0);
      const before = trainer.champion?.fitness ?? -1;
      const step = await recipeStep(r, pool, createdAt, (_res, done, total) => reportRecipe(r, done, total, t0));
      genSeconds.push((performance.now() - t0) / 1000);
      if (step.ended) stageChampions.push(step.ended);
      await save({
        kind: 'recipe', checkpoint: r.toCheckpoint(), stageChampions, ...(populationOverride ? { populationOverride } : {}),
        workers, savedAt: createdAt(),
      });
      // The stage's live champion (the trainer that ran this generation: a new stage starts a new one).
      const champ = trainer.champion;
      post({
        v: 1, type: 'generation', record: step.record,
        champion: champ && champ.fitness > before ? championFile(trainer.config, champ, createdAt()) : null,
        championFitness: champ?.fitness ?? 0, generations: trainer.config.generations, task: trainer.config.task,
      });
      if (step.ended) {
        post({ v: 1, type: 'stage-end', result: step.ended, stages, final: r.done });
        genSeconds.length = 0; // the next stage's episodes differ: its ETA is measured afresh
      }
      if (step.restarted !== null) genSeconds.length = 0; // back to stage 1's episodes
      if (!r.done) {
        reportRecipe(r, 0, r.current.config.neat.populationSize * (r.current.config.robust?.draws ?? 1), performance.now());
        await pauseIfAsked();
      }
    }
    setState('done');
  } catch (err) {
    setState('failed', err instanceof Error ? err.message : String(err));
  } finally {
    await pool.close();
  }
}

scope.onmessage = (e) => {
  let m: ToTrainWorker;
  try {
    m = parseToTrainWorker(e.data);
  } catch (err) {
    // Nothing changes: before a run this start cannot happen (failed), during one the run goes on.
    const message = err instanceof Error ? err.message : String(err);
    if (state === 'idle') setState('failed', message);
    else post({ v: 1, type: 'state', state, message: clip(`ignored: ${message}`) });
    return;
  }
  try {
    switch (m.type) {
      case 'start':
        void run(Trainer.create(m.config), m.workers, m.wasmModule);
        break;
      case 'resume': {
        const trainer = Trainer.fromCheckpoint(m.checkpoint);
        trainer.records.forEach((r, i) => announce(trainer, r, i === trainer.records.length - 1));
        void run(trainer, m.workers, m.wasmModule);
        break;
      }
      case 'start-recipe': {
        const recipe = recipeForRun(m.recipe, m.population);
        const populationOverride = m.population !== undefined && m.population !== m.recipe.population ? { from: m.recipe.population, to: m.population } : undefined;
        void runRecipe(RecipeRun.create(recipe, m.seed, m.leads ?? {}), [], populationOverride, m.workers, m.wasmModule);
        break;
      }
      case 'resume-recipe': {
        const r = RecipeRun.fromCheckpoint(m.checkpoint);
        // The page gets back the run so far: its records, the current stage's champion, and the stage champions.
        const t = r.current;
        t.records.forEach((rec, i) => {
          const last = i === t.records.length - 1;
          post({
            v: 1, type: 'generation', record: rec, champion: last && t.champion ? championFile(t.config, t.champion, new Date().toISOString()) : null,
            championFitness: t.champion?.fitness ?? 0, generations: t.config.generations, task: t.config.task,
          });
        });
        for (const c of m.stageChampions) post({ v: 1, type: 'stage-end', result: c, stages: r.recipe.stages.length, final: false });
        void runRecipe(r, [...m.stageChampions], m.populationOverride, m.workers, m.wasmModule);
        break;
      }
      case 'pause':
        if (state === 'running') setState('pausing');
        break;
      case 'continue':
        if (state === 'pausing') setState('running');
        else if (state === 'paused') { setState('running'); resumeWaiter?.(); }
        break;
    }
  } catch (err) {
    setState('failed', err instanceof Error ? err.message : String(err));
  }
};

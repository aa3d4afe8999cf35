/**
 * The page's training worker: runs the Trainer (NEAT ask/tell) with a pool of
 * nested evaluation workers, writes the checkpoint to IndexedDB after every
 * generation, and reports progress, records and new champions to the page.
 * Stop is the page terminating this worker (its evaluation workers go with
 * it); the last generation's checkpoint stays in IndexedDB for a resume.
 */
import { Trainer } from '../evolve/trainer.js';
import { championFile } from '../evolve/champion-file.js';
import { WorkerPool, type PoolWorker } from './pool.js';
import { PROTOCOL_VERSION } from './protocol.js';
import { saveRun } from './train-store.js';
import { parseToTrainWorker, type FromTrainWorker, type RunState, type ToTrainWorker } from './train-protocol.js';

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

async function run(trainer: Trainer, workers: number, wasmModule: WebAssembly.Module): Promise<void> {
  setState('running');
  const pool = new WorkerPool(spawnEvalWorker, workers, { init: { v: PROTOCOL_VERSION, type: 'init', wasmModule } });
  let saveWarned = false;
  try {
    while (!trainer.done) {
      const t0 = performance.now();
      report(trainer, 0, t0);
      const before = trainer.champion?.fitness ?? -1;
      const record = await trainer.runGeneration(pool, (_r, done) => report(trainer, done, t0));
      genSeconds.push((performance.now() - t0) / 1000);
      try {
        await saveRun({ checkpoint: trainer.toCheckpoint(), workers, savedAt: new Date().toISOString() });
      } catch (err) {
        if (!saveWarned) setState(state, `checkpoints cannot be saved (${err instanceof Error ? err.message : String(err)}); a reload will lose this run`);
        saveWarned = true;
      }
      announce(trainer, record, (trainer.champion?.fitness ?? -1) > before);
      if (state === 'pausing') {
        setState('paused');
        await new Promise<void>((ok) => { resumeWaiter = ok; });
        resumeWaiter = null;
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

/**
 * Training survives a reload: the trainer's JSON checkpoint is written to
 * IndexedDB after every generation (one slot: the current run), with the
 * charts' timing so the ETA and the plots come back too.
 */
import { createStore, del, get, set } from 'idb-keyval';
import { CHECKPOINT_FORMAT, type TrainerCheckpoint } from '../evolve/trainer.js';

const store = createStore('arachne-training', 'checkpoints');
const KEY = 'current';

export interface SavedRun {
  checkpoint: TrainerCheckpoint;
  workers: number;
  savedAt: string;
}

export async function saveRun(run: SavedRun): Promise<void> {
  await set(KEY, run, store);
}

/** The saved run, or null (also for a record that is not a checkpoint at all). */
export async function loadRun(): Promise<SavedRun | null> {
  try {
    const run = await get<SavedRun>(KEY, store);
    return run && run.checkpoint?.format === CHECKPOINT_FORMAT ? run : null;
  } catch {
    return null;
  }
}

export async function clearRun(): Promise<void> {
  await del(KEY, store);
}

/**
 * Training survives a reload: the trainer's JSON checkpoint is written to
 * IndexedDB after every generation (one slot: the current run), with the
 * charts' timing so the ETA and the plots come back too. What comes back is
 * checked whole (parseSavedRun: the checkpoint's config, population, records
 * and champion, the worker count and the timestamp), not only its format.
 * A recipe run's record (kind 'recipe': its RecipeCheckpoint and the stage
 * champions so far) takes the same slot (parseSavedRecord tells them apart).
 */
import { createStore, del, get, set } from 'idb-keyval';
import { parseSavedRecord, type SavedRecipeRun, type SavedRecord, type SavedRun } from './train-protocol.js';

export type { SavedRecipeRun, SavedRecord, SavedRun };

const store = createStore('arachne-training', 'checkpoints');
const KEY = 'current';

export async function saveRun(run: SavedRecord): Promise<void> {
  await set(KEY, run, store);
}

/**
 * The saved run, or null when there is none (or IndexedDB cannot be read). A record that is there
 * but not a valid run throws, naming what is wrong, so the page can say so and offer to discard it.
 */
export async function loadRun(): Promise<SavedRecord | null> {
  let raw: unknown;
  try {
    raw = await get(KEY, store);
  } catch {
    return null;
  }
  return raw === undefined ? null : parseSavedRecord(raw);
}

export async function clearRun(): Promise<void> {
  await del(KEY, store);
}

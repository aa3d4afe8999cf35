/**
 * The page's entry: the 3D view first (so the spider shows at once), then the
 * live worker, the library, and the panels. Everything heavy runs in workers.
 */
import './style.css';
import GUI from 'lil-gui';
import { View } from './view.js';
import { LiveClient } from './live-client.js';
import { Hud } from './hud.js';
import { Dock } from './dock.js';
import { GenomeLibrary } from './library/store.js';
import { LibraryPanel } from './library/panel.js';
import { decodeShare, sharePayload } from './library/share.js';
import { ControllerSlots, type Slot, SLOTS, slotForTask } from './controllers.js';
import { SHIPPED_SETS, loadDefaultSet } from './library/default-set.js';
import { DrivePanel } from './drive/panel.js';
import { bindDriveKeys } from './drive/keys.js';
import { playbackFolder } from './panels/playback.js';
import { errorText, toast } from './toast.js';
import { installTestHook } from './test-hook.js';
import { TrainPanel } from './train/panel.js';
import { InsightPanel } from './insight/panel.js';
import type { GenomeFile } from '../evolve/files/genome-file.js';

async function main(): Promise<void> {
  let live: LiveClient | null = null;
  const view = new View(document.getElementById('stage-host')!, () => live);
  const hud = new Hud(document.getElementById('hud')!);
  const dock = new Dock(document.getElementById('dock-tabs')!, document.getElementById('dock-body')!);
  const drivePanel = dock.add('drive', 'Drive');
  const trainPanel = dock.add('train', 'Train');
  const genomesPanel = dock.add('genomes', 'Genomes');
  const insightPanel = dock.add('insight', 'Insight');

  live = await LiveClient.start(1);
  const library = new GenomeLibrary();
  await library.init();
  for (const w of library.warnings) toast(w, 'error');
  const slots = new ControllerSlots(library, live);
  // Read before the playback controls, which show the physics choice it sets.
  const defaultSet = await loadDefaultSet(library).catch((err: unknown) => {
    toast(`Could not read the default controller set: ${errorText(err)}`, 'error');
    return null;
  });
  for (const w of defaultSet?.warnings ?? []) toast(w, 'error');
  if (defaultSet) {
    slots.defaultPhysics = defaultSet.physics === 'training';
    slots.transitions = defaultSet.transitions;
    slots.steering = defaultSet.steering;
    slots.restSlots = defaultSet.rest;
  }
  const libraryPanel = new LibraryPanel(genomesPanel, library, slots);
  const drive = new DrivePanel(drivePanel, live);
  const insight = new InsightPanel(insightPanel, library, live, slots);
  dock.onShow('insight', () => insight.refresh());
  live.onFrame((f) => { hud.frame(f); drive.frame(f); });
  slots.onChange(() => { hud.setControllers(slots.loaded); drive.showBridges(slots.bridges ? slots.transitions : [], slots.steering.filter((s) => slots.steered.includes(s.slot))); });

  const gui = new GUI({ title: 'Arachne' });
  playbackFolder(gui, live, view.stage, slots, () => {}, {
    labels: SHIPPED_SETS.map((s) => s.label),
    current: SHIPPED_SETS[0].label,
    // A set replaces all four slots (one it does not name is emptied) and starts from the rest pose.
    choose: async (label) => {
      const set = await loadDefaultSet(library, './genomes/', SHIPPED_SETS.find((s) => s.label === label)!.file);
      for (const w of set.warnings) toast(w, 'error');
      slots.defaultPhysics = set.physics === 'training';
      slots.transitions = set.transitions;
      slots.steering = set.steering;
      slots.restSlots = set.rest;
      await slots.assign(Object.fromEntries(SLOTS.map((s) => [s, set.slots[s] ?? null])), 'rest');
    },
  });
  const train = new TrainPanel(trainPanel, gui, {
    champion: (file, task) => void showChampion(library, slots, file, task),
    keep: (file, name) => library.addSession(name, 'trained', file).id,
    // "Drive it": each result in its task's slot, `active` running, and the Drive tab in front.
    drive: async (entries, active) => {
      const assign: Partial<Record<Slot, string>> = {};
      for (const e of entries) {
        const slot = slotForTask(e.task);
        if (!slot) throw new Error(`a ${e.task} controller has no slot in the live world`);
        assign[slot] = e.id;
      }
      const first = slotForTask(active);
      if (!first || !assign[first]) throw new Error(`the ${active} controller is not among the results`);
      await slots.assign(assign, first);
      dock.show('drive');
    },
  });
  const use = (name: string): void => void live!.refresh(live!.api.use(name)).then((s) => drive.renderAuto(s.auto));
  bindDriveKeys(() => slots.loaded, use);

  // Default controllers: public/genomes/default-set.json, unless a share link brings one.
  const defaults: Partial<Record<Slot, string>> = { ...defaultSet?.slots };
  const shared = openShareLink(library);
  if (shared) Object.assign(defaults, { [shared.task]: shared.id });
  try {
    // Start holding the rest pose (it stands at the default gain): the user presses W or S to drive.
    await slots.assign(defaults, shared ? shared.task : 'rest');
  } catch (err) {
    toast(`Could not load the default controllers: ${errorText(err)}`, 'error');
  }
  installTestHook({ view, live, library, slots, libraryPanel, drive, train, insight });
}

let championId: string | null = null;

/** The run's newest champion replaces the previous one in the library and plays live in its task's slot. */
async function showChampion(library: GenomeLibrary, slots: ControllerSlots, file: GenomeFile, task: string): Promise<void> {
  if (championId) await library.remove(championId);
  const entry = library.addSession(`champion ${task} (gen ${file.provenance.generation}, fitness ${file.fitness.value.toFixed(2)})`, 'trained', file);
  championId = entry.id;
  if (!SLOTS.includes(task as Slot)) return;
  try {
    await slots.assign({ [task]: entry.id }, task);
  } catch (err) {
    toast(`The champion could not be played: ${errorText(err)}`, 'error');
  }
}

/** A genome in the URL fragment joins the library for this session; a bad link only shows an error. */
function openShareLink(library: GenomeLibrary): { id: string; task: string } | null {
  const payload = sharePayload(location.hash);
  if (payload === null) return null;
  try {
    const file = decodeShare(payload);
    const entry = library.addSession(`shared ${file.task} genome`, 'shared', file);
    toast(`Opened a shared ${file.task} genome`);
    return SLOTS.includes(file.task as Slot) ? { id: entry.id, task: file.task } : null;
  } catch (err) {
    toast(`This share link cannot be opened: ${errorText(err)}`, 'error');
    return null;
  }
}

main().catch((err) => {
  console.error(err);
  document.getElementById('hud')!.textContent = `Arachne failed to start: ${errorText(err)}`;
});
